/* General-purpose and advanced timers TIM1..TIM5 (RM0090 sections 17.4, 18.4). */
#ifndef HAL_STM32F4_REGS_TIM_H
#define HAL_STM32F4_REGS_TIM_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    volatile uint32_t CR1;
    volatile uint32_t CR2;
    volatile uint32_t SMCR;
    volatile uint32_t DIER;
    volatile uint32_t SR;
    volatile uint32_t EGR;
    volatile uint32_t CCMR1;
    volatile uint32_t CCMR2;
    volatile uint32_t CCER;
    volatile uint32_t CNT;
    volatile uint32_t PSC;
    volatile uint32_t ARR;
    volatile uint32_t RCR; /* TIM1/TIM8 only */
    volatile uint32_t CCR[4];
    volatile uint32_t BDTR; /* TIM1/TIM8 only */
    volatile uint32_t DCR;
    volatile uint32_t DMAR;
    volatile uint32_t OR;
} tim_regs;
_Static_assert(offsetof(tim_regs, SR) == 0x10, "TIM SR");
_Static_assert(offsetof(tim_regs, CCMR1) == 0x18, "TIM CCMR1");
_Static_assert(offsetof(tim_regs, CNT) == 0x24, "TIM CNT");
_Static_assert(offsetof(tim_regs, ARR) == 0x2C, "TIM ARR");
_Static_assert(offsetof(tim_regs, CCR) == 0x34, "TIM CCR1");
_Static_assert(offsetof(tim_regs, BDTR) == 0x44, "TIM BDTR");
_Static_assert(offsetof(tim_regs, OR) == 0x50, "TIM OR");

#define TIM1 ((tim_regs *)0x40010000u)
#define TIM3 ((tim_regs *)0x40000400u)
#define TIM5 ((tim_regs *)0x40000C00u)

#define TIM_CR1_CEN (1u << 0)
#define TIM_CR1_URS (1u << 2)
#define TIM_CR1_ARPE (1u << 7)
#define TIM_SMCR_SMS_ENCODER3 0x3u /* count on both TI1 and TI2 edges: x4 */
#define TIM_DIER_UIE (1u << 0)
#define TIM_SR_UIF (1u << 0)
#define TIM_EGR_UG (1u << 0)
#define TIM_CCMR1_CC1S_TI1 (0x1u << 0)
#define TIM_CCMR1_CC2S_TI2 (0x1u << 8)
#define TIM_CCMR1_IC1F_SHIFT 4u
#define TIM_CCMR1_IC2F_SHIFT 12u
#define TIM_CCMR1_OC1PE (1u << 3)
#define TIM_CCMR1_OC1M_PWM1 (0x6u << 4)
#define TIM_CCER_CC1E (1u << 0)
#define TIM_BDTR_MOE (1u << 15)

#endif
