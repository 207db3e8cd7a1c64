#include "q_to_f32.h"

#include <string.h>

#define F32_MANT_BITS 23u
#define F32_EXP_BIAS 127

uint32_t q_to_f32_bits_I(int32_t v, unsigned frac)
{
    if (v == 0) {
        return 0u;
    }
    const uint32_t sign = v < 0 ? 0x80000000u : 0u;
    /* |INT32_MIN| = 2^31 fits the unsigned magnitude. */
    uint32_t magnitude = v < 0 ? 0u - (uint32_t)v : (uint32_t)v;
    const unsigned msb = 31u - (unsigned)__builtin_clz(magnitude);
    int32_t exponent = (int32_t)msb - (int32_t)frac + F32_EXP_BIAS;
    uint32_t significand;
    if (msb <= F32_MANT_BITS) {
        significand = magnitude << (F32_MANT_BITS - msb);
    } else {
        const unsigned drop = msb - F32_MANT_BITS;
        const uint32_t rest = magnitude & ((1u << drop) - 1u);
        const uint32_t half = 1u << (drop - 1u);
        significand = magnitude >> drop;
        if (rest > half || (rest == half && (significand & 1u) != 0u)) {
            ++significand;
            if (significand == (1u << (F32_MANT_BITS + 1u))) {
                significand >>= 1;
                ++exponent;
            }
        }
    }
    return sign | ((uint32_t)exponent << F32_MANT_BITS) | (significand & ((1u << F32_MANT_BITS) - 1u));
}

float q_to_f32_I(int32_t v, unsigned frac)
{
    const uint32_t bits = q_to_f32_bits_I(v, frac);
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}
