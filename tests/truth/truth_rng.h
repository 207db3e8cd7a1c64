/* A seeded random stream for the truth generator (splitmix64): the same
 * seed gives the same case on every machine. */
#ifndef TRUTH_RNG_H
#define TRUTH_RNG_H

#include <stdint.h>

typedef struct {
    uint64_t state;
} truth_rng;

truth_rng truth_rng_seed(uint64_t seed);
/* Uniform in [lo, hi). */
double truth_rng_uniform(truth_rng *r, double lo, double hi);
/* Standard normal (Box-Muller). */
double truth_rng_normal(truth_rng *r);
/* -1 or +1. */
double truth_rng_sign(truth_rng *r);

#endif
