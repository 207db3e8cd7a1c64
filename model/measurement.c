/* The measured angle, phi(t - tau) + delta (measurement.h). */
#include "measurement.h"

#include <math.h>

#include "rmath.h"

int model_measurement_init(model_measurement *m, const model_effects *fx, double dt_s, real_t phi0)
{
    const double tau = (double)fx->measurement_delay_s;
    if (!isfinite(tau) || tau < 0.0 || !rm_isfinite(fx->encoder_offset_rad)) {
        return MODEL_EEFFECT;
    }
    if (!isfinite(dt_s) || !(dt_s > 0.0)) {
        return MODEL_EDT;
    }
    const double steps = tau / dt_s;
    if (steps + 2.0 > (double)MODEL_MEASUREMENT_CAPACITY) {
        return MODEL_EDELAY_CAPACITY;
    }
    m->whole = (uint32_t)floor(steps);
    m->fraction = (real_t)(steps - (double)m->whole);
    m->offset = fx->encoder_offset_rad;
    m->newest = 0u;
    for (uint32_t i = 0u; i < MODEL_MEASUREMENT_CAPACITY; ++i) {
        m->angle[i] = phi0;
    }
    return MODEL_OK;
}

static real_t angle_at(const model_measurement *m, uint32_t age)
{
    return m->angle[(m->newest - age) & (MODEL_MEASUREMENT_CAPACITY - 1u)];
}

real_t model_measurement_now(const model_measurement *m)
{
    const real_t newer = angle_at(m, m->whole);
    const real_t older = angle_at(m, m->whole + 1u);
    return newer + m->fraction * (older - newer) + m->offset;
}

real_t model_measurement_push(model_measurement *m, real_t phi)
{
    m->newest = (m->newest + 1u) & (MODEL_MEASUREMENT_CAPACITY - 1u);
    m->angle[m->newest] = phi;
    return model_measurement_now(m);
}
