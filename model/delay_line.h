/*
 * Delay line of the reduced roll rate: a circular buffer of one sample per
 * step, held inside the caller's model_state (no heap). A delay that is
 * not a whole number of steps is read between two samples.
 *
 * The capacity is a compile-time power of two so that the index wraps with
 * a mask. The firmware sets it for its finest control step (T = 0.25 s at
 * 0.5 ms needs 502 samples: 512); the host default covers T = 0.25 s at the
 * 0.025 ms steps used for converged reference solutions.
 *
 * Context: any; one writer (the owner of the model_state).
 */
#ifndef MODEL_DELAY_LINE_H
#define MODEL_DELAY_LINE_H

#include <stdint.h>

#include "real.h"

#ifndef MODEL_DELAY_CAPACITY
#define MODEL_DELAY_CAPACITY 16384u
#endif

_Static_assert((MODEL_DELAY_CAPACITY & (MODEL_DELAY_CAPACITY - 1u)) == 0u,
               "MODEL_DELAY_CAPACITY must be a power of two");
_Static_assert(MODEL_DELAY_CAPACITY >= 4u, "MODEL_DELAY_CAPACITY too small for RK4");

typedef struct {
    real_t sample[MODEL_DELAY_CAPACITY];
    uint32_t newest; /* index of the sample pushed last */
} model_delay_line;

/* Fill the whole history with value (the rig at rest: 0). */
void delay_line_reset(model_delay_line *d, real_t value);

/* Append the sample of the step just taken. */
static inline void delay_line_push(model_delay_line *d, real_t value)
{
    d->newest = (d->newest + 1u) & (MODEL_DELAY_CAPACITY - 1u);
    d->sample[d->newest] = value;
}

/* The sample pushed `age` pushes ago (age 0 is the newest);
 * age < MODEL_DELAY_CAPACITY. */
static inline real_t delay_line_at(const model_delay_line *d, uint32_t age)
{
    return d->sample[(d->newest - age) & (MODEL_DELAY_CAPACITY - 1u)];
}

/*
 * Between samples: the value `fraction` of the way from the sample of age
 * `age` to the older one of age + 1 (0 <= fraction < 1; age + 1 <
 * MODEL_DELAY_CAPACITY), by linear interpolation. Its error for a smooth
 * signal y is at most dt^2 max|y''| / 8: for the reduced rate at the board's
 * 1 ms step it moves the angle by 0.005 of a count over 5 s
 * (tests/test_delay_line.c, docs/model-library.md).
 */
static inline real_t delay_line_between(const model_delay_line *d, uint32_t age, real_t fraction)
{
    const real_t at_age = delay_line_at(d, age);
    return at_age + fraction * (delay_line_at(d, age + 1u) - at_age);
}

#endif
