#ifndef HAL_TICK_H
#define HAL_TICK_H

#include <stdint.h>

typedef void (*hal_tick_handler)(void);

/* Call handler from the control-timer interrupt rate_hz times a second.
 * The handler is the only interrupt code allowed to use the FPU.
 * Returns HAL_OK or HAL_EINVAL for a rate the timer cannot make. */
int hal_tick_start(uint32_t rate_hz, hal_tick_handler handler);

void hal_tick_stop(void);

#endif
