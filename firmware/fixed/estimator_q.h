/*
 * State estimate from the encoder alone, in fixed point, for the FPU-less
 * image: firmware/estimator.h's model-aided alpha-beta filter with the
 * q31 model (model/fixed/model_q.h) in place of the float one.
 *
 * Each tick predicts angle and rate with the model's own acceleration at
 * the estimate (the q31 model's dt f row of the roll equation: Q C_l -
 * b phidot + (u + effects) / I_w, times dt), then corrects both with the
 * encoder residual by the gains of tracker_q.h (both poles of the error
 * dynamics at exp(-w dt)). Motion that follows the model is tracked with
 * no lag; the model-free tracker's rate lags an accelerating wing by
 * 2 / w (3.3 rad/s at the release of poly5_ic1 from -1.12 rad). While the
 * wing is held at rest the holder takes the moment: the caller says so
 * (`free` false) and the prediction is at constant rate. At a detected
 * release the estimate starts on the motion (estimator_q_release_T).
 *
 * x1, x2: the model's vortex-state rows (x1' = c x2, x2' = -c x1 +
 * l_ref phidot + p(t - T)) integrated by RK4 over the tick with the rate
 * linear across it and the model's own delayed rates
 * (model_q_delayed_rates); no aerodynamic evaluation for them. One
 * evaluation per tick, at the corrected estimate (the hold law's C_l).
 *
 * The estimate lives in a model_q_state (`main`): x the estimated state,
 * its history the estimated reduced rate, out the evaluation at x.
 *
 *   angle Q3.28 rad, rate Q7.24 rad/s, torque Q7.24 N m (model_q.h)
 *
 * Context: control tick (I), integer only.
 */
#ifndef FIRMWARE_FIXED_ESTIMATOR_Q_H
#define FIRMWARE_FIXED_ESTIMATOR_Q_H

#include <stdbool.h>
#include <stdint.h>

#include "fixed/model_q.h"
#include "tracker_q.h"

/* Oldest release estimator_q_release_T takes up, ticks (the M4F's). */
#define ESTIMATOR_Q_MAX_RELEASE_AGE 50u
/* Fractional bits of a release's age in steps. */
#define ESTIMATOR_Q_AGE_FRAC 8u

typedef struct {
    tracker_q_gains g;
    uint32_t control_hz;
    bool primed;        /* the first measurement has been taken */
    bool held_seen;     /* a tick was held at rest since the start */
    q31_t held_cl_q29;  /* C_l at the estimate on the last such tick */
    uint32_t held_step; /* its main.step */
    model_q_state main;
} estimator_q;

/* Start from the constants k at rest (unprimed: the next measurement sets
 * the angle), the filter's gains g, ticking at control_hz. */
void estimator_q_start_T(estimator_q *e, const model_q_consts *k, const tracker_q_gains *g,
                         uint32_t control_hz);

/*
 * Steps since a wing released from rest at phi0 left it, when it has moved
 * moved_q28 since with rate increment dv0_q24 per step at rest there
 * (released from rest it moves a0 t^2 / 2, so n^2 = 2 moved / (a0 dt^2)),
 * in Q(ESTIMATOR_Q_AGE_FRAC). False when a0 is zero or points the other way
 * (not a release the model recognises). Integer only.
 */
bool estimator_q_release_age_I(q31_t dv0_q24, q31_t moved_q28, uint32_t control_hz,
                               uint32_t *steps_q8);

/*
 * A release from rest at phi0_q28 was detected with the wing now at
 * phi_now_q28, torque u_q24 since: the estimate starts on the motion, as
 * estimator_release_I does (rate a0 tau, x2 = l_ref a0 tau^2 / 2,
 * x1 = c l_ref a0 tau^3 / 6, tau dated by estimator_q_release_age_I with C_l
 * of the last tick held at rest, or a new evaluation at phi0). Left as it
 * is when the model does not recognise the release or it is older than
 * ESTIMATOR_Q_MAX_RELEASE_AGE ticks.
 */
void estimator_q_release_T(estimator_q *e, q31_t phi0_q28, q31_t phi_now_q28, q31_t u_q24);

/*
 * One tick: predict over the period just ended, in which the servo applied
 * u_q24 (with the model's acceleration when free, else at constant rate);
 * with have_measurement, correct with phi_meas_q28, else coast. Then the
 * vortex states, the history and the evaluation at the new estimate.
 */
void estimator_q_update_T(estimator_q *e, bool have_measurement, q31_t phi_meas_q28, q31_t u_q24,
                          bool free);

#endif
