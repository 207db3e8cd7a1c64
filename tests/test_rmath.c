/* The model's own sin, cos, atan against the C library in double. */
#include <math.h>

#include "harness.h"
#include "rmath.h"

static double max_error(float (*f)(float), double (*ref)(double), double lo, double hi, int n)
{
    double worst = 0.0;
    for (int i = 0; i <= n; ++i) {
        const float x = (float)(lo + (hi - lo) * i / n);
        const double err = fabs((double)f(x) - ref((double)x));
        worst = err > worst ? err : worst;
    }
    return worst;
}

static void test_sin_bound(void)
{
    CHECK(max_error(rm_sin, sin, -8.0, 8.0, 2000003) <= 2.4e-7);
}

static void test_cos_bound(void)
{
    CHECK(max_error(rm_cos, cos, -8.0, 8.0, 2000003) <= 2.4e-7);
}

static void test_atan_bound(void)
{
    CHECK(max_error(rm_atan, atan, -4.0, 4.0, 2000003) <= 2.4e-7);
    CHECK(max_error(rm_atan, atan, -1e6, 1e6, 2000003) <= 2.4e-7);
}

static float sincos_sin(float x)
{
    float s, c;
    rm_sincos(x, &s, &c);
    return s;
}

static float sincos_cos(float x)
{
    float s, c;
    rm_sincos(x, &s, &c);
    return c;
}

/* Both paths of rm_sincos: the table for |x| <= 4, the reduction beyond. */
static void test_sincos_bound(void)
{
    CHECK(max_error(sincos_sin, sin, -8.0, 8.0, 2000003) <= 2.4e-7);
    CHECK(max_error(sincos_cos, cos, -8.0, 8.0, 2000003) <= 2.4e-7);
    CHECK(max_error(sincos_sin, sin, -4.0, 4.0, 2000003) <= 2.4e-7);
    CHECK(max_error(sincos_cos, cos, -4.0, 4.0, 2000003) <= 2.4e-7);
}

/* The table path picks its row i/32 by rounding x: an off-by-one row shows
 * only near the ties (i + 1/2)/32, which the grids above rarely hit. */
static void test_sincos_small_at_row_ties(void)
{
    double worst = 0.0;
    for (int i = -128; i <= 128; ++i) {
        const float tie = (float)((i + 0.5) / 32.0);
        const float xs[5] = {tie, nextafterf(tie, -INFINITY), nextafterf(tie, INFINITY),
                             (float)i / 32.0f, i == 128 ? 4.0f : -4.0f};
        for (int j = 0; j < 5; ++j) {
            if (!(fabsf(xs[j]) <= (float)RM_SINCOS_TABLE_MAX)) {
                continue;
            }
            float s, c;
            rm_sincos_small(xs[j], &s, &c);
            const double es = fabs((double)s - sin((double)xs[j]));
            const double ec = fabs((double)c - cos((double)xs[j]));
            worst = es > worst ? es : worst;
            worst = ec > worst ? ec : worst;
        }
    }
    CHECK(worst <= 2.4e-7);
}

/* Past the exact reduction the result is NaN, not garbage or UB. */
static void test_sincos_out_of_range_is_nan(void)
{
    CHECK(isnan(rm_sin(1e6f)));
    CHECK(isnan(rm_cos(-1e30f)));
    CHECK(isnan(rm_sin(INFINITY)));
    CHECK(isnan(rm_cos(NAN)));
    CHECK(!isnan(rm_sin(799.0f)));
}

static void test_atan_small_bound(void)
{
    CHECK(max_error(rm_atan_small, atan, -RM_ATAN_SMALL_MAX, RM_ATAN_SMALL_MAX, 2000003) <= 6e-8);
}

static void test_odd_even_symmetry(void)
{
    for (int i = 0; i < 1000; ++i) {
        const float x = 0.00731f * (float)i;
        CHECK(rm_sin(-x) == -rm_sin(x));
        CHECK(rm_cos(-x) == rm_cos(x));
        CHECK(rm_atan(-x) == -rm_atan(x));
        CHECK(rm_atan_small(-x) == -rm_atan_small(x));
    }
}

int main(void)
{
    RUN_TEST(test_sin_bound);
    RUN_TEST(test_cos_bound);
    RUN_TEST(test_atan_bound);
    RUN_TEST(test_sincos_bound);
    RUN_TEST(test_sincos_small_at_row_ties);
    RUN_TEST(test_sincos_out_of_range_is_nan);
    RUN_TEST(test_atan_small_bound);
    RUN_TEST(test_odd_even_symmetry);
    return harness_finish("test_rmath");
}
