/* Fixed-point sin, cos, atan, square root and division (see qmath.h). */
#include <stdbool.h>

#include "qmath.h"

#define ONE_Q28 ((q31_t)1 << 28)
#define ONE_Q30 ((q31_t)1 << 30)
#define SAT62 (((uint64_t)1 << 62) - 1u)

/* pi/2 in Q59 (62 significant bits: the reduced angle keeps all of its
 * Q31 bits for |k| <= 5) and the other constants, rounded to nearest. */
#define HALF_PI_Q59 ((q63_t)905502432259640355)
#define TWO_OVER_PI_Q30 Q_LIT(0.63661977236758134, 30)
#define HALF_PI_Q30 Q_LIT(1.5707963267948966, 30)
#define PI_6_Q30 Q_LIT(0.52359877559829887, 30)
#define SQRT3_Q30 Q_LIT(1.7320508075688772, 30)
#define SQRT3_Q29 Q_LIT(1.7320508075688772, 29)
#define PI_Q28 Q_LIT(3.1415926535897932, 28)
#define TWO_PI_Q28 Q_LIT(6.2831853071795865, 28)
#define TAN_PI_12_Q30 Q_LIT(0.26794919243112270, 30)

static unsigned clz32(uint32_t x)
{
    return (unsigned)__builtin_clz(x); /* x != 0: one CLZ on the M3 */
}

static unsigned clz64(uint64_t x)
{
    const uint32_t hi = (uint32_t)(x >> 32);
    return hi != 0u ? clz32(hi) : 32u + clz32((uint32_t)x);
}

/* Nearest k with x = k pi/2 + r; r in Q31, |r| <= pi/4 + 2^-31. */
static int32_t reduce_quarter_turns(q31_t x_q28, q31_t *r_q31)
{
    const q63_t k = q_round_shift((q63_t)x_q28 * TWO_OVER_PI_Q30, 58);
    const q63_t r_q59 = (q63_t)x_q28 * ((q63_t)1 << 31) - k * HALF_PI_Q59;
    *r_q31 = (q31_t)q_round_shift(r_q59, 28);
    return (int32_t)k;
}

/* sin r, |r| <= pi/4 + eps, Q31 in and out: r + r z (s1 + z (s2 + ...)),
 * z = r^2, s_k = (-1)^k / (2k+1)!. */
static q31_t sin_poly_q31(q31_t r)
{
    const q31_t z = q_mul(r, r, 31);
    q31_t p = Q_LIT(-1.0 / 39916800.0, 31);
    p = Q_LIT(1.0 / 362880.0, 31) + q_mul(z, p, 31);
    p = Q_LIT(-1.0 / 5040.0, 31) + q_mul(z, p, 31);
    p = Q_LIT(1.0 / 120.0, 31) + q_mul(z, p, 31);
    p = Q_LIT(-1.0 / 6.0, 31) + q_mul(z, p, 31);
    return r + q_mul(q_mul(r, z, 31), p, 31);
}

/* cos r in Q1.30 for r in Q31: 1 + z (c1 + z (c2 + ...)), c_k = (-1)^k / (2k)!. */
static q31_t cos_poly_q30(q31_t r)
{
    const q31_t z = q_mul(r, r, 31);
    q31_t p = Q_LIT(1.0 / 479001600.0, 31);
    p = Q_LIT(-1.0 / 3628800.0, 31) + q_mul(z, p, 31);
    p = Q_LIT(1.0 / 40320.0, 31) + q_mul(z, p, 31);
    p = Q_LIT(-1.0 / 720.0, 31) + q_mul(z, p, 31);
    p = Q_LIT(1.0 / 24.0, 31) + q_mul(z, p, 31);
    p = Q_LIT(-0.5, 31) + q_mul(z, p, 31);
    return (q31_t)q_round_shift(((q63_t)1 << 31) + q_mul(z, p, 31), 1u);
}

static q31_t sin_q30_of_reduced(q31_t r_q31)
{
    return (q31_t)q_round_shift(sin_poly_q31(r_q31), 1u);
}

void q_sincos_q28(q31_t x_q28, q31_t *sin_q30, q31_t *cos_q30)
{
    q31_t r;
    const uint32_t quadrant = (uint32_t)reduce_quarter_turns(x_q28, &r) & 3u;
    const q31_t s = sin_q30_of_reduced(r);
    const q31_t c = cos_poly_q30(r);
    switch (quadrant) {
    case 0u: *sin_q30 = s; *cos_q30 = c; break;
    case 1u: *sin_q30 = c; *cos_q30 = -s; break;
    case 2u: *sin_q30 = -s; *cos_q30 = -c; break;
    default: *sin_q30 = -c; *cos_q30 = s; break;
    }
}

q31_t q_angle_wrap_q28(q63_t x_q28)
{
    if (x_q28 > PI_Q28) {
        return q_sat(x_q28 - TWO_PI_Q28);
    }
    if (x_q28 < -PI_Q28) {
        return q_sat(x_q28 + TWO_PI_Q28);
    }
    return (q31_t)x_q28;
}

q31_t q_sin_q28(q31_t x_q28)
{
    q31_t s, c;
    q_sincos_q28(x_q28, &s, &c);
    return s;
}

q31_t q_cos_q28(q31_t x_q28)
{
    q31_t s, c;
    q_sincos_q28(x_q28, &s, &c);
    return c;
}

/* atan u, |u| <= tan(pi/12) + eps, Q30 in and out: u + u w (a1 + w (a2 + ...)),
 * w = u^2, a_k = (-1)^k / (2k+1). */
static q31_t atan_poly_q30(q31_t u)
{
    const q31_t w = q_mul(u, u, 29); /* Q31 */
    q31_t p = Q_LIT(-1.0 / 15.0, 31);
    p = Q_LIT(1.0 / 13.0, 31) + q_mul(w, p, 31);
    p = Q_LIT(-1.0 / 11.0, 31) + q_mul(w, p, 31);
    p = Q_LIT(1.0 / 9.0, 31) + q_mul(w, p, 31);
    p = Q_LIT(-1.0 / 7.0, 31) + q_mul(w, p, 31);
    p = Q_LIT(1.0 / 5.0, 31) + q_mul(w, p, 31);
    p = Q_LIT(-1.0 / 3.0, 31) + q_mul(w, p, 31);
    return u + q_mul(q_mul(u, w, 31), p, 31);
}

q31_t q_atan_q28(q31_t t_q28)
{
    const uint32_t magnitude = t_q28 < 0 ? 0u - (uint32_t)t_q28 : (uint32_t)t_q28;
    const bool inverted = magnitude > (uint32_t)ONE_Q28;
    const q31_t a_q30 = inverted ? (q31_t)q_div_u64((uint64_t)ONE_Q28, 28u, magnitude, 28u, 30u)
                                 : (q31_t)(magnitude * 4u);
    q31_t angle_q30;
    if (a_q30 > TAN_PI_12_Q30) {
        const q31_t num_q30 = q_mul(a_q30, SQRT3_Q30, 30u) - ONE_Q30;
        const q31_t den_q29 = SQRT3_Q29 + (q31_t)q_round_shift(a_q30, 1u);
        angle_q30 = PI_6_Q30 + atan_poly_q30(q_div(num_q30, 30u, den_q29, 29u, 30u));
    } else {
        angle_q30 = atan_poly_q30(a_q30);
    }
    if (inverted) {
        angle_q30 = HALF_PI_Q30 - angle_q30;
    }
    const q31_t angle_q28 = (q31_t)q_round_shift(angle_q30, 2u);
    return t_q28 < 0 ? -angle_q28 : angle_q28;
}

/* round(2^62 / m) approximately, for m in [2^31, 2^32): 1/M in Q30 with
 * M = m / 2^32 in [1/2, 1). Seed from the hardware divide (2^-15
 * relative), two Newton steps r (2 - M r), each squaring the error. */
static uint32_t reciprocal_q30(uint32_t m)
{
    uint32_t r = (0xFFFFFFFFu / (m >> 16)) << 14;
    for (unsigned i = 0u; i < 2u; ++i) {
        const uint64_t two_minus_mr_q62 = ((uint64_t)1 << 63) - (uint64_t)m * r;
        const uint32_t t_q30 = (uint32_t)((two_minus_mr_q62 + ((uint64_t)1 << 31)) >> 32);
        r = (uint32_t)(((uint64_t)r * t_q30 + ((uint64_t)1 << 29)) >> 30);
    }
    return r;
}

uint64_t q_div_u64(uint64_t num, unsigned num_frac, uint32_t den, unsigned den_frac,
                   unsigned out_frac)
{
    if (den == 0u) {
        return SAT62;
    }
    /* num = num32 2^num_exp, truncated to 32 significant bits. */
    const unsigned num_zeros = clz64(num | 1u);
    const unsigned num_exp = num_zeros < 32u ? 32u - num_zeros : 0u;
    const uint32_t num32 = (uint32_t)(num >> num_exp);
    /* 1/den = reciprocal 2^(den_zeros - 62). */
    const unsigned den_zeros = clz32(den);
    const uint64_t product = (uint64_t)num32 * reciprocal_q30(den << den_zeros);
    const int shift = (int)(num_exp + den_zeros + den_frac + out_frac) - (int)num_frac - 62;
    if (product == 0u) {
        return 0u;
    }
    if (shift >= 0) {
        return shift >= 62 || product > (SAT62 >> shift) ? SAT62 : product << shift;
    }
    const unsigned right = (unsigned)-shift;
    if (right >= 64u) {
        return 0u;
    }
    const uint64_t quotient = (product + ((uint64_t)1 << (right - 1u))) >> right;
    return quotient > SAT62 ? SAT62 : quotient;
}

q31_t q_div(q31_t num, unsigned num_frac, q31_t den, unsigned den_frac, unsigned out_frac)
{
    const uint32_t un = num < 0 ? 0u - (uint32_t)num : (uint32_t)num;
    const uint32_t ud = den < 0 ? 0u - (uint32_t)den : (uint32_t)den;
    const uint64_t magnitude = q_div_u64(un, num_frac, ud, den_frac, out_frac);
    const q31_t q = magnitude > (uint64_t)INT32_MAX ? INT32_MAX : (q31_t)magnitude;
    return (num < 0) != (den < 0) ? -q : q;
}

/* Seed of 1/sqrt(M) on [1/4, 1): 2.183 - 1.28 M, Q30, relative error <= 9.8%. */
#define RSQRT_SEED_A_Q30 ((uint64_t)2343978402u)
#define RSQRT_SEED_B_Q30 ((uint64_t)1374389535u)

uint32_t q_sqrt_u64(uint64_t x)
{
    if (x == 0u) {
        return 0u;
    }
    const unsigned zeros = clz64(x) & ~1u;
    const uint32_t m = (uint32_t)((x << zeros) >> 32); /* M in Q32, M in [1/4, 1) */
    uint64_t y = RSQRT_SEED_A_Q30 - ((RSQRT_SEED_B_Q30 * m) >> 32); /* Q30 */
    for (unsigned i = 0u; i < 4u; ++i) {
        const uint64_t y2_q30 = (y * y + ((uint64_t)1 << 29)) >> 30;
        const uint64_t my2_q30 = ((uint64_t)m * y2_q30) >> 32;
        y = (y * ((uint64_t)3 * ((uint64_t)1 << 30) - my2_q30) + ((uint64_t)1 << 30)) >> 31;
    }
    /* sqrt(x) = M y 2^(32 - zeros/2), M y in Q62. */
    const unsigned shift = 30u + zeros / 2u;
    const uint64_t root = ((uint64_t)m * y + ((uint64_t)1 << (shift - 1u))) >> shift;
    return root > UINT32_MAX ? UINT32_MAX : (uint32_t)root;
}
