/* Fixed-point atan, angle wrap, square root and division (see qmath.h). */
#include "qmath.h"

#define ONE_Q28 ((q31_t)1 << 28)
#define SAT62 (((uint64_t)1 << 62) - 1u)
#define PI_Q28 Q_LIT(3.1415926535897932, 28)
#define TWO_PI_Q28 Q_LIT(6.2831853071795865, 28)

static unsigned clz64(uint64_t x)
{
    const uint32_t hi = (uint32_t)(x >> 32);
    return hi != 0u ? q_clz32(hi) : 32u + q_clz32((uint32_t)x);
}

q31_t q_atan_q28(q31_t t_q28)
{
    const uint32_t magnitude = t_q28 < 0 ? 0u - (uint32_t)t_q28 : (uint32_t)t_q28;
    q31_t angle_q30;
    if (magnitude <= (uint32_t)ONE_Q28) {
        angle_q30 = (q_atan_unit_q31(magnitude << 3) + 1) >> 1;
    } else {
        /* t = M 2^(4 - z) with M in [1/2, 1): 1/t in Q31 is (1/M in Q30) / 2^(3 - z) */
        const unsigned zeros = q_clz32(magnitude); /* 1 .. 3 */
        const uint32_t inverse_q31 = q_recip_norm(magnitude << zeros) >> (3u - zeros);
        angle_q30 = Q_HALF_PI_Q30 - ((q_atan_unit_q31(inverse_q31) + 1) >> 1);
    }
    const q31_t angle_q28 = (angle_q30 + 2) >> 2;
    return t_q28 < 0 ? -angle_q28 : angle_q28;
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
    const unsigned den_zeros = q_clz32(den);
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
