#include "release.h"

#include "rmath.h"

void release_config_default(release_config *c, uint32_t control_hz)
{
    c->rest_band = 2u;
    c->release_counts = 8u;
    c->rest_ticks = control_hz / 10u;
}

void release_init_I(release_detector *d, const release_config *c)
{
    d->cfg = *c;
    d->reference = 0;
    d->rest_run = 0u;
    d->since_in_band = 0u;
    d->last_distance = 0u;
    d->primed = false;
}

/*
 * Ticks since the motion began. Released from rest under a steady moment
 * the offset grows as a (t - t0)^2 / 2, so sqrt(offset) is linear in t and
 * two offsets give t0. When the last two do not fit that (no growth), the
 * ticks since the last one within the band.
 */
static uint32_t onset(uint32_t now, uint32_t before, uint32_t since_in_band)
{
    const float root_now = rm_sqrt((float)now);
    const float growth = root_now - rm_sqrt((float)before);
    if (!(growth > 0.0f)) {
        return since_in_band;
    }
    const float ticks = root_now / growth;
    if (ticks >= 1000.0f) {
        return since_in_band;
    }
    const uint32_t rounded = (uint32_t)(ticks + 0.5f);
    return rounded < 1u ? 1u : rounded;
}

bool release_update_I(release_detector *d, int32_t position, int32_t *rest_position,
                      uint32_t *onset_ticks)
{
    if (!d->primed) {
        d->primed = true;
        d->reference = position;
        d->rest_run = 1u;
        d->since_in_band = 0u;
        return false;
    }
    const int32_t offset = position - d->reference;
    const uint32_t distance = (uint32_t)(offset < 0 ? -offset : offset);
    const bool armed = d->rest_run >= d->cfg.rest_ticks;
    if (distance <= d->cfg.rest_band) {
        if (d->rest_run < UINT32_MAX) {
            d->rest_run++;
        }
        d->since_in_band = 0u;
        d->last_distance = distance;
        return false;
    }
    d->since_in_band++;
    const uint32_t previous = d->last_distance;
    d->last_distance = distance;
    if (armed && distance > d->cfg.release_counts) {
        *rest_position = d->reference;
        *onset_ticks = onset(distance, previous, d->since_in_band);
        d->reference = position;
        d->rest_run = 0u;
        d->last_distance = 0u;
        return true;
    }
    if (!armed) {
        /* Not a long enough rest: start a new one here. */
        d->reference = position;
        d->rest_run = 1u;
        d->since_in_band = 0u;
        d->last_distance = 0u;
    }
    return false;
}

bool release_holding_I(const release_detector *d)
{
    return d->primed && d->rest_run >= d->cfg.rest_ticks;
}
