/*
 * What hal_clock_init (hal/stm32f4/clock.c, one driver for the F405 and
 * the F205, whose RCC and flash interface are laid out alike) sets up from
 * the HSE crystal: SYSCLK from the main PLL, AHB /1, APB1 /4, APB2 /2 (each
 * bus at its limit on both chips), after the flash wait states. Each chip
 * defines board_clock_plan from constants it checks at build time against
 * its reference manual: hal/stm32f4/clock_f405.c, hal/stm32f2/clock.c.
 */
#ifndef HAL_STM32F4_CLOCK_PLAN_H
#define HAL_STM32F4_CLOCK_PLAN_H

#include <stdint.h>

typedef struct {
    uint32_t sysclk_hz;         /* from the PLL */
    uint32_t pllcfgr;           /* PLLCFGR's fields: M, N, P, Q, source HSE */
    uint32_t flash_wait_states; /* FLASH_ACR LATENCY at sysclk_hz */
} clock_plan;

extern const clock_plan board_clock_plan;

#endif
