/*
 * The alpha-beta correction of the FPU-less image's estimate
 * (estimator_q.h), in fixed point: both poles of the error dynamics at
 * z = r = exp(-w dt), critically damped at bandwidth w: alpha = 1 - r^2,
 * beta = (1 - r)^2 (firmware/estimator.h's gains).
 *
 *   angle  Q3.28 rad, rate Q7.24 rad/s (the model's formats, model_q.h)
 *
 * Context: control tick (I), except tracker_q_gains_make (main, uses
 * floating point: load time).
 */
#ifndef FIRMWARE_FIXED_TRACKER_Q_H
#define FIRMWARE_FIXED_TRACKER_Q_H

#include "fixed/qformat.h"

typedef struct {
    q31_t alpha_q31;     /* angle gain 1 - r^2 */
    q_scale beta_per_dt; /* residual Q3.28 rad -> rate Q7.24: (1 - r)^2 / dt */
} tracker_q_gains;

/* Gains for step dt_s and bandwidth w (0 < w dt < 2). Returns 0, or
 * MODEL_Q_ERANGE when a gain does not fit its format. */
int tracker_q_gains_make(double dt_s, double bandwidth_radps, tracker_q_gains *g);

/* The correction of a prediction (*phi_q28, *rate_q24) toward the
 * measured angle by the gains' alpha and beta. */
void tracker_q_correct_I(const tracker_q_gains *g, q31_t phi_meas_q28, q31_t *phi_q28,
                         q31_t *rate_q24);

#endif
