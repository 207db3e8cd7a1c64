/*
 * The q31 model's increments dt f(x) and the RK4 sum, for the firmware's
 * code that integrates beside the model on a history of its own (the
 * estimate's vortex states, estimator_q.h; the look-ahead, predictor_q.h):
 * model/fixed/dynamics_q.c's rows of eq. (43), each formed directly as an
 * increment in its state's format (the constants carry dt).
 *
 * Context: pure, any (I); integer only. Inline: the look-ahead calls
 * them 40 times a run.
 */
#ifndef FIRMWARE_FIXED_RK4_Q_H
#define FIRMWARE_FIXED_RK4_Q_H

#include "fixed/model_q.h"

/* 1/6 and 1/3 in Q32, the RK4 weights. */
#define RK4_Q_SIXTH_Q32 Q_LIT(1.0 / 6.0, 32)
#define RK4_Q_THIRD_Q32 Q_LIT(1.0 / 3.0, 32)

/* dt phidot'' at (phi, phidot) with C_l cl_q29 and servo torque u_q24
 * (plus the set's effect torques). */
static inline q31_t rk4_q_rate_increment_I(const model_q_consts *k, q31_t phi_q28, q31_t phidot_q24,
                                           q31_t cl_q29, q31_t u_q24)
{
    const q31_t torque_q24 =
        k->effect_torque
            ? q_sat((q63_t)u_q24 + model_q_effect_torque(&k->effects, phi_q28, phidot_q24))
            : u_q24;
    const model_q_row *r = &k->dt_phidot;
    return model_q_row_value(
        r, q_mla64(q_mla64(q_mla64(r->round, cl_q29, r->m[0]), phidot_q24, r->m[1]), torque_q24,
                   r->m[2]));
}

/* dt (x1', x2') at (x1, x2) with the rate and the delayed rate p(t - T). */
static inline void rk4_q_vortex_increment_I(const model_q_consts *k, q31_t x1_q34, q31_t x2_q34,
                                            q31_t rate_q24, q31_t p_delayed_q31, q31_t *dx1_q34,
                                            q31_t *dx2_q34)
{
    *dx1_q34 = model_q_row_apply1(&k->dt_x1, x2_q34);
    const model_q_row *r = &k->dt_x2;
    *dx2_q34 =
        model_q_row_value(r, q_mla64(q_mla64(q_mla64(r->round, x1_q34, r->m[0]), rate_q24, r->m[1]),
                                     p_delayed_q31, r->m[2]));
}

/* dt f(x) of all four states, C_l at x given. */
static inline void rk4_q_increment_I(const model_q_consts *k, const model_q_x *x,
                                     q31_t p_delayed_q31, q31_t u_q24, q31_t cl_q29, model_q_x *dx)
{
    rk4_q_vortex_increment_I(k, x->x1_q34, x->x2_q34, x->phidot_q24, p_delayed_q31, &dx->x1_q34,
                             &dx->x2_q34);
    dx->phi_q28 = model_q_row_apply1(&k->dt_phi, x->phidot_q24);
    dx->phidot_q24 = rk4_q_rate_increment_I(k, x->phi_q28, x->phidot_q24, cl_q29, u_q24);
}

/* x + dx / 2, rounded as model_q_step's stages, saturated. */
static inline q31_t rk4_q_half_I(q31_t x, q31_t dx)
{
    return q_sat((q63_t)x + ((dx >> 1) + (dx & 1)));
}

/* x + (k1 + 2 k2 + 2 k3 + k4) / 6, the weights at 2^-32, saturated. */
static inline q31_t rk4_q_sum_I(q31_t x, const q31_t k[4])
{
    q63_t sum = (q63_t)1 << 31;
    sum = q_mla64(sum, k[0], RK4_Q_SIXTH_Q32);
    sum = q_mla64(sum, k[1], RK4_Q_THIRD_Q32);
    sum = q_mla64(sum, k[2], RK4_Q_THIRD_Q32);
    sum = q_mla64(sum, k[3], RK4_Q_SIXTH_Q32);
    return q_sat((q63_t)x + (q31_t)(sum >> 32));
}

#endif
