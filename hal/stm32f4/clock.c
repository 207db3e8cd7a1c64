/*
 * RCC: the clock plan of the chip (clock_plan.h: the PLL's settings and
 * the flash wait states) from the HSE crystal; AHB /1, APB1 /4, APB2 /2.
 * One driver for the F405 and the F205 (RM0090 6.3, RM0033 5.3: the same
 * registers and sequence).
 *
 * Every wait is a bounded spin. On a timeout the clock stays on HSI
 * (16 MHz, all prescalers 1) and reports fell_back: QEMU's RCC reads 0, so
 * the emulated boards always take that path.
 */
#include "hal_clock.h"

#include <stdbool.h>

#include "clock_plan.h"
#include "clock_tree.h"
#include "regs_core.h"
#include "regs_flash.h"
#include "regs_rcc.h"

#define HSI_HZ 16000000u

/* Spins of a wait loop (about 6 cycles each on HSI, so ~75 ms): the HSE
 * crystal needs ~2 ms, the PLL ~0.1 ms; a part that is not ready by then
 * is broken. */
#define READY_SPINS 200000u

typedef struct {
    uint32_t sysclk_hz;
    uint32_t pclk1_hz;
    uint32_t pclk2_hz;
} clock_tree;

static clock_tree tree = {HSI_HZ, HSI_HZ, HSI_HZ};

static bool wait_set(volatile const uint32_t *reg, uint32_t mask, uint32_t value)
{
    for (uint32_t spin = 0; spin < READY_SPINS; ++spin) {
        if ((*reg & mask) == value) {
            return true;
        }
    }
    return false;
}

static void stay_on_hsi(void)
{
    RCC->CFGR = (RCC->CFGR & ~(RCC_CFGR_SW_MASK | RCC_CFGR_PRESCALER_MASK)) | RCC_CFGR_SW_HSI;
    (void)wait_set(&RCC->CFGR, RCC_CFGR_SW_MASK << RCC_CFGR_SWS_SHIFT,
                   RCC_CFGR_SW_HSI << RCC_CFGR_SWS_SHIFT);
    RCC->CR &= ~(RCC_CR_PLLON | RCC_CR_HSEON);
    tree = (clock_tree){HSI_HZ, HSI_HZ, HSI_HZ};
}

static bool start_pll_from_hse(const clock_plan *plan)
{
    RCC->CR |= RCC_CR_HSEON;
    if (!wait_set(&RCC->CR, RCC_CR_HSERDY, RCC_CR_HSERDY)) {
        return false;
    }
    /* Reserved bits keep their reset values (RM0090 7.3.2). */
    RCC->PLLCFGR = (RCC->PLLCFGR & ~RCC_PLLCFGR_FIELDS) | plan->pllcfgr;
    RCC->CR |= RCC_CR_PLLON;
    if (!wait_set(&RCC->CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY)) {
        return false;
    }
    /* Wait states before the faster clock (RM0090 3.5.1), and read back. */
    FLASH_IF->ACR = plan->flash_wait_states | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
    if (!wait_set(&FLASH_IF->ACR, FLASH_ACR_LATENCY_MASK, plan->flash_wait_states)) {
        return false;
    }
    RCC->CFGR = (RCC->CFGR & ~RCC_CFGR_PRESCALER_MASK) | RCC_CFGR_HPRE_DIV1 |
                RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2;
    RCC->CFGR = (RCC->CFGR & ~RCC_CFGR_SW_MASK) | RCC_CFGR_SW_PLL;
    return wait_set(&RCC->CFGR, RCC_CFGR_SW_MASK << RCC_CFGR_SWS_SHIFT,
                    RCC_CFGR_SW_PLL << RCC_CFGR_SWS_SHIFT);
}

static void start_cycle_counter(void)
{
    COREDEBUG->DEMCR |= COREDEBUG_DEMCR_TRCENA;
    DWT->CYCCNT = 0;
    DWT->CTRL |= DWT_CTRL_CYCCNTENA;
}

void hal_clock_init(hal_clock_status *status)
{
    const clock_plan *plan = &board_clock_plan;
    bool locked = start_pll_from_hse(plan);
    if (locked) {
        tree = (clock_tree){plan->sysclk_hz, plan->sysclk_hz / 4u, plan->sysclk_hz / 2u};
    } else {
        stay_on_hsi();
    }
    start_cycle_counter();
    status->sysclk_hz = tree.sysclk_hz;
    status->fell_back = !locked;
}

uint32_t board_bus_hz(board_bus bus)
{
    return bus == BOARD_BUS_APB1 ? tree.pclk1_hz : tree.pclk2_hz;
}

uint32_t board_timer_hz(board_bus bus)
{
#ifdef STM32_EMULATED_TIMER_HZ
    (void)bus;
    return STM32_EMULATED_TIMER_HZ;
#else
    const uint32_t pclk = board_bus_hz(bus);
    return pclk == tree.sysclk_hz ? pclk : 2u * pclk;
#endif
}

void hal_wait_for_interrupt(void)
{
    __asm volatile("wfi");
}

/* DWT CYCCNT (the Cortex-M3 has it as the M4 does). QEMU does not model
 * the DWT (reads give 0), so the value there is always 0; nothing in the
 * firmware waits on it. */
uint32_t hal_cycles_I(void)
{
    return DWT->CYCCNT;
}
