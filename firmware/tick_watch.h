/*
 * Whether control ticks are arriving on time: the condition on which each
 * application's main loop refreshes the watchdog (app_healthy,
 * app_q_healthy). Main watches the tick counter the tick advances and
 * dates each change in core cycles. Context: main loop.
 */
#ifndef FIRMWARE_TICK_WATCH_H
#define FIRMWARE_TICK_WATCH_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint32_t seen_tick;   /* the tick counter when main last looked */
    uint32_t seen_cycles; /* hal_cycles_I() when it last changed */
} tick_watch;

/* Start watching now, at tick 0. */
void tick_watch_init(tick_watch *w);

/* Note the tick counter (read once by the caller). */
void tick_watch_update(tick_watch *w, uint32_t tick);

/* The last change is less than a few control periods old. */
bool tick_watch_on_time(const tick_watch *w, uint32_t sysclk_hz, uint32_t control_hz);

#endif
