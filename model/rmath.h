/*
 * The model's own elementary functions.
 *
 * newlib and glibc round sinf/cosf/atanf differently (up to 1 ULP), which
 * would make the board and the host diverge bit by bit. These are written
 * here with + - * / and sqrt only, which IEEE 754 defines exactly, so the
 * float32 build gives the same bits on the Cortex-M4F and on x86-64.
 *
 * Error against the float64 functions (tests/test_rmath.c measures it):
 *   rm_sin, rm_cos, rm_sincos  |err| <= 2.4e-7 for |x| <= 8 (NaN past 800)
 *   rm_sincos_small            the same, for |x| <= RM_SINCOS_TABLE_MAX
 *   rm_atan                    |err| <= 2.4e-7 for all finite x
 *   rm_atan_small              |err| <= 6e-8 for |x| <= RM_ATAN_SMALL_MAX
 * The float64 build forwards to the C library: it is the reference.
 *
 * The kernels are inline: the evaluation calls them once per step on the
 * board, where a call costs as much as the polynomial.
 *
 * Context: pure functions, callable from any context that may use the FPU.
 */
#ifndef MODEL_RMATH_H
#define MODEL_RMATH_H

#include <math.h>
#include <stdint.h>

#include "real.h"

#ifdef MODEL_REAL_DOUBLE
static inline real_t rm_sin(real_t x) { return sin(x); }
static inline real_t rm_cos(real_t x) { return cos(x); }
static inline void rm_sincos(real_t x, real_t *s, real_t *c)
{
    *s = sin(x);
    *c = cos(x);
}
static inline void rm_sincos_small(real_t x, real_t *s, real_t *c) { rm_sincos(x, s, c); }
#define RM_SINCOS_TABLE_MAX 4.0
static inline real_t rm_atan(real_t x) { return atan(x); }
#define RM_ATAN_SMALL_MAX 0.5
static inline real_t rm_atan_small(real_t x) { return atan(x); }
static inline real_t rm_sqrt(real_t x) { return sqrt(x); }
static inline int rm_isfinite(real_t x) { return isfinite(x); }
static inline real_t rm_fabs(real_t x) { return fabs(x); }
#else

/* pi/2 = RM_PIO2_HI + RM_PIO2_MID + RM_PIO2_LO (Cody-Waite); the first two
 * have few enough significant bits that k * RM_PIO2_HI and k * RM_PIO2_MID
 * are exact for |k| < 2^9, so the reduced argument is exact to float
 * precision for |x| up to about 800. */
#define RM_PIO2_HI  1.5703125f
#define RM_PIO2_MID 4.8375129699707031e-4f
#define RM_PIO2_LO  7.5497899548918821e-8f
#define RM_TWO_OVER_PI 0.63661977236758134f
/* Beyond this rm_sincos_reduced() returns NaN (k would leave the exact range). */
#define RM_SINCOS_REDUCED_MAX 800.0f
/* Adding and subtracting 1.5 * 2^23 rounds a float of magnitude below 2^22
 * to the nearest integer (ties to even) in two exact IEEE operations. */
#define RM_ROUND_MAGIC 12582912.0f

/* Exact (a sign-bit operation): one VABS.F32. */
static inline float rm_fabs_f(float x) { return fabsf(x); }

/* Minimax polynomials on |r| <= pi/4: degree 7 (sin) and 8 (cos). */
static inline float rm_sin_kernel(float r)
{
    const float z = r * r;
    return r + r * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
}

static inline float rm_cos_kernel(float r)
{
    const float z = r * r;
    return 1.0f - 0.5f * z +
           z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
}

/* sin and cos of x from one reduction by the nearest multiple k of pi/2. */
/* Inline in every caller: a call would give the caller a frame. */
#define RM_INLINE static inline __attribute__((always_inline))

RM_INLINE void rm_sincos_reduced(float x, float *s, float *c)
{
    if (!(rm_fabs_f(x) <= RM_SINCOS_REDUCED_MAX)) {
        /* NaN, without an out-of-range conversion: (x - x) / (x - x) is
         * 0/0 for finite x and NaN for inf and NaN alike. */
        /* cppcheck-suppress duplicateExpression */
        *s = (x - x) / (x - x);
        *c = *s;
        return;
    }
    const float kf = (x * RM_TWO_OVER_PI + RM_ROUND_MAGIC) - RM_ROUND_MAGIC;
    const float r = ((x - kf * RM_PIO2_HI) - kf * RM_PIO2_MID) - kf * RM_PIO2_LO;
    const uint32_t quadrant = (uint32_t)(int32_t)kf;
    const float sr = rm_sin_kernel(r);
    const float cr = rm_cos_kernel(r);
    const float sv = (quadrant & 1u) != 0u ? cr : sr;
    const float cv = (quadrant & 1u) != 0u ? sr : cr;
    *s = (quadrant & 2u) != 0u ? -sv : sv;
    *c = ((quadrant + 1u) & 2u) != 0u ? -cv : cv;
}

/* sin and cos of i/32, i = -RM_SINCOS_HALF .. RM_SINCOS_HALF, rounded once
 * to float (bench/gen_sincos_table.c): row i + RM_SINCOS_HALF, 2 KiB of
 * flash. */
#define RM_SINCOS_HALF 128
#define RM_SINCOS_TABLE_MAX 4.0f
extern const float rm_sincos_table[2 * RM_SINCOS_HALF + 1][2];

/* Adding 1.5 * 2^18 (ulp 1/32) to |x| < 2^17 rounds x to the nearest
 * multiple of 1/32, ties to even: the same rounding as adding
 * RM_ROUND_MAGIC to 32 x, since scaling by 32 is exact. */
#define RM_SINCOS_GRID_MAGIC 393216.0f
/* Its bit pattern: the sum's bits minus these count the multiples of 1/32. */
#define RM_SINCOS_GRID_MAGIC_BITS 0x48C00000u

/*
 * sin and cos of x for |x| <= RM_SINCOS_TABLE_MAX (every roll angle of the
 * rig): x = i/32 + delta, |delta| <= 1/64, exactly (Sterbenz), then angle
 * addition with the tabulated sin, cos of i/32 and the series
 * delta - delta^3/6, 1 - delta^2/2 (truncation below 3e-9): a third of the
 * instructions of a reduction by pi/2. One addition finds i/32 and, in its
 * bits, i: two operations fewer between x and delta than scaling x by 32,
 * and no float-to-integer conversion before the table load.
 */
static inline void rm_sincos_small(float x, float *s, float *c)
{
    const union {
        float f;
        uint32_t bits;
    } shifted = {x + RM_SINCOS_GRID_MAGIC};
    const float nearest = shifted.f - RM_SINCOS_GRID_MAGIC; /* i/32, exact */
    const float delta = x - nearest;
    const float z = delta * delta;
    const float sin_delta = delta + delta * z * -1.6666666667e-1f;
    const float cos_delta = 1.0f - 0.5f * z;
    const int32_t i = (int32_t)shifted.bits - (int32_t)RM_SINCOS_GRID_MAGIC_BITS;
    const float *row = rm_sincos_table[i + RM_SINCOS_HALF];
    *s = row[0] * cos_delta + row[1] * sin_delta;
    *c = row[1] * cos_delta - row[0] * sin_delta;
}

/* sin and cos of any x: rm_sincos_small() where it applies. */
static inline void rm_sincos(float x, float *s, float *c)
{
    if (rm_fabs_f(x) <= RM_SINCOS_TABLE_MAX) {
        rm_sincos_small(x, s, c);
    } else {
        rm_sincos_reduced(x, s, c);
    }
}

float rm_sin(float x);
float rm_cos(float x);

#define RM_TAN_3PI_8 2.414213562373095f
#define RM_TAN_PI_8  0.4142135623730950f
#define RM_PI_2      1.5707963267948966f
#define RM_PI_4      0.7853981633974483f

/* Reduction by atan(x) = pi/2 - atan(1/x) and atan(x) = pi/4 +
 * atan((x - 1)/(x + 1)) to |r| <= tan(pi/8), then an odd minimax
 * polynomial of degree 9. */
RM_INLINE float rm_atan(float x)
{
    const float ax = x < 0.0f ? -x : x;
    float base;
    float r;
    if (ax > RM_TAN_3PI_8) {
        base = RM_PI_2;
        r = -1.0f / ax;
    } else if (ax > RM_TAN_PI_8) {
        base = RM_PI_4;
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

/* Largest |x| for rm_atan_small(). */
#define RM_ATAN_SMALL_MAX 0.5f

/* atan(x) for |x| <= RM_ATAN_SMALL_MAX, |err| <= 6e-8: an odd minimax
 * polynomial of degree 9 (bench/fit_atan.c), no reduction, no branch. */
static inline float rm_atan_small(float x)
{
    const float z = x * x;
    return x + x * z * (-3.3331122994e-1f + z * (1.9925051928e-1f +
                                                   z * (-1.3425512612e-1f + z * 6.8523049355e-2f)));
}

/* sqrtf is correctly rounded by IEEE 754; with -fno-math-errno it is one
 * VSQRT.F32 on the M4F and one SQRTSS on x86-64. */
static inline real_t rm_sqrt(real_t x) { return sqrtf(x); }
static inline int rm_isfinite(real_t x) { return isfinite(x); }
static inline real_t rm_fabs(real_t x) { return rm_fabs_f(x); }
#endif

#endif
