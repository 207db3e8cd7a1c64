/*
 * Angle and rate of the wing from the encoder, in fixed point, for the
 * FPU-less image: a plain alpha-beta filter (constant-rate prediction)
 * with both poles of its error dynamics at z = r = exp(-w dt), critically
 * damped at bandwidth w: alpha = 1 - r^2, beta = (1 - r)^2.
 *
 * Unlike the M4F estimator (firmware/estimator.h) it has no model in its
 * prediction, so it lags an accelerating wing (the rate by about
 * 2 / w); the M3 image uses it for the hold law at rest and for status,
 * and the shadow model (app_q.h) for the prediction.
 *
 *   angle  Q3.28 rad, rate Q7.24 rad/s (the model's formats, model_q.h)
 *
 * Context: control tick (T), except tracker_q_gains_make (main, uses
 * floating point: load time).
 */
#ifndef FIRMWARE_FIXED_TRACKER_Q_H
#define FIRMWARE_FIXED_TRACKER_Q_H

#include <stdbool.h>

#include "fixed/qformat.h"

typedef struct {
    q31_t alpha_q31;     /* angle gain 1 - r^2 */
    q_scale beta_per_dt; /* residual Q3.28 rad -> rate Q7.24: (1 - r)^2 / dt */
    q_scale dt;          /* rate Q7.24 -> angle Q3.28: dt */
} tracker_q_gains;

typedef struct {
    tracker_q_gains g;
    q31_t phi_q28;
    q31_t rate_q24;
    bool primed;
} tracker_q;

/* Gains for step dt_s and bandwidth w (0 < w dt < 2). Returns 0, or
 * MODEL_Q_ERANGE when a gain does not fit its format. */
int tracker_q_gains_make(double dt_s, double bandwidth_radps, tracker_q_gains *g);

/* Unprimed: the next measurement sets the angle, the rate starts at 0. */
void tracker_q_init_T(tracker_q *t, const tracker_q_gains *g);

/* One tick: predict, then correct with phi_meas when the reading was
 * accepted (a rejected reading leaves the prediction). */
void tracker_q_update_T(tracker_q *t, bool accepted, q31_t phi_meas_q28);

/* The correction alone, on a prediction made elsewhere (the model's, for
 * the hold law: app_q.h): *phi_q28 and *rate_q24 move toward phi_meas by
 * the gains' alpha and beta. */
void tracker_q_correct_I(const tracker_q_gains *g, q31_t phi_meas_q28, q31_t *phi_q28,
                         q31_t *rate_q24);

#endif
