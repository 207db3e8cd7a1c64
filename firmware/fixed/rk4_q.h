/*
 * The q31 model's increments dt f(x) and the RK4 sum, for the firmware's
 * code that integrates beside the model on a history of its own (the
 * estimate's vortex states, estimator_q.h; the look-ahead, predictor_q.h):
 * model/fixed/dynamics_q.c's rows of eq. (43), each formed directly as an
 * increment in its state's format (the constants carry dt).
 *
 * Context: pure, any (I); integer only.
 */
#ifndef FIRMWARE_FIXED_RK4_Q_H
#define FIRMWARE_FIXED_RK4_Q_H

#include "fixed/model_q.h"

/* dt phidot'' at (phi, phidot) with C_l cl_q29 and servo torque u_q24
 * (plus the set's effect torques). */
q31_t rk4_q_rate_increment_I(const model_q_consts *k, q31_t phi_q28, q31_t phidot_q24, q31_t cl_q29,
                             q31_t u_q24);

/* dt (x1', x2') at (x1, x2) with the rate and the delayed rate p(t - T). */
void rk4_q_vortex_increment_I(const model_q_consts *k, q31_t x1_q34, q31_t x2_q34, q31_t rate_q24,
                              q31_t p_delayed_q31, q31_t *dx1_q34, q31_t *dx2_q34);

/* dt f(x) of all four states, C_l at x given. */
void rk4_q_increment_I(const model_q_consts *k, const model_q_x *x, q31_t p_delayed_q31,
                       q31_t u_q24, q31_t cl_q29, model_q_x *dx);

/* x + dx / 2, rounded as model_q_step's stages, saturated. */
q31_t rk4_q_half_I(q31_t x, q31_t dx);

/* x + (k1 + 2 k2 + 2 k3 + k4) / 6, the weights at 2^-32, saturated. */
q31_t rk4_q_sum_I(q31_t x, const q31_t k[4]);

#endif
