#ifndef HAL_CLOCK_H
#define HAL_CLOCK_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint32_t sysclk_hz; /* core clock actually running */
    bool fell_back;     /* HSE or PLL never became ready: running on HSI */
} hal_clock_status;

/* Start the clock tree (168 MHz from the PLL on the board). Every wait is
 * bounded; on timeout it stays on the internal oscillator and says so.
 * Context: reset, before interrupts are enabled. */
void hal_clock_init(hal_clock_status *status);

/* Sleep until the next interrupt (WFI on the board; returns at once on
 * the host). Context: main loop. */
void hal_wait_for_interrupt(void);

/* Free-running cycle counter of the core, wraps at 2^32.
 * Context: any (I). */
uint32_t hal_cycles_I(void);

#endif
