/* splitmix64 (truth_rng.h). */
#include "truth_rng.h"

#include <math.h>

truth_rng truth_rng_seed(uint64_t seed)
{
    truth_rng r = {seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull};
    return r;
}

static uint64_t next(truth_rng *r)
{
    uint64_t z = (r->state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double truth_rng_uniform(truth_rng *r, double lo, double hi)
{
    const double u = (double)(next(r) >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
}

double truth_rng_normal(truth_rng *r)
{
    const double u1 = truth_rng_uniform(r, 0x1.0p-53, 1.0);
    const double u2 = truth_rng_uniform(r, 0.0, 1.0);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

double truth_rng_sign(truth_rng *r) { return truth_rng_uniform(r, 0.0, 1.0) < 0.5 ? -1.0 : 1.0; }
