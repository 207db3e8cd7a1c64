/*
 * State estimate from the encoder alone.
 *
 * Angle and rate: an alpha-beta tracking filter, the steady-state Kalman
 * filter of a constant-rate target. Differencing the encoder would turn one
 * count (3.8e-4 rad) into 0.38 rad/s of noise at 1 kHz; the filter's gains
 * put both poles of its error dynamics at z = exp(-w dt) (critically damped,
 * bandwidth w), which low-passes the quantization above w. It is a type-2
 * loop: a constant rate and a constant angular acceleration are tracked
 * with zero steady-state rate error, so the rate has no first-order lag; the
 * transfer from the true rate, (2 w s + w^2) / (s + w)^2, has a group delay
 * of 0 at DC and an amplitude gain of 1.0004 at 2.4 Hz for w = 150 rad/s
 * (the rig's roll mode), rising to +2 dB near w. Its price is a rate error
 * that follows the jerk, (2/w^2 * d3phi/dt3) once settled.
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

/*
 * One tick: with have_measurement, correct with phi_meas_rad; without (the
 * encoder reading was rejected), coast on the predicted angle. Then advance
 * x1, x2 and push the rate into the history.
 */
void estimator_update_I(estimator *e, bool have_measurement, float phi_meas_rad);

#endif
