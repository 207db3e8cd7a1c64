/* The added effects' torque in fixed point, as model/effects.c. */
#include "model_q.h"
#include "qmath.h"

#define ONE_Q30 ((q31_t)1 << 30)

/* sign(phidot), or phidot / band inside the stiction band; Q1.30. */
static q31_t friction_direction_q30(const model_q_effects *fx, q31_t phidot_q24)
{
    if (fx->band_q24 > 0 && phidot_q24 < fx->band_q24 && phidot_q24 > -fx->band_q24) {
        return q_scale_apply(phidot_q24, fx->inv_band);
    }
    if (phidot_q24 > 0) {
        return ONE_Q30;
    }
    return phidot_q24 < 0 ? -ONE_Q30 : 0;
}

q31_t model_q_effect_torque(const model_q_effects *fx, q31_t phi_q28, q31_t phidot_q24)
{
    q63_t torque_q24 = 0;
    if (fx->coulomb.mant != 0) {
        torque_q24 -= q_scale_apply64(friction_direction_q30(fx, phidot_q24), fx->coulomb);
    }
    if (fx->quad.mant != 0) {
        const q31_t magnitude_q24 = phidot_q24 < 0 ? q_sat(-(q63_t)phidot_q24) : phidot_q24;
        torque_q24 -= q_mul(q_scale_apply(phidot_q24, fx->quad), magnitude_q24, 24u);
    }
    if (fx->imbalance.mant != 0) {
        const q31_t angle_q28 = q_angle_wrap_q28((q63_t)phi_q28 + fx->imbalance_phase_q28);
        torque_q24 -= q_scale_apply64(q_sin_q28(angle_q28), fx->imbalance);
    }
    return q_sat(torque_q24);
}
