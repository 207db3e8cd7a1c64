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

void model_q_stick_start(model_q_state *s)
{
    s->stuck = s->k.effects.breakaway.mant != 0;
}

/* The wing at rest at phi_q28 (C_l = cl_q29 there) is held: the torques
 * other than its friction, u + I_w Q C_l + the effects at rest, within the
 * breakaway, compared as the step's rate increments. */
static bool held_q(const model_q_consts *k, q31_t phi_q28, q31_t cl_q29, q31_t u_q24)
{
    const q31_t other_q24 =
        q_sat((q63_t)u_q24 + model_q_effect_torque(&k->effects, phi_q28, 0));
    const q63_t increment = q_scale_apply64(cl_q29, k->dt_Q) + q_scale_apply64(other_q24, k->dt_inv_I);
    const q63_t limit = q_scale_apply64(q_scale_apply(ONE_Q30, k->effects.breakaway), k->dt_inv_I);
    return increment <= limit && increment >= -limit;
}

void model_q_stick_slip(model_q_state *s, const model_q_x *before, q31_t u_q24)
{
    if (s->k.effects.breakaway.mant == 0) {
        return;
    }
    if (s->stuck && held_q(&s->k, before->phi_q28, s->out.cl_q29, u_q24)) {
        s->x.phi_q28 = before->phi_q28;
        s->x.phidot_q24 = 0;
        return;
    }
    s->stuck = false;
    const q31_t rate = s->x.phidot_q24;
    const bool through_zero =
        (before->phidot_q24 > 0 && rate <= 0) || (before->phidot_q24 < 0 && rate >= 0);
    if (!through_zero) {
        return;
    }
    model_q_eval at_rest;
    model_q_evaluate(&s->k, s->x.phi_q28, 0, s->x.x1_q34, &at_rest);
    if (held_q(&s->k, s->x.phi_q28, at_rest.cl_q29, u_q24)) {
        s->stuck = true;
        s->x.phidot_q24 = 0;
    }
}
