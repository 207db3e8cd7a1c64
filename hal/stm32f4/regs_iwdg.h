/* Independent watchdog (RM0090 section 21.4). */
#ifndef HAL_STM32F4_REGS_IWDG_H
#define HAL_STM32F4_REGS_IWDG_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    volatile uint32_t KR;
    volatile uint32_t PR;
    volatile uint32_t RLR;
    volatile uint32_t SR;
} iwdg_regs;
_Static_assert(offsetof(iwdg_regs, SR) == 0x0C, "IWDG SR");

#define IWDG ((iwdg_regs *)0x40003000u)

#define IWDG_KEY_UNLOCK 0x5555u
#define IWDG_KEY_REFRESH 0xAAAAu
#define IWDG_KEY_START 0xCCCCu
#define IWDG_SR_PVU (1u << 0)
#define IWDG_SR_RVU (1u << 1)

#endif
