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

static void test_odd_even_symmetry(void)
{
    for (int i = 0; i < 1000; ++i) {
        const float x = 0.00731f * (float)i;
        CHECK(rm_sin(-x) == -rm_sin(x));
        CHECK(rm_cos(-x) == rm_cos(x));
        CHECK(rm_atan(-x) == -rm_atan(x));
    }
}

int main(void)
{
    RUN_TEST(test_sin_bound);
    RUN_TEST(test_cos_bound);
    RUN_TEST(test_atan_bound);
    RUN_TEST(test_odd_even_symmetry);
    return harness_finish("test_rmath");
}
