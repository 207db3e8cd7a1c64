/*
 * Independent watchdog, clocked by the LSI (32 kHz nominal, 17..47 kHz over
 * parts and temperature: DS8626 table 42, so the real timeout lies between
 * 0.68x and 1.9x the request).
 */
#include "hal_watchdog.h"

#include "hal_errors.h"
#include "regs_iwdg.h"

#define LSI_HZ 32000u
#define RELOAD_MAX 4096u
#define PRESCALER_MAX_LOG2 6u /* divider 4 << 6 = 256 */
#define UPDATE_SPINS 100000u  /* PR/RLR updates take 5 LSI periods (~160 us) */

int hal_watchdog_start(uint32_t timeout_ms)
{
    uint32_t log2_div = 0;
    uint64_t ticks = 0;
    for (; log2_div <= PRESCALER_MAX_LOG2; ++log2_div) {
        ticks = (uint64_t)timeout_ms * LSI_HZ / (1000u * (4u << log2_div));
        if (ticks <= RELOAD_MAX) {
            break;
        }
    }
    if (timeout_ms == 0u || ticks == 0u || log2_div > PRESCALER_MAX_LOG2) {
        return HAL_EINVAL;
    }
    IWDG->KR = IWDG_KEY_START;
    IWDG->KR = IWDG_KEY_UNLOCK;
    IWDG->PR = log2_div;
    IWDG->RLR = (uint32_t)ticks - 1u;
    uint32_t spin = 0;
    while ((IWDG->SR & (IWDG_SR_PVU | IWDG_SR_RVU)) != 0u && spin < UPDATE_SPINS) {
        ++spin;
    }
    IWDG->KR = IWDG_KEY_REFRESH;
    return spin < UPDATE_SPINS ? HAL_OK : HAL_ETIMEOUT;
}

void hal_watchdog_refresh(void)
{
    IWDG->KR = IWDG_KEY_REFRESH;
}
