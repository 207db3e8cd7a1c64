#include "tick_watch.h"

#include "hal.h"

/* Ticks missing for this many periods make the loop unhealthy. */
#define HEALTH_TIMEOUT_PERIODS 4u

void tick_watch_init(tick_watch *w)
{
    w->seen_tick = 0u;
    w->seen_cycles = hal_cycles_I();
}

void tick_watch_update(tick_watch *w, uint32_t tick)
{
    if (tick != w->seen_tick) {
        w->seen_tick = tick;
        w->seen_cycles = hal_cycles_I();
    }
}

bool tick_watch_on_time(const tick_watch *w, uint32_t sysclk_hz, uint32_t control_hz)
{
    const uint32_t since = hal_cycles_I() - w->seen_cycles;
    const uint32_t timeout = sysclk_hz / control_hz * HEALTH_TIMEOUT_PERIODS;
    return since < timeout;
}
