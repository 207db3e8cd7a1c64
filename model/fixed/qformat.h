/*
 * Fixed-point number types and primitive operations of the fixed-point
 * model (model/fixed/), for cores without an FPU.
 *
 * Names follow CMSIS-DSP: q31_t is a signed 32-bit value in Qm.n (m integer
 * bits, n fractional bits, m + n = 31), q63_t its 64-bit accumulator. A
 * variable name ending in _qN carries N fractional bits: phi_q28 is Q3.28,
 * its value phi_q28 / 2^28. N may exceed 31 for small quantities (x1_q34 is
 * a q31_t with 34 fractional bits, range +-1/8).
 *
 * Arithmetic rules, kept by every function of the fixed-point model:
 * - A product is formed exactly in 64 bits (|a b| <= 2^62 for 32-bit a, b),
 *   then rounded to nearest, ties toward +infinity, by adding half an LSB
 *   before the right shift (q_round_shift), then saturated (q_sat).
 * - Right shifts of negative values are arithmetic: implementation-defined
 *   in C11, defined so by GCC ("Integers implementation"), the only
 *   compiler of this project. Negative values are never shifted left
 *   (undefined): scaling up is a multiplication by a power of two.
 * - Every conversion to a narrower type saturates.
 *
 * Context: pure functions, any context (no FPU, no state).
 */
#ifndef MODEL_FIXED_QFORMAT_H
#define MODEL_FIXED_QFORMAT_H

#include <stdint.h>

typedef int32_t q31_t;
typedef int64_t q63_t;

/* A literal x in Q(31-n).n, rounded to nearest; folded by the compiler, so
 * no floating-point code is ever emitted for it. Only for literals. */
#define Q_LIT(x, n) ((q31_t)((x) * (double)(1LL << (n)) + ((x) < 0.0 ? -0.5 : 0.5)))

/*
 * a b exactly in 64 bits, acc + a b, and the unsigned a b. On ARMv7-M one
 * SMULL, SMLAL or UMULL each, written out: GCC 12 widens an operand that
 * was the high word of an earlier product to 64 bits and multiplies
 * 64 x 64 (three multiplies). Elsewhere (the host, the M0) plain C; the
 * same bits either way.
 */
#if defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_7EM__)
#define Q_ARM_LONG_MULTIPLY 1
#endif

/*
 * ARMv6-M (Cortex-M0) multiplies only 32 x 32 -> 32, and libgcc's
 * __aeabi_lmul multiplies 64 x 64: the 64-bit product is formed here from
 * four 16 x 16 -> 32 products instead (a = ah 2^16 + al with al unsigned),
 * exact, so the same bits.
 */
#if defined(__ARM_ARCH_6M__)
#define Q_ARM_HALFWORD_MULTIPLY 1
#endif

static inline q63_t q_mul64(q31_t a, q31_t b)
{
#ifdef Q_ARM_LONG_MULTIPLY
    q63_t p;
    __asm__("smull %Q0, %R0, %1, %2" : "=r"(p) : "r"(a), "r"(b));
    return p;
#elif defined(Q_ARM_HALFWORD_MULTIPLY)
    /* arithmetic right shifts (qformat's rules: GCC defines them) */
    /* cppcheck-suppress shiftNegativeLHS */
    const int32_t ah = a >> 16, bh = b >> 16;
    const int32_t al = (int32_t)((uint32_t)a & 0xFFFFu), bl = (int32_t)((uint32_t)b & 0xFFFFu);
    const q63_t middle = (q63_t)(ah * bl) + al * bh; /* each |.| < 2^31 */
    return (q63_t)((uint64_t)(q63_t)(ah * bh) << 32) + (q63_t)((uint64_t)middle << 16) +
           (q63_t)((uint32_t)al * (uint32_t)bl);
#else
    return (q63_t)a * b;
#endif
}

static inline q63_t q_mla64(q63_t acc, q31_t a, q31_t b)
{
#ifdef Q_ARM_LONG_MULTIPLY
    __asm__("smlal %Q0, %R0, %1, %2" : "+r"(acc) : "r"(a), "r"(b));
    return acc;
#else
    return acc + q_mul64(a, b);
#endif
}

static inline uint64_t q_umul64(uint32_t a, uint32_t b)
{
#ifdef Q_ARM_LONG_MULTIPLY
    uint64_t p;
    __asm__("umull %Q0, %R0, %1, %2" : "=r"(p) : "r"(a), "r"(b));
    return p;
#elif defined(Q_ARM_HALFWORD_MULTIPLY)
    const uint32_t ah = a >> 16, bh = b >> 16, al = a & 0xFFFFu, bl = b & 0xFFFFu;
    const uint64_t middle = (uint64_t)(ah * bl) + al * bh;
    return ((uint64_t)(ah * bh) << 32) + (middle << 16) + al * bl;
#else
    return (uint64_t)a * b;
#endif
}

/* Saturate to the q31_t range. */
static inline q31_t q_sat(q63_t x)
{
    if (x > INT32_MAX) {
        return INT32_MAX;
    }
    if (x < INT32_MIN) {
        return INT32_MIN;
    }
    return (q31_t)x;
}

/* x / 2^n rounded to nearest (ties up); 1 <= n <= 62, |x| < 2^62. */
static inline q63_t q_round_shift(q63_t x, unsigned n)
{
    return (x + ((q63_t)1 << (n - 1u))) >> n;
}

/* a b / 2^n, rounded and saturated; 1 <= n <= 62. */
static inline q31_t q_mul(q31_t a, q31_t b, unsigned n)
{
    return q_sat(q_round_shift(q_mul64(a, b), n));
}

/*
 * A constant derived from the parameters at load time, stored as a mantissa
 * and a shift chosen for the full 31-bit precision of the mantissa whatever
 * the constant's magnitude (block floating point with the exponent fixed at
 * load). q_scale_apply(x, c) = x mant / 2^shift: the constant's value and
 * the change of Q format from x to the result are both folded into it
 * (q_scale_make).
 */
typedef struct {
    q31_t mant;
    uint32_t shift; /* 1 .. 62 */
} q_scale;

/* x c, in the result format c was made for, rounded, not saturated. */
static inline q63_t q_scale_apply64(q31_t x, q_scale c)
{
    return q_round_shift(q_mul64(x, c.mant), c.shift);
}

/* x c, in the result format c was made for, rounded and saturated. */
static inline q31_t q_scale_apply(q31_t x, q_scale c)
{
    return q_sat(q_scale_apply64(x, c));
}

#endif
