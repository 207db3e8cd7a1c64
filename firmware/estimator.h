/*
 * State estimate from the encoder alone.
 *
 * Angle and rate: a model-aided alpha-beta filter. Each tick predicts the
 * angle and rate with the model's own acceleration at the estimate
 * (Q C_l - b phidot + torque / I_w, model_derivative), then corrects both
 * with the encoder residual. Differencing the encoder would turn one count
 * (3.8e-4 rad) into 0.38 rad/s of noise at 1 kHz; the gains put both poles
 * of the error dynamics at z = exp(-w dt) (critically damped, bandwidth w),
 * so quantization above w is filtered out (measured at a steady 2 rad/s:
 * 0.0026 rad/s rms against 0.18 rad/s for differencing). A plain
 * alpha-beta filter (constant-rate prediction) would lag: its rate is the
 * true rate through w^2 / (s + w)^2, a delay of 2 / w (discretely
 * dt (alpha / beta - 1/2) = 12.9 ms at w = 150 rad/s, 1 kHz; 3.3 rad/s of
 * error at the 255 rad/s^2 of a release from -1.12 rad). With the model's
 * acceleration in the prediction, motion that follows the model is tracked
 * with no lag, and only the model's error da is seen through the filter:
 * a rate error of 2 da / w once settled. While the wing is held at rest
 * (before a release) the model's moment is taken by the holder, not the
 * wing: the caller says so (`free` false) and the prediction is the plain
 * constant-rate one. At a detected release the caller says so
 * (estimator_release_T), so the estimate starts on the motion instead of
 * chasing it.
 *
 * x1, x2: the model's own vortex-state equations (x1' = c x2,
 * x2' = -c x1 + p(t) + p(t - T)) driven by the estimated rate, the rate
 * linear across each tick, with RK4 as the model integrates them; the
 * equations are linear, so the step is a 2 x 5 matrix prepared at init,
 * and needs no aerodynamic evaluation. They depend
 * only on the rate history, so they are observable from the encoder alone.
 *
 * The estimate lives in a model_state (`main`): its x is the estimated
 * state, its history the estimated reduced rate, its out the aerodynamic
 * evaluation at the estimate. model/lookahead.h reads it directly.
 *
 * Context: control tick (T), except where noted.
 */
#ifndef FIRMWARE_ESTIMATOR_H
#define FIRMWARE_ESTIMATOR_H

#include <stdbool.h>

#include "model.h"

/* Oldest release estimator_release_T takes up, ticks. */
#define ESTIMATOR_MAX_RELEASE_AGE 50u
/* x1, x2 and the forcing l_ref phidot + p(t - T) at a tick's start,
 * middle and end. */
#define VORTEX_INPUTS 5u

typedef struct {
    /* The per-tick constants first: near the struct's start, each is one
     * load with an immediate offset on the M4. */
    real_t vortex_map[2][VORTEX_INPUTS]; /* one tick's RK4 step of (x1, x2) */
    float alpha;     /* angle gain */
    float beta;      /* rate gain times dt */
    float beta_per_dt;
    float dt;
    bool primed;     /* the first measurement has been taken */
    bool held_seen;       /* a tick was held at rest since init */
    real_t held_cl;       /* C_l at the estimate on the last such tick */
    uint32_t held_step;   /* its main.step */
    model_state main;
} estimator;

/* Bind to p (validated at dt_s, must outlive e) with filter bandwidth
 * bandwidth_radps; the rig is at rest. Returns 0 or a negative
 * enum model_error. Context: any, not concurrently with the tick. */
int estimator_init(estimator *e, const model_params *p, double dt_s, float bandwidth_radps);

/* estimator_init in the halves model_prepare and model_start split
 * model_init into: prepare (validates p at dt_s; 0 or a negative enum
 * model_error) where time does not matter, start in the control tick from
 * constants prepare made for p. */
int estimator_prepare(model_consts *k, const model_params *p, double dt_s);
void estimator_start_T(estimator *e, const model_params *p, const model_consts *k,
                       float bandwidth_radps);

/*
 * A release from rest at phi0_rad was detected with the wing now at
 * phi_now_rad, torque u_Nm applied since: start the estimate on the motion
 * instead of chasing it. Released from rest, the wing leaves phi0 as
 * a0 tau^2 / 2 (a0: the model's acceleration at rest at phi0), which dates
 * the release, tau = sqrt(2 (phi_now - phi0) / a0), and gives the rate
 * a0 tau and the vortex states x2 = l_ref a0 tau^2 / 2,
 * x1 = c l_ref a0 tau^3 / 6. a0 comes from the evaluation of the last
 * tick held at rest (a new one at phi0 if there was none within
 * ESTIMATOR_MAX_RELEASE_AGE ticks); one evaluation at the new state. Left
 * as it is when a0 points the other way or tau is over
 * ESTIMATOR_MAX_RELEASE_AGE ticks (not a release from rest the model
 * recognises).
 */
void estimator_release_T(estimator *e, float phi0_rad, float phi_now_rad, float u_Nm);

/*
 * One tick: predict over the period just ended, in which the servo applied
 * u_Nm (with the model's acceleration when free, else at constant rate);
 * with have_measurement, correct with phi_meas_rad; without (the
 * encoder reading was rejected), coast on the prediction. Then advance
 * x1, x2 and push the rate into the history.
 */
void estimator_update_T(estimator *e, bool have_measurement, float phi_meas_rad, float u_Nm,
                        bool free);

#endif
