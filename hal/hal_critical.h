#ifndef HAL_CRITICAL_H
#define HAL_CRITICAL_H

#include <stdint.h>

/* Mask interrupts; returns the previous mask for hal_critical_exit_I().
 * Nests. Context: any (I). */
uint32_t hal_critical_enter_I(void);
void hal_critical_exit_I(uint32_t saved);

#endif
