/* Torques of the effects that residual tracing can add to the roll equation. */
#include "model.h"
#include "rmath.h"

static real_t friction_direction(real_t phidot, real_t band)
{
    if (band > REAL_C(0.0) && phidot < band && phidot > -band) {
        return phidot / band;
    }
    if (phidot > REAL_C(0.0)) {
        return REAL_C(1.0);
    }
    return phidot < REAL_C(0.0) ? REAL_C(-1.0) : REAL_C(0.0);
}

real_t model_effect_torque(const model_effects *fx, real_t phi, real_t phidot)
{
    real_t torque = REAL_C(0.0);
    if (fx->coulomb_Nm != REAL_C(0.0)) {
        torque -= fx->coulomb_Nm * friction_direction(phidot, fx->stiction_band_radps);
    }
    if (fx->quad_damping_Nms2 != REAL_C(0.0)) {
        torque -= fx->quad_damping_Nms2 * phidot * (phidot < REAL_C(0.0) ? -phidot : phidot);
    }
    if (fx->imbalance_Nm != REAL_C(0.0)) {
        torque -= fx->imbalance_Nm * rm_sin(phi + fx->imbalance_phase_rad);
    }
    return torque;
}
