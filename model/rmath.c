/*
 * float32 sine, cosine and arctangent from + - * / only (see rmath.h).
 *
 * sin/cos: reduction to [-pi/4, pi/4] by a multiple of pi/2 with pi/2 split
 * in three parts (Cody-Waite), so the reduced argument is exact to float
 * precision for |x| up to a few thousand; then minimax polynomials of
 * degree 7 (sin) and 8 (cos) on that interval.
 * atan: reduction by atan(x) = pi/2 - atan(1/x) and
 * atan(x) = pi/4 + atan((x - 1)/(x + 1)) to |x| <= tan(pi/8), then an odd
 * minimax polynomial of degree 9.
 */
#include "rmath.h"

#ifndef MODEL_REAL_DOUBLE

/* pi/2 = PIO2_HI + PIO2_MID + PIO2_LO; the first two have few enough
 * significant bits that k * PIO2_HI and k * PIO2_MID are exact for |k| < 2^9. */
#define PIO2_HI  1.5703125f
#define PIO2_MID 4.8375129699707031e-4f
#define PIO2_LO  7.5497899548918821e-8f
#define TWO_OVER_PI 0.63661977236758134f

static float sin_poly(float r)
{
    const float z = r * r;
    return r + r * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
}

static float cos_poly(float r)
{
    const float z = r * r;
    return 1.0f - 0.5f * z +
           z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
}

/* Quadrant k of x and the reduced argument r = x - k pi/2. */
static int reduce_pio2(float x, float *r)
{
    const float kf = x * TWO_OVER_PI;
    const int k = (int)(kf >= 0.0f ? kf + 0.5f : kf - 0.5f);
    const float fk = (float)k;
    *r = ((x - fk * PIO2_HI) - fk * PIO2_MID) - fk * PIO2_LO;
    return k;
}

float rm_sin(float x)
{
    float r;
    const int k = reduce_pio2(x, &r);
    switch (k & 3) {
    case 0: return sin_poly(r);
    case 1: return cos_poly(r);
    case 2: return -sin_poly(r);
    default: return -cos_poly(r);
    }
}

float rm_cos(float x)
{
    float r;
    const int k = reduce_pio2(x, &r);
    switch (k & 3) {
    case 0: return cos_poly(r);
    case 1: return -sin_poly(r);
    case 2: return -cos_poly(r);
    default: return sin_poly(r);
    }
}

#define TAN_3PI_8 2.414213562373095f
#define TAN_PI_8  0.4142135623730950f
#define PI_2      1.5707963267948966f
#define PI_4      0.7853981633974483f

float rm_atan(float x)
{
    const float ax = x < 0.0f ? -x : x;
    float base;
    float r;
    if (ax > TAN_3PI_8) {
        base = PI_2;
        r = -1.0f / ax;
    } else if (ax > TAN_PI_8) {
        base = PI_4;
        r = (ax - 1.0f) / (ax + 1.0f);
    } else {
        base = 0.0f;
        r = ax;
    }
    const float z = r * r;
    const float y = base + (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z -
                            3.33329491539e-1f) * z * r + r;
    return x < 0.0f ? -y : y;
}

#endif
