/* Savitzky-Golay derivatives: exact on polynomials up to the fit degree
 * (interior and shifted edge windows), noise gain falling with the window. */
#include <math.h>
#include <stdlib.h>

#include "harness.h"
#include "ident/smooth.h"

static double poly(double t) { return 0.3 - 1.2 * t + 4.0 * t * t - 7.0 * t * t * t + 2.5 * pow(t, 4); }
static double dpoly(double t) { return -1.2 + 8.0 * t - 21.0 * t * t + 10.0 * pow(t, 3); }
static double d2poly(double t) { return 8.0 - 42.0 * t + 30.0 * t * t; }

static void test_quartic_exact_everywhere(void)
{
    enum { N = 300 };
    const double dt = 0.001;
    double y[N], d0[N], d1[N], d2[N];
    for (int i = 0; i < N; ++i) y[i] = poly(i * dt);
    CHECK_EQ_INT(sg_derivatives(y, N, dt, 12, d0, d1, d2), 0);
    double e0 = 0, e1 = 0, e2 = 0;
    for (int i = 0; i < N; ++i) {
        e0 = fmax(e0, fabs(d0[i] - y[i]));
        e1 = fmax(e1, fabs(d1[i] - dpoly(i * dt)));
        e2 = fmax(e2, fabs(d2[i] - d2poly(i * dt)));
    }
    CHECK(e0 < 1e-11);
    CHECK(e1 < 1e-8);
    CHECK(e2 < 1e-5);
}

/* A sinusoid at the rig's oscillation frequency (2.4 Hz), window 41 ms:
 * the truncation error of the second derivative is far below 1 %. */
static void test_sinusoid_second_derivative(void)
{
    enum { N = 1000 };
    const double dt = 0.001, w = 2.0 * 3.14159265358979 * 2.4;
    double y[N], d2[N];
    for (int i = 0; i < N; ++i) y[i] = sin(w * i * dt);
    CHECK_EQ_INT(sg_derivatives(y, N, dt, 20, NULL, NULL, d2), 0);
    double worst = 0;
    for (int i = 20; i < N - 20; ++i) worst = fmax(worst, fabs(d2[i] + w * w * sin(w * i * dt)));
    CHECK(worst < 1e-3 * w * w);
}

static void test_gain_and_choice(void)
{
    const double g10 = sg_second_derivative_gain(10, 0.001);
    const double g20 = sg_second_derivative_gain(20, 0.001);
    CHECK(g20 < g10);
    /* the gain of a degree-4 second derivative falls as h^-2.5 */
    CHECK_NEAR(log(g10 / g20) / log(2.0), 2.5, 0.2);
    const double q = 2.0 * 3.14159265358979 / 16384.0 / sqrt(12.0);
    const size_t h = sg_choose_half(q, 5.0, 0.001);
    CHECK(q * sg_second_derivative_gain(h, 0.001) <= 5.0);
    CHECK(q * sg_second_derivative_gain(h - 1, 0.001) > 5.0);
}

static void test_rejects_short_input(void)
{
    double y[10] = {0};
    CHECK_EQ_INT(sg_derivatives(y, 10, 0.001, 5, y, NULL, NULL), -1);
    CHECK_EQ_INT(sg_derivatives(y, 10, 0.001, 2, y, NULL, NULL), -1);
}

int main(void)
{
    RUN_TEST(test_quartic_exact_everywhere);
    RUN_TEST(test_sinusoid_second_derivative);
    RUN_TEST(test_gain_and_choice);
    RUN_TEST(test_rejects_short_input);
    return harness_finish("test_smooth");
}
