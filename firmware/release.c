#include "release.h"

void release_config_default(release_config *c, uint32_t control_hz)
{
    c->rest_band = 2u;
    c->release_counts = 8u;
    c->rest_ticks = control_hz / 10u;
    c->window_ticks = control_hz * 3u / 100u;
}

void release_init_T(release_detector *d, const release_config *c)
{
    d->cfg = *c;
    d->reference = 0;
    d->rest_run = 0u;
    d->since_in_band = 0u;
    d->in_band = false;
    d->settled = false;
    d->primed = false;
}

bool release_update_T(release_detector *d, int32_t position, int32_t *rest_position,
                      uint32_t *ticks_out)
{
    if (!d->primed) {
        d->primed = true;
        d->in_band = true;
        d->settled = true;
        d->reference = position;
        d->rest_run = 1u;
        d->since_in_band = 0u;
        return false;
    }
    const int32_t offset = position - d->reference;
    const uint32_t distance = (uint32_t)(offset < 0 ? -offset : offset);
    const bool armed = d->rest_run >= d->cfg.rest_ticks;
    d->in_band = distance <= d->cfg.rest_band;
    if (d->in_band) {
        if (d->rest_run < UINT32_MAX) {
            d->rest_run++;
        }
        d->settled |= d->rest_run >= d->cfg.rest_ticks;
        d->since_in_band = 0u;
        return false;
    }
    d->since_in_band++;
    d->settled = false;
    if (armed && distance > d->cfg.release_counts) {
        *rest_position = d->reference;
        *ticks_out = d->since_in_band;
        d->reference = position;
        d->rest_run = 0u;
        return true;
    }
    if (!armed || d->since_in_band > d->cfg.window_ticks) {
        /* Not a long enough rest, or too slow for a release: drift. Start a
         * new rest here. */
        d->reference = position;
        d->rest_run = 1u;
        d->since_in_band = 0u;
    }
    return false;
}

bool release_at_rest_I(const release_detector *d)
{
    return d->primed && d->in_band && d->settled;
}
