#include "safety.h"

#include "rmath.h"

void safety_config_default(safety_config *c)
{
    c->torque_limit_Nm = 5.0f;
    /* A full-scale reversal (-5 to +5 N m) spread over five 1 ms periods
     * instead of one; every profile the commands allow at moderate
     * amplitude (a +-0.8 N m PRBS bit, a 1.25 N m step) still passes in one. */
    c->slew_Nm_per_s = 2000.0f;
    /* The paper's releases start at +-1.12 rad; the stops are beyond. */
    c->phi_min_rad = -1.4f;
    c->phi_max_rad = 1.4f;
    /* 16 counts is 6 mrad at 16384 counts per turn; 10 ticks keeps one
     * fast tick between two counts from looking stuck. */
    c->stuck_travel_counts = 16.0f;
    c->stuck_min_ticks = 10u;
}

void safety_init(safety *s, const safety_config *c, float dt, float counts_per_rad)
{
    s->cfg = *c;
    s->dt = dt;
    s->counts_per_rad = counts_per_rad;
    s->torque_Nm = 0.0f;
    s->saturated_ticks = 0u;
    s->slew_ticks = 0u;
    s->trips = 0u;
    safety_clear_T(s);
}

void safety_clear_T(safety *s)
{
    s->faults = 0u;
    s->primed = false;
    s->last_position = 0;
    s->still_ticks = 0u;
    s->predicted_counts = 0.0f;
}

static void latch(safety *s, uint32_t fault)
{
    if ((s->faults & fault) == 0u) {
        s->faults |= fault;
        s->trips++;
    }
}

/* True when the model has predicted enough travel that the encoder should
 * have shown some, and it has shown none. */
static bool encoder_stuck(safety *s, const safety_inputs *in)
{
    if (!s->primed || in->position != s->last_position) {
        s->primed = true;
        s->last_position = in->position;
        s->still_ticks = 0u;
        s->predicted_counts = 0.0f;
        return false;
    }
    const float rate = in->predicted_rate_radps;
    const float step = (rate < 0.0f ? -rate : rate) * s->dt * s->counts_per_rad;
    if (rm_isfinite(step)) {
        s->predicted_counts += step;
    }
    s->still_ticks++;
    return s->still_ticks >= s->cfg.stuck_min_ticks &&
           s->predicted_counts >= s->cfg.stuck_travel_counts;
}

uint32_t safety_check_T(safety *s, const safety_inputs *in)
{
    if (in->running && !(in->phi_rad >= s->cfg.phi_min_rad && in->phi_rad <= s->cfg.phi_max_rad)) {
        latch(s, SAFETY_FAULT_LIMIT);
    }
    if (in->running && in->has_envelope && in->outside_envelope) {
        latch(s, SAFETY_FAULT_ENVELOPE);
    }
    if (encoder_stuck(s, in)) {
        latch(s, SAFETY_FAULT_STUCK);
    }
    return s->faults;
}

float safety_torque_T(safety *s, float requested_Nm, bool running)
{
    if (running && !rm_isfinite(requested_Nm)) {
        latch(s, SAFETY_FAULT_TORQUE);
    }
    if (!running || s->faults != 0u) {
        s->torque_Nm = 0.0f;
        return 0.0f;
    }
    const float limit = s->cfg.torque_limit_Nm;
    float u = requested_Nm;
    if (u > limit || u < -limit) {
        u = u > limit ? limit : -limit;
        s->saturated_ticks++;
    }
    const float max_step = s->cfg.slew_Nm_per_s * s->dt;
    const float change = u - s->torque_Nm;
    if (change > max_step || change < -max_step) {
        u = s->torque_Nm + (change > max_step ? max_step : -max_step);
        s->slew_ticks++;
    }
    s->torque_Nm = u;
    return u;
}
