/*
 * Elementary functions in fixed point, integer arithmetic only (no FPU, no
 * soft-float library), same bits on every target. The ones the evaluation
 * calls per step are inline here, on the tables of qtables.h.
 *
 * Error bounds (tests/test_fixed_qmath.c measures them against the C
 * library in double over the whole stated domain):
 *   q_sin_q28, q_cos_q28,  |x| < 8 rad (all of Q3.28)    |err| <= 2.0e-9
 *   q_sincos_q28
 *   q_atan_q28             all of Q3.28                   |err| <= 4.0e-9
 *   q_atan_q30             |t| < 2                        |err| <= 1.5e-9
 *   q_recip_norm           M in [1/2, 1)                  relative <= 1.0e-9
 *   q_rsqrt_norm           M in [1/4, 1)                  relative <= 1.0e-9
 *   q_sqrt_u64             all of uint64                  |err| <= 2^-29 sqrt(x) + 1
 *   q_div_u64              quotient below 2^62            |err| <= 2^-28 relative + 1 LSB
 * (an LSB of Q1.30 is 9.3e-10, of Q3.28 3.7e-9).
 *
 * Method. sin/cos: x = k 2 pi/512 + r with |r| <= pi/512 (k from one
 * multiply, r exact in wrapping 32-bit arithmetic from 2 pi/512 held to 52
 * bits), then sin(a + r) = S (1 - r^2/2) + C (r - r^3/6) with S, C =
 * sin a, cos a from the 512-entry table; the terms dropped are below
 * 6e-11. atan: on [0, 1] a degree-4 polynomial per 1/32 segment (Horner,
 * one multiply-accumulate per term); above 1, pi/2 - atan(1/t).
 * Reciprocal and reciprocal square root of a normalised M: the best line
 * on M's 1/256 segment (error 7.6e-6 and 1.1e-5 relative), then one
 * Newton step, which squares it. No data-dependent loop anywhere: the time
 * depends on the data only through a reduction's branch.
 *
 * Context: pure functions, any context.
 */
#ifndef MODEL_FIXED_QMATH_H
#define MODEL_FIXED_QMATH_H

#include <stdint.h>

#include "qformat.h"
#include "qtables.h"

/* Leading zeros of x != 0 (one CLZ on the M3; a short routine on the M0). */
static inline unsigned q_clz32(uint32_t x)
{
    return (unsigned)__builtin_clz(x);
}

/* (c 2^32 + a b) / 2^32 rounded: one SMLAL. The caller's formats keep the
 * sum inside 64 bits. */
static inline q31_t q_mla_hi(q31_t c, q31_t a, q31_t b)
{
    return (q31_t)(q_mla64((q63_t)c * ((q63_t)1 << 32) + 0x80000000, a, b) >> 32);
}

/* c + a b / 2^32 rounded down: one SMULL and an add, where the level's
 * rounding is far below the result's. */
static inline q31_t q_mla_hi_floor(q31_t c, q31_t a, q31_t b)
{
    return c + (q31_t)(q_mul64(a, b) >> 32);
}

/* 512 / (2 pi) in Q24, and 2 pi / 512 in Q31 as an integer part and the
 * fraction in Q21 (the remainder's two-part constant). */
#define Q_TABLE_STEPS_PER_RAD_Q24 1367130551
#define Q_TABLE_STEP_Q31 26353589u
#define Q_TABLE_STEP_FRAC_Q21 559194

/* sin(x) and cos(x) in Q1.30 of an angle x in Q3.28. */
static inline void q_sincos_q28(q31_t x_q28, q31_t *sin_q30, q31_t *cos_q30)
{
    const int32_t k =
        ((int32_t)(q_mul64(x_q28, Q_TABLE_STEPS_PER_RAD_Q24) >> 32) + (1 << 19)) >> 20;
    /* x - k 2 pi/512 in Q31: exact modulo 2^32, and the result is small. */
    const q31_t r = (q31_t)(((uint32_t)x_q28 << 3) - (uint32_t)k * Q_TABLE_STEP_Q31 -
                            (uint32_t)((k * Q_TABLE_STEP_FRAC_Q21 + (1 << 20)) >> 21));
    const q31_t s = q_sin_table[(uint32_t)k & (Q_SIN_TABLE_SIZE - 1u)];
    const q31_t c = q_sin_table[((uint32_t)k + Q_SIN_TABLE_SIZE / 4u) & (Q_SIN_TABLE_SIZE - 1u)];
    const q31_t half_r2 = q_mla_hi(0, r, r); /* r^2/2 in Q31 */
    const q31_t third = (q31_t)(q_umul64((uint32_t)half_r2, 0xAAAAAAABu) >> 33);
    const q31_t r_less_cube = r - q_mla_hi(0, r, 2 * third); /* r - r^3/6 */
    const q63_t half = (q63_t)1 << 31;
    *sin_q30 = (q31_t)(q_mla64(q_mla64((q63_t)s * half + half, c, r_less_cube), s, -half_r2) >> 32);
    *cos_q30 = (q31_t)(q_mla64(q_mla64((q63_t)c * half + half, s, -r_less_cube), c, -half_r2) >> 32);
}

static inline q31_t q_sin_q28(q31_t x_q28)
{
    q31_t s, c;
    q_sincos_q28(x_q28, &s, &c);
    return s;
}

static inline q31_t q_cos_q28(q31_t x_q28)
{
    q31_t s, c;
    q_sincos_q28(x_q28, &s, &c);
    return c;
}

/* 1/M in Q30 (in (1, 2]) of M = m 2^-32, m in [2^31, 2^32). */
static inline uint32_t q_recip_norm(uint32_t m)
{
    const uint32_t *seed = q_recip_seed[(m >> 24) & (Q_RECIP_SEGMENTS - 1u)];
    const uint32_t y = seed[0] - (uint32_t)(q_umul64(seed[1], m << 8) >> 32);
    /* 1 - M y in Q62, small: Q45 in 32 bits; y (1 + e) in Q30 */
    const q63_t e_q62 = (q63_t)(((uint64_t)1 << 62) - q_umul64(m, y));
    const q31_t e_q45 = (q31_t)(e_q62 >> 17);
    return y + (uint32_t)(q31_t)((q_mul64((q31_t)(y >> 1), e_q45) + ((q63_t)1 << 43)) >> 44);
}

/* 1/sqrt(M) in Q30 (in (1, 2]) of M = m 2^-32, m in [2^30, 2^32). */
static inline uint32_t q_rsqrt_norm(uint32_t m)
{
    const uint32_t *seed = q_rsqrt_seed[(m >> 24) - 64u];
    const uint32_t y = seed[0] - (uint32_t)(q_umul64(seed[1], m << 8) >> 32);
    /* e = 1 - M y^2 from M y in Q31; y (1 + e/2) */
    const uint32_t my_q31 = (uint32_t)((q_umul64(m, y) + ((uint64_t)1 << 30)) >> 31);
    const q63_t e_q61 = (q63_t)(((uint64_t)1 << 61) - q_umul64(my_q31, y));
    const q31_t e_q45 = (q31_t)(e_q61 >> 16);
    return y + (uint32_t)(q31_t)((q_mul64((q31_t)(y >> 1), e_q45) + ((q63_t)1 << 44)) >> 45);
}

/* atan(t) in Q31 of t in [0, 33/32) in Q31 (unsigned). */
static inline q31_t q_atan_unit_q31(uint32_t t_q31)
{
    const q31_t *c = q_atan_table[t_q31 >> 26];
    const q31_t u_q36 = ((q31_t)(t_q31 & 0x3FFFFFFu) - (1 << 25)) * 32;
    q31_t h = q_mla_hi_floor(c[3], u_q36, c[4]);
    h = q_mla_hi_floor(c[2], u_q36, h);
    h = q_mla_hi_floor(c[1], u_q36, h);
    return q_mla_hi(c[0], u_q36, h);
}

#define Q_HALF_PI_Q30 1686629713

/* atan(t) in Q1.30 of t in Q1.30, |t| < 2; odd. */
static inline q31_t q_atan_q30(q31_t t_q30)
{
    const uint32_t magnitude = t_q30 < 0 ? 0u - (uint32_t)t_q30 : (uint32_t)t_q30;
    q31_t angle_q30;
    if (magnitude <= (1u << 30)) {
        angle_q30 = (q_atan_unit_q31(magnitude << 1) + 1) >> 1;
    } else { /* 1/t in Q31 is 1/M in Q30 with M = t/2 */
        angle_q30 = Q_HALF_PI_Q30 - ((q_atan_unit_q31(q_recip_norm(magnitude << 1)) + 1) >> 1);
    }
    return t_q30 < 0 ? -angle_q30 : angle_q30;
}

/* atan(t) in Q3.28 of t in Q3.28; odd: q_atan_q28(-t) == -q_atan_q28(t). */
q31_t q_atan_q28(q31_t t_q28);

/* x (an angle in Q3.28 held in 64 bits, |x| < 8 + 2 pi) moved by one turn
 * towards zero when it lies outside [-pi, pi], so that it fits Q3.28. */
q31_t q_angle_wrap_q28(q63_t x_q28);

/* sqrt(x) rounded to an integer, for any x (fractional bits halve: the
 * root of a Q54 value is in Q27). */
uint32_t q_sqrt_u64(uint64_t x);

/*
 * num / den for magnitudes num (num_frac fractional bits) and den > 0
 * (den_frac fractional bits), in out_frac fractional bits, saturated to
 * 2^62 - 1 (den == 0 gives the saturated value too).
 */
uint64_t q_div_u64(uint64_t num, unsigned num_frac, uint32_t den, unsigned den_frac,
                   unsigned out_frac);

/* Signed num / den in out_frac fractional bits, saturated to q31_t. */
q31_t q_div(q31_t num, unsigned num_frac, q31_t den, unsigned den_frac, unsigned out_frac);

#endif
