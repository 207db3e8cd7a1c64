/*
 * The paper's central derivation: the unsteady term of the convolution form
 * (eqs. 19-20),
 *     J_u(t) = integral_{t-T}^{t} a(t) sin(c (t - tau)) p(tau) dtau,
 * evaluated directly by trapezoidal quadrature over the recorded rate
 * history (float64), equals a(t) x1(t) of the state-space form (43) on the
 * trajectories of every preset, to the integration error. Both errors are
 * O(dt^2) or better with RK4 (the trapezoidal rule is the coarser one), so
 * the mismatch must fall about 4x when dt halves.
 */
#include <math.h>
#include <stdio.h>

#include "harness.h"
#include "support/trajectory.h"

/* J_u / a at row k: the quadrature over the samples t - T .. t; the rate is
 * zero before the release. */
static double convolution(const trajectory *tr, size_t k)
{
    const size_t n = (size_t)(tr->T / tr->dt + 0.5);
    double sum = 0.0;
    for (size_t j = 0; j <= n; ++j) {
        const double weight = (j == 0 || j == n) ? 0.5 : 1.0;
        const double p = j <= k ? tr->p[k - j] : 0.0;
        sum += weight * sin(tr->c * (double)j * tr->dt) * p;
    }
    return sum * tr->dt;
}

/* max |a J - a x1| over 3 s, relative to max |a x1|. */
static double mismatch(const char *preset, double phi0, double dt)
{
    trajectory tr;
    if (!CHECK(trajectory_alloc(&tr, (size_t)(3.0 / dt + 0.5) + 1u) == 0)) {
        return NAN;
    }
    CHECK_EQ_INT(trajectory_run_f64(preset, phi0, dt, 1, &tr), 0);
    double worst = 0.0, scale = 0.0;
    for (size_t k = 0; k < tr.n; ++k) {
        worst = fmax(worst, fabs(tr.a[k] * (convolution(&tr, k) - tr.x1[k])));
        scale = fmax(scale, fabs(tr.a[k] * tr.x1[k]));
    }
    trajectory_free(&tr);
    return worst / scale;
}

static void test_state_space_equals_convolution(void)
{
    const char *names[] = {"linear_ic1", "linear_ic2", "poly5_ic1", "poly5_ic2"};
    const double phi0[] = {-1.12, -0.89, -1.12, -0.89};
    for (size_t i = 0; i < 4; ++i) {
        const double coarse = mismatch(names[i], phi0[i], 0.0004);
        const double fine = mismatch(names[i], phi0[i], 0.0002);
        printf("%s: |a J_u - a x1| / max|a x1| = %.2e at 0.4 ms, %.2e at 0.2 ms (ratio %.2f)\n",
               names[i], coarse, fine, coarse / fine);
        /* Measured 2-3e-6 at 0.2 ms, exactly second order: the bound leaves
         * a factor of three, and the ratio pins the error to quadrature. */
        CHECK(fine <= 1e-5);
        CHECK(coarse / fine > 3.5 && coarse / fine < 4.5);
    }
}

int main(void)
{
    RUN_TEST(test_state_space_equals_convolution);
    return harness_finish("test_niriss");
}
