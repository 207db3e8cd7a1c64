/*
 * Elementary functions in fixed point, integer arithmetic only (no FPU, no
 * soft-float library), same bits on every target.
 *
 * Error bounds (tests/test_fixed_qmath.c measures them against the C
 * library in double over the whole stated domain):
 *   q_sin_q28, q_cos_q28,  |x| < 8 rad (all of Q3.28)    |err| <= 2.0e-9
 *   q_sincos_q28
 *   q_atan_q28             all of Q3.28                   |err| <= 4.0e-9
 *   q_sqrt_u64             all of uint64                  |err| <= 2^-29 sqrt(x) + 1
 *   q_div_u64              quotient below 2^62            |err| <= 2^-28 relative + 1 LSB
 * (an LSB of Q1.30 is 9.3e-10, of Q3.28 3.7e-9).
 *
 * Method: sin/cos reduce x by the nearest multiple k pi/2 (pi/2 held in
 * Q59, so the reduced argument is exact to its Q31 rounding), then Taylor
 * polynomials to x^11 (sin) and x^12 (cos) on |r| <= pi/4 evaluated by
 * Horner in Q31 (truncation below 1e-11). atan: atan(t) = pi/2 - atan(1/t)
 * for t > 1, then atan(t) = pi/6 + atan((sqrt3 t - 1)/(sqrt3 + t)) for
 * t > tan(pi/12), then the Taylor series to t^15 on |t| <= tan(pi/12)
 * (truncation 1e-11). Division: the divisor normalised to [1/2, 1) by a
 * count of leading zeros, a 16-bit reciprocal from the hardware 32-bit
 * divide, two Newton steps. Square root: the argument normalised to
 * [1/4, 1), four Newton steps on 1/sqrt from a linear seed (error 13% ->
 * 2.6e-2 -> 1.0e-3 -> 1.6e-6 -> below the rounding), times the argument.
 * Every path has a fixed number of steps: the time does not depend on the
 * data beyond the branch of a reduction.
 *
 * Context: pure functions, any context.
 */
#ifndef MODEL_FIXED_QMATH_H
#define MODEL_FIXED_QMATH_H

#include <stdint.h>

#include "qformat.h"

/* sin(x) and cos(x) in Q1.30 of an angle x in Q3.28. */
q31_t q_sin_q28(q31_t x_q28);
q31_t q_cos_q28(q31_t x_q28);
/* Both, from one reduction. */
void q_sincos_q28(q31_t x_q28, q31_t *sin_q30, q31_t *cos_q30);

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
