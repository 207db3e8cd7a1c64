/*
 * On-board look-ahead: each tick predicts phi(t + H) from the current
 * estimated state (model/lookahead.h) and files it in a ring; when tick
 * t + H comes, the prediction matures and its error (measured minus
 * predicted) is reported in that tick. (The shadow, the open-loop
 * prediction from a release, runs in the main loop: shadow.h.)
 *
 * Context: control tick (T), except predictor_init (any, not concurrently
 * with the tick).
 */
#ifndef FIRMWARE_PREDICTOR_H
#define FIRMWARE_PREDICTOR_H

#include <stdbool.h>
#include <stdint.h>

#include "model.h"

/* Pending look-ahead predictions: one per tick over the horizon. */
#define PREDICTOR_RING 256u

_Static_assert((PREDICTOR_RING & (PREDICTOR_RING - 1u)) == 0u, "ring size: power of two");

typedef struct {
    uint32_t due_tick;
    float phi_rad;
} pending_prediction;

typedef struct {
    uint32_t horizon_steps;  /* H / dt */
    uint32_t stride;         /* look-ahead integration step, control steps */
    pending_prediction ring[PREDICTOR_RING];
    uint32_t ring_head;      /* next slot to fill */
    uint32_t ring_count;
} predictor;

/* What the predictor reports for one tick. */
typedef struct {
    float lookahead;    /* phi(t + H) predicted this tick */
    float lookahead_err;/* measured - prediction that matured this tick */
    bool lookahead_matured;
} prediction;

/*
 * Empty ring. horizon_steps and stride must have passed
 * model_lookahead_check() on the estimator's model state (checked by the
 * caller, which knows it).
 */
void predictor_init(predictor *pr, uint32_t horizon_steps, uint32_t stride);

/* Forget pending look-aheads (a new horizon, a new parameter set). */
void predictor_flush_T(predictor *pr, uint32_t horizon_steps);

/*
 * One tick at index `tick`: mature the look-ahead due now against
 * phi_meas, then predict from the estimate est (whose history holds the
 * estimated rate) with the torque u_next_Nm about to be applied.
 * have_measurement false (encoder reading rejected): nothing is compared.
 */
void predictor_update_T(predictor *pr, const model_state *est, uint32_t tick, bool have_measurement,
                        float phi_meas, float u_next_Nm, prediction *out);

#endif
