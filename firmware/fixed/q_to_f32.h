/*
 * Fixed-point values to IEEE-754 binary32, in integer arithmetic only, for
 * the telemetry of the FPU-less image (the wire format carries floats as
 * their bits, firmware/codec/telemetry.h): no soft-float routine in the tick.
 *
 * Rounding: v / 2^frac rounded to the nearest binary32, ties to the even
 * significand - the rule of the C conversion (float)v in the default
 * rounding mode, followed by an exact scaling by 2^-frac. For every int32 v
 * and 0 <= frac <= 126 the result is a normal number or zero (no overflow,
 * no subnormal), so q_to_f32_bits_I(v, n) equals the bits of
 * ldexpf((float)v, -n) (tests/test_q_to_f32.c checks this on edge cases
 * and a sweep).
 *
 * Context: pure, any (I).
 */
#ifndef FIRMWARE_FIXED_Q_TO_F32_H
#define FIRMWARE_FIXED_Q_TO_F32_H

#include <stdint.h>

#define Q_TO_F32_MAX_FRAC 126u

/* The binary32 bits of v / 2^frac; frac <= Q_TO_F32_MAX_FRAC. */
uint32_t q_to_f32_bits_I(int32_t v, unsigned frac);

/* The same value as a float (its bits moved, no float arithmetic). */
float q_to_f32_I(int32_t v, unsigned frac);

#endif
