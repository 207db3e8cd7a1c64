#ifndef HAL_WATCHDOG_H
#define HAL_WATCHDOG_H

#include <stdint.h>

/* Start the independent watchdog with the given timeout; once started it
 * cannot be stopped. Returns HAL_OK or HAL_EINVAL. */
int hal_watchdog_start(uint32_t timeout_ms);

/* Refresh it. Call only from a loop that has just proven itself healthy.
 * Context: main loop. */
void hal_watchdog_refresh(void);

#endif
