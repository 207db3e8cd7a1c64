/* The fixed-point sin, cos, atan, sqrt and division against the C library
 * in double, over the whole domain each claims (model/fixed/qmath.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "fixed/qmath.h"
#include "harness.h"

/* A stride through all of int32 that is prime, so every residue class of
 * the low bits (the polynomial's rounding pattern) is visited. */
#define STRIDE 4099

static double q_to_double(q31_t x, int frac)
{
    return ldexp((double)x, -frac);
}

static uint64_t lcg_state = 0x853c49e6748fea9bu;

static uint64_t next_random(void)
{
    lcg_state = lcg_state * 6364136223846793005u + 1442695040888963407u;
    return lcg_state;
}

static double worst_angle_error(q31_t (*f)(q31_t), double (*ref)(double))
{
    double worst = 0.0;
    for (int64_t x = INT32_MIN; x <= INT32_MAX; x += STRIDE) {
        const q31_t xq = (q31_t)x;
        const double err = fabs(q_to_double(f(xq), 30) - ref(q_to_double(xq, 28)));
        worst = err > worst ? err : worst;
    }
    return worst;
}

static void test_sin_bound(void)
{
    const double worst = worst_angle_error(q_sin_q28, sin);
    printf("q_sin_q28 worst error %.3g\n", worst);
    CHECK(worst <= 2.0e-9);
}

static void test_cos_bound(void)
{
    const double worst = worst_angle_error(q_cos_q28, cos);
    printf("q_cos_q28 worst error %.3g\n", worst);
    CHECK(worst <= 2.0e-9);
}

static void test_sin_cos_exact_points(void)
{
    CHECK_EQ_INT(q_sin_q28(0), 0);
    CHECK_EQ_INT(q_cos_q28(0), 1 << 30);
    CHECK(q_sin_q28(INT32_MAX) <= (1 << 30) && q_sin_q28(INT32_MAX) >= -(1 << 30));
}

static void test_angle_wrap(void)
{
    const double pi = 3.14159265358979323846;
    const double angles[] = {0.0, 3.0, -3.0, 3.2, -3.2, 7.9 + 2.0 * pi, -7.9 - 2.0 * pi, 10.0};
    for (unsigned i = 0u; i < sizeof angles / sizeof angles[0]; ++i) {
        const q63_t x = (q63_t)llround(ldexp(angles[i], 28));
        const double wrapped = q_to_double(q_angle_wrap_q28(x), 28);
        /* the same angle, within one LSB of 2 pi's rounding */
        CHECK_NEAR(remainder(wrapped - angles[i], 2.0 * pi), 0.0, 4e-9);
        CHECK(fabs(wrapped) <= fabs(angles[i]));
        CHECK(fabs(angles[i]) > pi || wrapped == angles[i]);
    }
}

static double atan_q28_of_q28(double t)
{
    return atan(t);
}

static void test_atan_bound(void)
{
    double worst = 0.0;
    for (int64_t x = INT32_MIN; x <= INT32_MAX; x += STRIDE) {
        const q31_t t = (q31_t)x;
        const double err = fabs(q_to_double(q_atan_q28(t), 28) - atan_q28_of_q28(q_to_double(t, 28)));
        worst = err > worst ? err : worst;
    }
    /* the branch boundaries: tan(pi/12), 1 and their neighbours */
    const q31_t edges[] = {71927064, 71927065, 71927063, 1 << 28, (1 << 28) + 1, (1 << 28) - 1,
                           INT32_MAX, INT32_MIN, 1, -1};
    for (unsigned i = 0u; i < sizeof edges / sizeof edges[0]; ++i) {
        const double err =
            fabs(q_to_double(q_atan_q28(edges[i]), 28) - atan(q_to_double(edges[i], 28)));
        worst = err > worst ? err : worst;
    }
    printf("q_atan_q28 worst error %.3g\n", worst);
    CHECK(worst <= 4.0e-9);
}

static void test_atan_odd(void)
{
    for (int64_t x = 1; x <= INT32_MAX; x += 7 * STRIDE) {
        CHECK_EQ_INT(q_atan_q28(-(q31_t)x), -q_atan_q28((q31_t)x));
    }
}

static void test_atan_q30_bound(void)
{
    double worst = 0.0;
    for (int64_t x = -INT32_MAX; x <= INT32_MAX; x += STRIDE) {
        const q31_t t = (q31_t)x;
        const double err = fabs(q_to_double(q_atan_q30(t), 30) - atan(q_to_double(t, 30)));
        worst = err > worst ? err : worst;
        CHECK(q_atan_q30(-t) == -q_atan_q30(t));
    }
    const q31_t edges[] = {1 << 30, (1 << 30) + 1, (1 << 30) - 1, INT32_MAX, -INT32_MAX, 1, 0};
    for (unsigned i = 0u; i < sizeof edges / sizeof edges[0]; ++i) {
        const double err = fabs(q_to_double(q_atan_q30(edges[i]), 30) - atan(q_to_double(edges[i], 30)));
        worst = err > worst ? err : worst;
    }
    printf("q_atan_q30 worst error %.3g\n", worst);
    CHECK(worst <= 1.5e-9);
}

/* Relative error of f(m) against exact(M), M = m 2^-32, over [lo, 2^32). */
static double worst_norm_error(uint32_t (*f)(uint32_t), double (*exact)(double), uint32_t lo)
{
    double worst = 0.0;
    for (uint64_t m = lo; m <= UINT32_MAX; m += 1009u) {
        const double ref = exact(ldexp((double)m, -32));
        const double err = fabs(ldexp((double)f((uint32_t)m), -30) / ref - 1.0);
        worst = err > worst ? err : worst;
    }
    const uint32_t edges[] = {lo, lo + 1u, UINT32_MAX, UINT32_MAX - 1u, 0xC0000000u, 0x80000001u};
    for (unsigned i = 0u; i < sizeof edges / sizeof edges[0]; ++i) {
        const double ref = exact(ldexp((double)edges[i], -32));
        const double err = fabs(ldexp((double)f(edges[i]), -30) / ref - 1.0);
        worst = err > worst ? err : worst;
    }
    return worst;
}

static uint32_t recip_norm(uint32_t m)
{
    return q_recip_norm(m);
}

static double recip(double x)
{
    return 1.0 / x;
}

static uint32_t rsqrt_norm(uint32_t m)
{
    return q_rsqrt_norm(m);
}

static double rsqrt(double x)
{
    return 1.0 / sqrt(x);
}

static void test_recip_norm_bound(void)
{
    const double worst = worst_norm_error(recip_norm, recip, 0x80000000u);
    printf("q_recip_norm worst relative error %.3g\n", worst);
    CHECK(worst <= 1.0e-9);
    CHECK_EQ_INT(q_recip_norm(0x80000000u), 0x80000000u); /* 1/(1/2) = 2 exactly */
}

static void test_rsqrt_norm_bound(void)
{
    const double worst = worst_norm_error(rsqrt_norm, rsqrt, 0x40000000u);
    printf("q_rsqrt_norm worst relative error %.3g\n", worst);
    CHECK(worst <= 1.0e-9);
}

static void test_sqrt_bound(void)
{
    double worst_excess = 0.0;
    for (int i = 0; i < 400000; ++i) {
        const uint64_t x = next_random() >> (next_random() % 64u);
        const double root = sqrt((double)x);
        const double err = fabs((double)q_sqrt_u64(x) - root);
        const double excess = err - (ldexp(root, -29) + 1.0);
        worst_excess = excess > worst_excess ? excess : worst_excess;
    }
    CHECK(worst_excess <= 0.0);
    CHECK_EQ_INT(q_sqrt_u64(0u), 0);
    CHECK_EQ_INT(q_sqrt_u64(1u), 1);
    CHECK_EQ_INT(q_sqrt_u64(4u), 2);
    CHECK_EQ_INT(q_sqrt_u64((uint64_t)1 << 62), (int64_t)1 << 31);
    CHECK_EQ_INT(q_sqrt_u64(UINT64_MAX), UINT32_MAX);
}

static void test_div_bound(void)
{
    double worst_excess = 0.0;
    for (int i = 0; i < 400000; ++i) {
        const uint64_t num = next_random() >> (next_random() % 64u);
        const uint32_t den = (uint32_t)(next_random() >> (32u + next_random() % 32u));
        if (den == 0u) {
            continue;
        }
        /* num in Q40, den in Q20, quotient in Q30: value num 2^-40 / (den 2^-20) */
        const double exact = ldexp((double)num / (double)den, -20 + 30);
        if (exact >= ldexp(1.0, 61)) {
            continue;
        }
        const double err = fabs((double)q_div_u64(num, 40u, den, 20u, 30u) - exact);
        const double excess = err - (ldexp(exact, -28) + 1.0);
        worst_excess = excess > worst_excess ? excess : worst_excess;
    }
    CHECK(worst_excess <= 0.0);
}

static void test_div_signs_and_saturation(void)
{
    CHECK_EQ_INT(q_div(3 << 20, 20, -(2 << 20), 20, 20), -(3 << 19));
    CHECK_EQ_INT(q_div(-(3 << 20), 20, -(2 << 20), 20, 20), 3 << 19);
    CHECK_EQ_INT(q_div(1, 0, 0, 0, 0), INT32_MAX);
    CHECK_EQ_INT(q_div(-1, 0, 0, 0, 0), -INT32_MAX);
    CHECK_EQ_INT(q_div(1 << 30, 0, 1, 0, 10), INT32_MAX);
    CHECK_EQ_INT(q_div(0, 0, 5, 0, 30), 0);
    CHECK_EQ_INT(q_div_u64(4u, 0, 3u, 0, 62), ((uint64_t)1 << 62) - 1u);
    CHECK_EQ_INT(q_div_u64(1u, 0, 0u, 0, 0), ((uint64_t)1 << 62) - 1u);
}

int main(void)
{
    RUN_TEST(test_sin_bound);
    RUN_TEST(test_cos_bound);
    RUN_TEST(test_sin_cos_exact_points);
    RUN_TEST(test_angle_wrap);
    RUN_TEST(test_atan_bound);
    RUN_TEST(test_atan_odd);
    RUN_TEST(test_atan_q30_bound);
    RUN_TEST(test_recip_norm_bound);
    RUN_TEST(test_rsqrt_norm_bound);
    RUN_TEST(test_sqrt_bound);
    RUN_TEST(test_div_bound);
    RUN_TEST(test_div_signs_and_saturation);
    return harness_finish("test_fixed_qmath");
}
