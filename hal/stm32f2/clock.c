/*
 * The STM32F205's clock plan (hal/stm32f4/clock_plan.h, the driver is
 * hal/stm32f4/clock.c: the F2's RCC and flash interface are the F4's,
 * hal/stm32f4/regs_rcc.h; the limits are the F2's). 120 MHz from the HSE
 * crystal through the main PLL (RM0033 5.3): VCO input HSE / M = 1 MHz,
 * VCO = 1 MHz x 240 = 240 MHz (RM0033: input 1..2 MHz, VCO 192..432 MHz,
 * N 192..432), SYSCLK = VCO / 2 = 120 MHz, USB/SDIO VCO / 5 = 48 MHz;
 * APB1 30 MHz and APB2 60 MHz, their limits; 3 flash wait states (RM0033
 * table 3, 2.7-3.6 V, 90-120 MHz). QEMU's netduino2 never locks the PLL
 * (its RCC reads 0): the clock stays on HSI, 16 MHz.
 */
#include "clock_plan.h"

#include "board.h"
#include "regs_rcc.h"

#define SYSCLK_HZ 120000000u
#define PLL_INPUT_HZ 1000000u
#define PLL_M (BOARD_HSE_HZ / PLL_INPUT_HZ)
#define PLL_N (2u * SYSCLK_HZ / PLL_INPUT_HZ)
#define PLL_Q 5u

_Static_assert(BOARD_HSE_HZ % PLL_INPUT_HZ == 0u && PLL_M >= 2u && PLL_M <= 63u, "PLLM");
_Static_assert(PLL_N >= 192u && PLL_N <= 432u, "PLLN outside the F2's 192..432");
_Static_assert(PLL_INPUT_HZ * PLL_N / PLL_Q == 48000000u, "USB clock must be 48 MHz");

/* P = /2 is code 0: no field to set. */
const clock_plan board_clock_plan = {
    .sysclk_hz = SYSCLK_HZ,
    .pllcfgr = (PLL_M << RCC_PLLCFGR_M_SHIFT) | (PLL_N << RCC_PLLCFGR_N_SHIFT) |
               RCC_PLLCFGR_SRC_HSE | (PLL_Q << RCC_PLLCFGR_Q_SHIFT),
    .flash_wait_states = 3u,
};
