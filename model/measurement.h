/*
 * What the encoder reports, with the two measurement effects of
 * model_effects: measured(t) = phi(t - tau) + delta. The true angles of the
 * last steps are kept in a small ring inside the caller's struct (no heap);
 * a delay between two steps is interpolated linearly.
 *
 * Context: any; one writer (the owner). On the board it runs in the control
 * interrupt beside model_step().
 */
#ifndef MODEL_MEASUREMENT_H
#define MODEL_MEASUREMENT_H

#include <stdint.h>

#include "model.h"

/* Longest delay in steps plus two; a power of two. */
#define MODEL_MEASUREMENT_CAPACITY 256u

_Static_assert((MODEL_MEASUREMENT_CAPACITY & (MODEL_MEASUREMENT_CAPACITY - 1u)) == 0u,
               "MODEL_MEASUREMENT_CAPACITY must be a power of two");

typedef struct {
    real_t angle[MODEL_MEASUREMENT_CAPACITY]; /* true phi, one per step */
    uint32_t newest;
    uint32_t whole;   /* floor(tau / dt) */
    real_t fraction;  /* tau / dt - whole */
    real_t offset;    /* delta */
} model_measurement;

/*
 * Start at a release from phi0 (at rest before, so the past is phi0) for
 * effects fx at step dt_s. Returns 0, MODEL_EEFFECT for tau < 0 or not
 * finite, MODEL_EDT for a bad dt, or MODEL_EDELAY_CAPACITY when tau / dt + 2
 * steps do not fit.
 */
int model_measurement_init(model_measurement *m, const model_effects *fx, double dt_s, real_t phi0);

/* Record the true angle of the step just taken; returns what the encoder
 * reports now. */
real_t model_measurement_push(model_measurement *m, real_t phi);

/* What the encoder reports now, without a new step. */
real_t model_measurement_now(const model_measurement *m);

#endif
