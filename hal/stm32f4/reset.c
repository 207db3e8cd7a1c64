/*
 * Reset cause from RCC_CSR (RM0090 section 7.3.21; the F2's RM0033 has the
 * same bits). The flags are read once and cleared with RMVF.
 */
#include "hal_reset.h"

#include <stdbool.h>

#include "regs_rcc.h"
#include "reset_count.h"

/* Startup does not touch .noinit: the record outlives a system reset. */
static reset_record kept __attribute__((section(".noinit")));

/* Main context only. */
static bool latched;
static hal_reset_info info;

static uint32_t flags_of(uint32_t csr)
{
    static const struct {
        uint32_t csr_bit;
        uint32_t flag;
    } map[] = {
        {RCC_CSR_PORRSTF, HAL_RESET_POWER_ON},   {RCC_CSR_BORRSTF, HAL_RESET_BROWN_OUT},
        {RCC_CSR_IWDGRSTF, HAL_RESET_WATCHDOG},  {RCC_CSR_WWDGRSTF, HAL_RESET_WINDOW_WATCHDOG},
        {RCC_CSR_SFTRSTF, HAL_RESET_SOFTWARE},   {RCC_CSR_LPWRRSTF, HAL_RESET_LOW_POWER},
        {RCC_CSR_PINRSTF, HAL_RESET_PIN},
    };
    uint32_t flags = 0u;
    for (unsigned i = 0; i < sizeof map / sizeof map[0]; ++i) {
        flags |= (csr & map[i].csr_bit) != 0u ? map[i].flag : 0u;
    }
    return flags;
}

hal_reset_info hal_reset_cause(void)
{
    if (!latched) {
        info.flags = flags_of(RCC->CSR);
        RCC->CSR |= RCC_CSR_RMVF;
        info.restarts = reset_count_restart(&kept, info.flags);
        latched = true;
    }
    return info;
}
