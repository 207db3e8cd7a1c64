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
 * constant-rate one. At a release the caller hands over the shadow model's
 * caught-up state (estimator_adopt_I), so the estimate starts on the
 * motion instead of chasing it.
 *
 * x1, x2: the model's own vortex-state equations (x1' = c x2,
 * x2' = -c x1 + p(t) + p(t - T)) driven by the estimated rate through
 * model_derivative() with RK4, the rate linear across each tick. They depend
 * only on the rate history, so they are observable from the encoder alone.
 *
 * The estimate lives in a model_state (`main`): its x is the estimated
 * state, its history the estimated reduced rate, its out the aerodynamic
 * evaluation at the estimate. model/lookahead.h reads it directly.
 *
 * Context: control tick (I), except where noted.
 */
#ifndef FIRMWARE_ESTIMATOR_H
#define FIRMWARE_ESTIMATOR_H

#include <stdbool.h>

#include "model.h"

typedef struct {
    model_state main;
    float alpha;     /* angle gain */
    float beta;      /* rate gain times dt */
    float dt;
    bool primed;     /* the first measurement has been taken */
} estimator;

/* Bind to p (validated at dt_s, must outlive e) with filter bandwidth
 * bandwidth_radps; the rig is at rest. Returns 0 or a negative
 * enum model_error. Context: any, not concurrently with the tick. */
int estimator_init(estimator *e, const model_params *p, double dt_s, float bandwidth_radps);

/* Take x as the estimate now (a release: the shadow's state). */
void estimator_adopt_I(estimator *e, const model_x *x);

/*
 * One tick: predict over the period just ended, in which the servo applied
 * u_Nm (with the model's acceleration when free, else at constant rate);
 * with have_measurement, correct with phi_meas_rad; without (the
 * encoder reading was rejected), coast on the prediction. Then advance
 * x1, x2 and push the rate into the history.
 */
void estimator_update_I(estimator *e, bool have_measurement, float phi_meas_rad, float u_Nm,
                        bool free);

#endif
