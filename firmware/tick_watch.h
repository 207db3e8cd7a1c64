/*
 * Whether control ticks keep time, for both applications. Main's side:
 * ticks arriving on time, the condition on which the main loop refreshes
 * the watchdog (app_healthy, app_q_healthy); main watches the tick counter
 * the tick advances and dates each change in core cycles. The tick's side:
 * its own cost, the longest and the overruns (tick_watch_cost_T).
 */
#ifndef FIRMWARE_TICK_WATCH_H
#define FIRMWARE_TICK_WATCH_H

#include <stdbool.h>
#include <stdint.h>

#include "hal_clock.h"

typedef struct {
    uint32_t seen_tick;   /* the tick counter when main last looked */
    uint32_t seen_cycles; /* hal_cycles_I() when it last changed */
} tick_watch;

/* Start watching now, at tick 0. Context: main loop. */
void tick_watch_init(tick_watch *w);

/* Note the tick counter (read once by the caller). Context: main loop. */
void tick_watch_update(tick_watch *w, uint32_t tick);

/* The last change is less than a few control periods old. Context: main
 * loop. */
bool tick_watch_on_time(const tick_watch *w, uint32_t sysclk_hz, uint32_t control_hz);

/* One tick's cost, from start_cycles (hal_cycles_I() at its start) to now:
 * raises *cycles_max to it, counts it in *overruns when longer than
 * period_cycles. Integer only; inline, so that the tick costs no call
 * more than when each tick wrote it out. Context: control tick (T). */
static inline void tick_watch_cost_T(uint32_t start_cycles, uint32_t period_cycles,
                                     uint32_t *cycles_max, uint32_t *overruns)
{
    const uint32_t cycles = hal_cycles_I() - start_cycles;
    if (cycles > *cycles_max) {
        *cycles_max = cycles;
    }
    if (cycles > period_cycles) {
        (*overruns)++;
    }
}

#endif
