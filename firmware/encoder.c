#include "encoder.h"

void encoder_init(encoder *e, uint16_t max_step_counts)
{
    e->last_raw = 0u;
    e->primed = false;
    e->position = 0;
    e->max_step_counts = max_step_counts;
    e->jumps = 0u;
    e->reject_run = 0u;
    e->fault = false;
}

void encoder_restart_T(encoder *e)
{
    const uint32_t jumps = e->jumps;
    encoder_init(e, e->max_step_counts);
    e->jumps = jumps;
}

bool encoder_update_T(encoder *e, uint16_t raw)
{
    if (!e->primed) {
        e->primed = true;
        e->last_raw = raw;
        e->position = (int32_t)(int16_t)raw;
        return true;
    }
    /* Modulo-2^16 difference read as signed: correct across the wrap in
     * both directions. */
    const int32_t step = (int32_t)(int16_t)(uint16_t)(raw - e->last_raw);
    const int32_t magnitude = step < 0 ? -step : step;
    if (magnitude > (int32_t)e->max_step_counts) {
        e->jumps++;
        e->reject_run++;
        if (e->reject_run >= ENCODER_FAULT_RUN) {
            e->fault = true;
        }
        return false;
    }
    e->reject_run = 0u;
    e->last_raw = raw;
    e->position += step;
    return true;
}

uint16_t encoder_max_step(float max_rate_radps, uint32_t counts_per_rev, uint32_t control_hz)
{
    const float two_pi = 6.28318530717958647692f;
    const float counts = max_rate_radps * (float)counts_per_rev / (two_pi * (float)control_hz);
    if (!(counts >= 1.0f)) {
        return 1u;
    }
    if (counts >= 32767.0f) {
        return 32767u;
    }
    return (uint16_t)(counts + 1.0f);
}
