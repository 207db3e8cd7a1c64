#include "estimator_q.h"

#include "fixed/qmath.h"
#include "rk4_q.h"

/* n^2 of the dating in Q16 (n in Q8 after the root). */
#define AGE2_FRAC (2u * ESTIMATOR_Q_AGE_FRAC)

void estimator_q_start_T(estimator_q *e, const model_q_consts *k, const tracker_q_gains *g,
                         uint32_t control_hz)
{
    (void)model_q_start(&e->main, k, MODEL_INTEGRATOR_RK4, 0);
    e->g = *g;
    e->control_hz = control_hz;
    e->primed = false;
    e->held_seen = false;
    e->held_cl_q29 = 0;
    e->held_step = 0u;
}

bool estimator_q_release_age_I(q31_t dv0_q24, q31_t moved_q28, uint32_t control_hz,
                               uint32_t *steps_q8)
{
    if (!((moved_q28 > 0 && dv0_q24 > 0) || (moved_q28 < 0 && dv0_q24 < 0))) {
        return false;
    }
    const uint32_t moved = moved_q28 < 0 ? 0u - (uint32_t)moved_q28 : (uint32_t)moved_q28;
    const uint32_t dv0 = dv0_q24 < 0 ? 0u - (uint32_t)dv0_q24 : (uint32_t)dv0_q24;
    /* n^2 = 2 moved / (dv0 dt) = 2 moved control_hz / dv0 */
    const uint64_t n2 = q_div_u64(2u * (uint64_t)moved * control_hz, MODEL_Q_ANGLE_FRAC, dv0,
                                  MODEL_Q_RATE_FRAC, AGE2_FRAC);
    *steps_q8 = q_sqrt_u64(n2);
    return true;
}

/* x1, x2 over one tick by RK4, the rate going linearly from rate0 to
 * rate1, the delayed rates as the model's next step reads them. */
static void advance_vortex_states(const model_q_state *s, q31_t rate0_q24, q31_t rate1_q24,
                                  model_q_x *x)
{
    const model_q_delayed p = model_q_delayed_rates(s);
    const q31_t rate_mid = (q31_t)(((q63_t)rate0_q24 + rate1_q24) >> 1);
    const model_q_consts *k = &s->k;
    const q31_t x1 = s->x.x1_q34, x2 = s->x.x2_q34;
    q31_t k1[4], k2[4];
    rk4_q_vortex_increment_I(k, x1, x2, rate0_q24, p.start_q31, &k1[0], &k2[0]);
    rk4_q_vortex_increment_I(k, rk4_q_half_I(x1, k1[0]), rk4_q_half_I(x2, k2[0]), rate_mid,
                             p.half_q31, &k1[1], &k2[1]);
    rk4_q_vortex_increment_I(k, rk4_q_half_I(x1, k1[1]), rk4_q_half_I(x2, k2[1]), rate_mid,
                             p.half_q31, &k1[2], &k2[2]);
    rk4_q_vortex_increment_I(k, q_sat((q63_t)x1 + k1[2]), q_sat((q63_t)x2 + k2[2]), rate1_q24,
                             p.end_q31, &k1[3], &k2[3]);
    x->x1_q34 = rk4_q_sum_I(x1, k1);
    x->x2_q34 = rk4_q_sum_I(x2, k2);
}

void estimator_q_release_T(estimator_q *e, q31_t phi0_q28, q31_t phi_now_q28, q31_t u_q24)
{
    model_q_state *s = &e->main;
    const model_q_consts *k = &s->k;
    q31_t cl_rest = e->held_cl_q29;
    if (!e->held_seen || s->step - e->held_step > ESTIMATOR_Q_MAX_RELEASE_AGE) {
        model_q_eval at_rest;
        model_q_evaluate(k, phi0_q28, 0, 0, &at_rest);
        cl_rest = at_rest.cl_q29;
    }
    const q31_t dv0 = rk4_q_rate_increment_I(k, phi0_q28, 0, cl_rest, u_q24);
    uint32_t n_q8;
    if (!estimator_q_release_age_I(dv0, q_sat((q63_t)phi_now_q28 - phi0_q28), e->control_hz,
                                   &n_q8) ||
        n_q8 > (ESTIMATOR_Q_MAX_RELEASE_AGE << ESTIMATOR_Q_AGE_FRAC)) {
        return; /* the model disagrees with the wing, or it is no release from rest */
    }
    /* Constant acceleration since the release: the rate a0 tau; the vortex
     * states from rest driven by p = l_ref a0 t, the delayed rate zero:
     * x2 = dt p n / 2, x1 = (c dt) (dt p) n^2 / 6. */
    const q31_t rate = q_mul(dv0, (q31_t)n_q8, ESTIMATOR_Q_AGE_FRAC);
    const q31_t p_now = model_q_row_apply1(&k->lref, rate);
    const model_q_row *r = &k->dt_x2;
    const q31_t dt_p = model_q_row_value(r, q_mla64(r->round, p_now, r->m[2]));
    const q31_t n2_q16 = (q31_t)(n_q8 * n_q8);
    const q31_t c_dt_dt_p_n2 =
        q_sat(q_round_shift(q_mul64(model_q_row_apply1(&k->dt_x1, dt_p), n2_q16), AGE2_FRAC));
    model_q_x x = s->x;
    x.phi_q28 = phi_now_q28;
    x.phidot_q24 = rate;
    x.x2_q34 = q_mul(dt_p, (q31_t)n_q8, ESTIMATOR_Q_AGE_FRAC + 1u);
    x.x1_q34 = q_mul(c_dt_dt_p_n2, RK4_Q_SIXTH_Q32, 32u);
    s->x = x;
    model_q_evaluate(k, x.phi_q28, x.phidot_q24, x.x1_q34, &s->out);
}

void estimator_q_update_T(estimator_q *e, bool have_measurement, q31_t phi_meas_q28, q31_t u_q24,
                          bool free)
{
    model_q_state *s = &e->main;
    const model_q_consts *k = &s->k;
    if (!e->primed) {
        if (!have_measurement) {
            return;
        }
        e->primed = true;
        s->x.phi_q28 = phi_meas_q28;
        s->x.phidot_q24 = 0;
        model_q_evaluate(k, s->x.phi_q28, 0, s->x.x1_q34, &s->out);
        return;
    }
    /* Predict with the model's acceleration at the estimate (constant over
     * the tick): phi + dt rate0 + dt (dt a) / 2, rate0 + dt a. */
    const q31_t rate0 = s->x.phidot_q24;
    const q31_t dv =
        free ? rk4_q_rate_increment_I(k, s->x.phi_q28, rate0, s->out.cl_q29, u_q24) : 0;
    const q31_t dphi_accel = model_q_row_apply1(&k->dt_phi, dv);
    q31_t phi = q_sat((q63_t)s->x.phi_q28 + model_q_row_apply1(&k->dt_phi, rate0) +
                      ((dphi_accel >> 1) + (dphi_accel & 1)));
    q31_t rate = q_sat((q63_t)rate0 + dv);
    if (have_measurement) {
        tracker_q_correct_I(&e->g, phi_meas_q28, &phi, &rate);
    }
    model_q_x x;
    advance_vortex_states(s, rate0, rate, &x);
    x.phi_q28 = phi;
    x.phidot_q24 = rate;
    model_q_step_to(s, &x);
    if (!free) {
        e->held_cl_q29 = s->out.cl_q29;
        e->held_step = s->step;
        e->held_seen = true;
    }
}
