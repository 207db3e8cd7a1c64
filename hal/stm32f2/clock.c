/*
 * RCC of the STM32F205 (RM0033 5.3): 120 MHz from the HSE crystal through
 * the main PLL: VCO input HSE / M = 1 MHz, VCO = 1 MHz x 240 = 240 MHz
 * (RM0033: input 1..2 MHz, VCO 192..432 MHz, N 192..432), SYSCLK = VCO / 2
 * = 120 MHz, USB/SDIO VCO / 5 = 48 MHz; AHB /1, APB1 /4 (30 MHz, its
 * limit), APB2 /2 (60 MHz, its limit); 3 flash wait states (RM0033
 * table 3, 2.7-3.6 V, 90-120 MHz). The register layout is the F4's
 * (hal/stm32f4/regs_rcc.h); the limits are the F2's.
 *
 * Every wait is bounded; on a timeout the clock stays on HSI (16 MHz) and
 * reports fell_back - what QEMU's netduino2 always gives (its RCC reads 0).
 * The DWT cycle counter exists on the Cortex-M3 as on the M4.
 */
#include "hal_clock.h"

#include <stdbool.h>

#include "clock_tree.h"
#include "regs_core.h"
#include "regs_rcc.h"

#define HSI_HZ 16000000u
#define SYSCLK_HZ 120000000u
#define PLL_INPUT_HZ 1000000u
#define PLL_M (BOARD_HSE_HZ / PLL_INPUT_HZ)
#define PLL_N (2u * SYSCLK_HZ / PLL_INPUT_HZ)
#define PLL_Q 5u
#define FLASH_WAIT_STATES 3u
#define READY_SPINS 200000u

_Static_assert(BOARD_HSE_HZ % PLL_INPUT_HZ == 0u && PLL_M >= 2u && PLL_M <= 63u, "PLLM");
_Static_assert(PLL_N >= 192u && PLL_N <= 432u, "PLLN outside the F2's 192..432");
_Static_assert(PLL_INPUT_HZ * PLL_N / PLL_Q == 48000000u, "USB clock must be 48 MHz");

/* sysclk, pclk1, pclk2 */
static uint32_t hz[3] = {HSI_HZ, HSI_HZ, HSI_HZ};

static bool settles(volatile const uint32_t *reg, uint32_t mask, uint32_t value)
{
    uint32_t spin = 0u;
    while ((*reg & mask) != value) {
        if (++spin == READY_SPINS) {
            return false;
        }
    }
    return true;
}

static bool pll_from_hse(void)
{
    RCC->CR |= RCC_CR_HSEON;
    if (!settles(&RCC->CR, RCC_CR_HSERDY, RCC_CR_HSERDY)) {
        return false;
    }
    /* P = /2 is code 0: the field is cleared by the mask. */
    RCC->PLLCFGR = (RCC->PLLCFGR & ~RCC_PLLCFGR_FIELDS) | (PLL_M << RCC_PLLCFGR_M_SHIFT) |
                   (PLL_N << RCC_PLLCFGR_N_SHIFT) | RCC_PLLCFGR_SRC_HSE |
                   (PLL_Q << RCC_PLLCFGR_Q_SHIFT);
    RCC->CR |= RCC_CR_PLLON;
    if (!settles(&RCC->CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY)) {
        return false;
    }
    FLASH_IF->ACR = FLASH_WAIT_STATES | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
    if (!settles(&FLASH_IF->ACR, FLASH_ACR_LATENCY_MASK, FLASH_WAIT_STATES)) {
        return false;
    }
    RCC->CFGR = (RCC->CFGR & ~RCC_CFGR_PRESCALER_MASK) | RCC_CFGR_HPRE_DIV1 |
                RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2;
    RCC->CFGR = (RCC->CFGR & ~RCC_CFGR_SW_MASK) | RCC_CFGR_SW_PLL;
    return settles(&RCC->CFGR, RCC_CFGR_SW_MASK << RCC_CFGR_SWS_SHIFT,
                   RCC_CFGR_SW_PLL << RCC_CFGR_SWS_SHIFT);
}

void hal_clock_init(hal_clock_status *status)
{
    const bool locked = pll_from_hse();
    if (locked) {
        hz[0] = SYSCLK_HZ;
        hz[1] = SYSCLK_HZ / 4u;
        hz[2] = SYSCLK_HZ / 2u;
    } else {
        RCC->CFGR &= ~(RCC_CFGR_SW_MASK | RCC_CFGR_PRESCALER_MASK);
        (void)settles(&RCC->CFGR, RCC_CFGR_SW_MASK << RCC_CFGR_SWS_SHIFT,
                      RCC_CFGR_SW_HSI << RCC_CFGR_SWS_SHIFT);
        RCC->CR &= ~(RCC_CR_PLLON | RCC_CR_HSEON);
    }
    COREDEBUG->DEMCR |= COREDEBUG_DEMCR_TRCENA;
    DWT->CYCCNT = 0u;
    DWT->CTRL |= DWT_CTRL_CYCCNTENA;
    status->sysclk_hz = hz[0];
    status->fell_back = !locked;
}

uint32_t board_bus_hz(board_bus bus)
{
    return bus == BOARD_BUS_APB1 ? hz[1] : hz[2];
}

/* Timers run at twice PCLK when the APB prescaler is not 1 (RM0033 5.2). */
uint32_t board_timer_hz(board_bus bus)
{
    const uint32_t pclk = board_bus_hz(bus);
    return pclk == hz[0] ? pclk : 2u * pclk;
}

void hal_wait_for_interrupt(void)
{
    __asm volatile("wfi");
}

uint32_t hal_cycles_I(void)
{
    return DWT->CYCCNT;
}
