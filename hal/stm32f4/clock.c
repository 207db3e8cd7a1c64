/*
 * RCC: 168 MHz from the HSE crystal through the main PLL (RM0090 6.3.2):
 * VCO input HSE / M = 2 MHz (the value RM0090 recommends against PLL
 * jitter), VCO = 2 MHz x 168 = 336 MHz, SYSCLK = VCO / 2 = 168 MHz,
 * USB/SDIO clock VCO / 7 = 48 MHz; AHB /1, APB1 /4 (42 MHz, the limit),
 * APB2 /2 (84 MHz, the limit); 5 flash wait states (RM0090 table 10 for
 * 2.7-3.6 V at 150-168 MHz).
 *
 * Every wait is a bounded spin. On a timeout the clock stays on HSI
 * (16 MHz, all prescalers 1) and reports fell_back: QEMU's RCC reads 0, so
 * the emulated board always takes that path.
 */
#include "hal_clock.h"

#include <stdbool.h>

#include "clock_tree.h"
#include "regs_core.h"
#include "regs_rcc.h"

#define HSI_HZ 16000000u
#define SYSCLK_PLL_HZ 168000000u
#define PLL_INPUT_HZ 2000000u
#define PLL_M (BOARD_HSE_HZ / PLL_INPUT_HZ)
#define PLL_N (2u * SYSCLK_PLL_HZ / PLL_INPUT_HZ)
#define PLL_P_DIV2 0u
#define PLL_Q 7u
#define FLASH_WAIT_STATES 5u

_Static_assert(BOARD_HSE_HZ >= 4000000u && BOARD_HSE_HZ <= 26000000u,
               "HSE crystal outside 4..26 MHz (DS8626 table 36)");
_Static_assert(BOARD_HSE_HZ % PLL_INPUT_HZ == 0u, "HSE must be a multiple of 2 MHz");
_Static_assert(PLL_M >= 2u && PLL_M <= 63u, "PLLM out of range");
_Static_assert(PLL_N >= 50u && PLL_N <= 432u, "PLLN out of range");
_Static_assert(PLL_INPUT_HZ * PLL_N / PLL_Q == 48000000u, "USB clock must be 48 MHz");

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

static bool start_pll_from_hse(void)
{
    RCC->CR |= RCC_CR_HSEON;
    if (!wait_set(&RCC->CR, RCC_CR_HSERDY, RCC_CR_HSERDY)) {
        return false;
    }
    /* Reserved bits keep their reset values (RM0090 7.3.2). */
    RCC->PLLCFGR = (RCC->PLLCFGR & ~RCC_PLLCFGR_FIELDS) | (PLL_M << RCC_PLLCFGR_M_SHIFT) |
                   /* every field written, P = /2 (code 0) included */
                   /* cppcheck-suppress badBitmaskCheck */
                   (PLL_N << RCC_PLLCFGR_N_SHIFT) | (PLL_P_DIV2 << RCC_PLLCFGR_P_SHIFT) |
                   RCC_PLLCFGR_SRC_HSE | (PLL_Q << RCC_PLLCFGR_Q_SHIFT);
    RCC->CR |= RCC_CR_PLLON;
    if (!wait_set(&RCC->CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY)) {
        return false;
    }
    /* Wait states before the faster clock (RM0090 3.5.1), and read back. */
    FLASH_IF->ACR = FLASH_WAIT_STATES | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
    if (!wait_set(&FLASH_IF->ACR, FLASH_ACR_LATENCY_MASK, FLASH_WAIT_STATES)) {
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
    bool locked = start_pll_from_hse();
    if (locked) {
        tree = (clock_tree){SYSCLK_PLL_HZ, SYSCLK_PLL_HZ / 4u, SYSCLK_PLL_HZ / 2u};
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

/* DWT CYCCNT. QEMU does not model the DWT (reads give 0), so the value
 * there is always 0; nothing in the firmware waits on it. */
uint32_t hal_cycles_I(void)
{
    return DWT->CYCCNT;
}
