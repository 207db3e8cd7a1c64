/*
 * The integer-only Q -> binary32 conversion of the FPU-less telemetry
 * (firmware/fixed/q_to_f32.c) against the C conversion on the host:
 * ldexpf((float)v, -frac), one round-to-nearest-even of an exact value.
 * Edge cases (zero, +-1, the int32 extremes, every power of two and its
 * neighbours, exact ties at each rounding position, carries into the
 * exponent) for every frac used, and a pseudo-random sweep.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "fixed/q_to_f32.h"
#include "harness.h"

static uint32_t bits_of(float f)
{
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    return b;
}

static uint32_t mismatches;

static void expect_same(int32_t v, unsigned frac)
{
    const uint32_t want = bits_of(ldexpf((float)v, -(int)frac));
    const uint32_t got = q_to_f32_bits_I(v, frac);
    if (got != want) {
        if (mismatches < 5u) {
            CHECK_EQ_INT(got, want);
        }
        mismatches++;
    }
}

static const unsigned fracs[] = {0u, 1u, 16u, 24u, 27u, 28u, 29u, 30u, 31u, 34u, 62u, 126u};
#define FRAC_COUNT (sizeof fracs / sizeof fracs[0])

static void test_edge_cases(void)
{
    mismatches = 0u;
    for (unsigned f = 0u; f < FRAC_COUNT; ++f) {
        const unsigned frac = fracs[f];
        const int32_t fixed[] = {0, 1, -1, 2, -2, 3, INT32_MAX, INT32_MIN, INT32_MIN + 1,
                                 INT32_MAX - 1, 0x00FFFFFF, 0x01000000, 0x01000001, 0x01000002,
                                 0x01000003, 0x01FFFFFF, 0x7FFFFFC0, 0x7FFFFF80, -0x01000001};
        for (unsigned i = 0u; i < sizeof fixed / sizeof fixed[0]; ++i) {
            expect_same(fixed[i], frac);
        }
        for (unsigned p = 0u; p < 31u; ++p) {
            const int32_t pow2 = (int32_t)(1u << p);
            expect_same(pow2, frac);
            expect_same(-pow2, frac);
            expect_same(pow2 - 1, frac);
            expect_same(1 - pow2, frac);
            expect_same(pow2 + 1, frac);
            /* exact ties and their neighbours: 24 significant bits, then a
             * half in the dropped part, with an even and an odd kept LSB */
            if (p >= 24u) {
                const uint32_t drop = p - 23u;
                const uint32_t half = 1u << (drop - 1u);
                const uint32_t base = 1u << p;
                const uint32_t odd = base | (1u << drop);
                const uint32_t cases[] = {base | half, odd | half, (base | half) + 1u,
                                          (odd | half) - 1u, base - 1u - (half - 1u)};
                for (unsigned c = 0u; c < sizeof cases / sizeof cases[0]; ++c) {
                    if (cases[c] <= (uint32_t)INT32_MAX) {
                        expect_same((int32_t)cases[c], frac);
                        expect_same(-(int32_t)cases[c], frac);
                    }
                }
            }
        }
    }
    CHECK_EQ_INT(mismatches, 0u);
}

static void test_sweep(void)
{
    mismatches = 0u;
    uint32_t x = 0x12345678u;
    for (uint32_t i = 0u; i < 2000000u; ++i) {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        /* Spread the magnitudes: shift by 0..31 so that small values
         * occur; the low bit picks the sign. */
        const int32_t magnitude = (int32_t)((x >> 1) >> (i % 32u));
        const int32_t v = (x & 1u) != 0u ? -magnitude : magnitude;
        expect_same(v, fracs[i % FRAC_COUNT]);
    }
    CHECK_EQ_INT(mismatches, 0u);
}

static void test_values(void)
{
    CHECK(q_to_f32_I(-(1 << 28), 28u) == -1.0f);
    CHECK(q_to_f32_I(3 << 23, 24u) == 1.5f);
    CHECK(q_to_f32_I(0, 34u) == 0.0f);
    CHECK_EQ_INT(q_to_f32_bits_I(0, 0u), 0u);
    CHECK_EQ_INT(q_to_f32_bits_I(1, 0u), 0x3f800000u);
    CHECK_EQ_INT(q_to_f32_bits_I(INT32_MIN, 31u), 0xbf800000u);
    /* 2^31 - 1 rounds up to 2^31: the carry into the exponent. */
    CHECK_EQ_INT(q_to_f32_bits_I(INT32_MAX, 31u), 0x3f800000u);
}

int main(void)
{
    RUN_TEST(test_values);
    RUN_TEST(test_edge_cases);
    RUN_TEST(test_sweep);
    return harness_finish("test_q_to_f32");
}
