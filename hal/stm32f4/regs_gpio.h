/* GPIO ports (RM0090 section 8.4). */
#ifndef HAL_STM32F4_REGS_GPIO_H
#define HAL_STM32F4_REGS_GPIO_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    volatile uint32_t MODER;
    volatile uint32_t OTYPER;
    volatile uint32_t OSPEEDR;
    volatile uint32_t PUPDR;
    volatile uint32_t IDR;
    volatile uint32_t ODR;
    volatile uint32_t BSRR;
    volatile uint32_t LCKR;
    volatile uint32_t AFR[2];
} gpio_regs;
_Static_assert(offsetof(gpio_regs, BSRR) == 0x18, "GPIO BSRR");
_Static_assert(offsetof(gpio_regs, AFR) == 0x20, "GPIO AFRL");

#define GPIOA ((gpio_regs *)0x40020000u)
#define GPIOB ((gpio_regs *)0x40020400u)

#define GPIO_MODE_OUTPUT 0x1u
#define GPIO_MODE_AF 0x2u
#define GPIO_PULL_UP 0x1u
#define GPIO_SPEED_HIGH 0x2u

#endif
