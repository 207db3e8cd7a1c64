/*
 * On-board prediction.
 *
 * Shadow mode: from a release (detected, or commanded) the model runs in
 * parallel with the wing, started at the measured release angle at rest,
 * and driven by the same servo torque. Each tick it gives the predicted
 * angle, both breakdown locations, C_l, and the innovation (measured minus
 * predicted).
 *
 * A release is detected a few ticks after the wing began to move. Released
 * from rest, the wing leaves phi0 as a0 tau^2 / 2, with a0 the model's
 * acceleration at rest at phi0; the angle moved since, |phi - phi0|, then
 * dates the release: tau = sqrt(2 |phi - phi0| / |a0|), to a fraction of a
 * tick (the detection offset is 8 counts or more, so half a count of
 * quantization is at most 3 % of it, 1.5 % of tau). The shadow starts at
 * rest at phi0 at t - tau and is brought to now: the fraction of a tick
 * from the second-order start phi0 + a0 s^2 / 2, then whole model steps
 * (at most PREDICTOR_MAX_CATCH_UP). When a0 does not point the way the wing
 * went (the model disagrees), the detector's count of ticks out of the
 * band is used instead.
 *
 * Look-ahead: each tick predicts phi(t + H) from the current estimated
 * state (model/lookahead.h) and files it in a ring; when tick t + H comes,
 * the prediction matures and its error (measured minus predicted) is
 * reported in that tick.
 *
 * Context: control tick (I), except predictor_init (any, not concurrently
 * with the tick).
 */
#ifndef FIRMWARE_PREDICTOR_H
#define FIRMWARE_PREDICTOR_H

#include <stdbool.h>
#include <stdint.h>

#include "model.h"

/* Pending look-ahead predictions: one per tick over the horizon. */
#define PREDICTOR_RING 256u
#define PREDICTOR_MAX_CATCH_UP 50u

_Static_assert((PREDICTOR_RING & (PREDICTOR_RING - 1u)) == 0u, "ring size: power of two");

typedef struct {
    uint32_t due_tick;
    float phi_rad;
} pending_prediction;

typedef struct {
    model_state shadow;
    bool shadow_active;
    bool shadow_fresh;       /* started this tick: already at this tick's time */
    bool shadow_fault;       /* the shadow went non-finite and stopped */
    uint32_t horizon_steps;  /* H / dt */
    uint32_t stride;         /* look-ahead integration step, control steps */
    pending_prediction ring[PREDICTOR_RING];
    uint32_t ring_head;      /* next slot to fill */
    uint32_t ring_count;
} predictor;

/* What the predictor reports for one tick. */
typedef struct {
    float phi_pred;     /* shadow angle; 0 while idle */
    float xvb_r, xvb_l, cl;
    float innovation;   /* measured - shadow; 0 while idle */
    float lookahead;    /* phi(t + H) predicted this tick */
    float lookahead_err;/* measured - prediction that matured this tick */
    bool lookahead_matured;
} prediction;

/*
 * Idle shadow, empty ring. horizon_steps and stride must have passed
 * model_lookahead_check() on the estimator's model state (checked by the
 * caller, which knows it).
 */
void predictor_init(predictor *pr, uint32_t horizon_steps, uint32_t stride);

/*
 * Start the shadow: released from rest at phi0 (held until then), the wing
 * is at phi_now; fallback_ticks dates the release when the model cannot.
 * Torque u_Nm since. Use phi_now == phi0 for "released now". Returns 0 or a
 * negative enum model_error.
 */
int predictor_start_shadow_I(predictor *pr, const model_params *p, double dt_s, float phi0,
                             float phi_now, uint32_t fallback_ticks, float u_Nm);

/* Forget pending look-aheads (a new horizon, a new parameter set). */
void predictor_flush_I(predictor *pr, uint32_t horizon_steps);

/*
 * One tick at index `tick`: step the shadow over the period just ended with
 * the torque u_prev_Nm applied in it, compare with phi_meas, mature the
 * look-ahead due now, then predict from the estimate est (whose history
 * holds the estimated rate) with the torque u_next_Nm about to be applied.
 * have_measurement false (encoder reading rejected): nothing is compared.
 */
void predictor_update_I(predictor *pr, const model_state *est, uint32_t tick, bool have_measurement,
                        float phi_meas, float u_prev_Nm, float u_next_Nm, prediction *out);

#endif
