/*
 * The STM32F405's clock plan (clock_plan.h): 168 MHz from the HSE crystal
 * through the main PLL (RM0090 6.3.2): VCO input HSE / M = 2 MHz (the
 * value RM0090 recommends against PLL jitter), VCO = 2 MHz x 168 =
 * 336 MHz, SYSCLK = VCO / 2 = 168 MHz, USB/SDIO clock VCO / 7 = 48 MHz;
 * APB1 42 MHz and APB2 84 MHz, their limits; 5 flash wait states (RM0090
 * table 10 for 2.7-3.6 V at 150-168 MHz).
 */
#include "clock_plan.h"

#include "board.h"
#include "regs_rcc.h"

#define SYSCLK_PLL_HZ 168000000u
#define PLL_INPUT_HZ 2000000u
#define PLL_M (BOARD_HSE_HZ / PLL_INPUT_HZ)
#define PLL_N (2u * SYSCLK_PLL_HZ / PLL_INPUT_HZ)
#define PLL_P_DIV2 0u
#define PLL_Q 7u

_Static_assert(BOARD_HSE_HZ >= 4000000u && BOARD_HSE_HZ <= 26000000u,
               "HSE crystal outside 4..26 MHz (DS8626 table 36)");
_Static_assert(BOARD_HSE_HZ % PLL_INPUT_HZ == 0u, "HSE must be a multiple of 2 MHz");
_Static_assert(PLL_M >= 2u && PLL_M <= 63u, "PLLM out of range");
_Static_assert(PLL_N >= 50u && PLL_N <= 432u, "PLLN out of range");
_Static_assert(PLL_INPUT_HZ * PLL_N / PLL_Q == 48000000u, "USB clock must be 48 MHz");

const clock_plan board_clock_plan = {
    .sysclk_hz = SYSCLK_PLL_HZ,
    /* every field written, P = /2 (code 0) included */
    /* cppcheck-suppress badBitmaskCheck */
    .pllcfgr = (PLL_M << RCC_PLLCFGR_M_SHIFT) | (PLL_N << RCC_PLLCFGR_N_SHIFT) |
               (PLL_P_DIV2 << RCC_PLLCFGR_P_SHIFT) | RCC_PLLCFGR_SRC_HSE |
               (PLL_Q << RCC_PLLCFGR_Q_SHIFT),
    .flash_wait_states = 5u,
};
