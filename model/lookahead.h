/*
 * Look-ahead: the state H = horizon_steps * dt after a given state, without
 * copying the model's history.
 *
 * For H < T the delayed reduced rate p(t + tau - T), 0 <= tau <= H, has
 * already happened: it is in s's delay line at age (T - tau) / dt.
 * So a prediction needs only the current state and read access to the
 * history it shares with the estimate, nothing allocated, nothing copied.
 * The prediction integrates with classical RK4 at a step of `stride`
 * control steps (coarser than the control step: H / (stride dt) steps per
 * prediction is what the tick can afford); the servo torque is held over
 * the horizon.
 *
 * Context: pure; any context that may use the FPU (the control tick).
 */
#ifndef MODEL_LOOKAHEAD_H
#define MODEL_LOOKAHEAD_H

#include <stdint.h>

#include "model.h"

/* Negative error codes of model_lookahead_check(). */
enum model_lookahead_error {
    MODEL_LOOKAHEAD_OK = 0,
    MODEL_LOOKAHEAD_ESTRIDE = -1,  /* stride 0, or horizon not a multiple of it */
    MODEL_LOOKAHEAD_EHORIZON = -2, /* horizon 0, or horizon + 1 > delay steps:
                                      the delayed rate would lie in the future */
};

/* Whether model_lookahead() may be called with these steps on s. */
int model_lookahead_check(const model_state *s, uint32_t horizon_steps, uint32_t stride);

/*
 * Predict from x0 at the time of s's newest history sample (age 0 is p at
 * x0's time) horizon_steps control steps ahead with torque u_Nm held; the
 * steps must have passed model_lookahead_check(). *x_end is the predicted
 * state.
 */
void model_lookahead(const model_state *s, const model_x *x0, real_t u_Nm, uint32_t horizon_steps,
                     uint32_t stride, model_x *x_end);

#endif
