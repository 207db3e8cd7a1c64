/*
 * The float32 model, with its own elementary functions and algebraic
 * shortcuts, against the float64 build of the same source (libm's
 * functions): the roll angle stays within two encoder counts over a 3 s
 * release from every preset's release angle, for both integrators; and the
 * evaluation itself stays near the float64 one over the whole roll range.
 */
#include <math.h>
#include <stdlib.h>

#include "../bench/release_run.h"
#include "harness.h"
#include "model.h"

/* Two counts of the 16384-count encoder. */
#define TWO_COUNTS_RAD (2.0 * 2.0 * 3.14159265358979323846 / 16384.0)
#define SIM_SECONDS 3.0

static double max_phi_gap(const char *preset, int integrator, double dt)
{
    const uint32_t steps = (uint32_t)floor(SIM_SECONDS / dt + 0.5);
    double *f32 = malloc((steps + 1u) * sizeof *f32);
    double *f64 = malloc((steps + 1u) * sizeof *f64);
    double worst = INFINITY;
    const double phi0 = release_angle(preset);
    if (f32 != NULL && f64 != NULL && release_run(preset, phi0, dt, integrator, steps, f32) == 0 &&
        release_run_f64(preset, phi0, dt, integrator, steps, f64) == 0) {
        worst = 0.0;
        for (uint32_t k = 0u; k <= steps; ++k) {
            const double gap = fabs(f32[k] - f64[k]);
            worst = gap > worst || isnan(gap) ? gap : worst;
        }
    }
    free(f32);
    free(f64);
    return worst;
}

static void check_every_preset(int integrator, double dt)
{
    for (uint32_t i = 0u; model_preset_name(i) != NULL; ++i) {
        CHECK_NEAR(max_phi_gap(model_preset_name(i), integrator, dt), 0.0, TWO_COUNTS_RAD);
    }
}

static void test_euler_paper_step_within_two_counts(void)
{
    check_every_preset(MODEL_INTEGRATOR_EULER, 0.0002);
}

static void test_euler_control_rate_within_two_counts(void)
{
    check_every_preset(MODEL_INTEGRATOR_EULER, 0.001);
}

static void test_rk4_control_rate_within_two_counts(void)
{
    check_every_preset(MODEL_INTEGRATOR_RK4, 0.001);
}

static double branch_q(double xs)
{
    return (2.0 - xs) * fabs(2.0 - xs);
}

/* Error of q relative to its size. q = E / A, with E = A + G - Gc summing
 * terms up to ten times A (G ~ 0.9, Gc ~ 0.75, A ~ 0.15), so float32
 * rounding of the terms alone gives some 1e-6 of q. */
static double branch_gap(double xs_f32, double xs_f64)
{
    return fabs(branch_q(xs_f32) - branch_q(xs_f64)) / (1.0 + fabs(branch_q(xs_f64)));
}

/* The evaluation over the roll range of the releases and a margin
 * (|phi| <= 1.25 rad; at pi/2 alpha = 0 and X_s is singular), at a roll rate
 * and unsteady state of the size seen in releases. */
static void test_evaluation_near_float64(void)
{
    double worst_angle = 0.0;
    double worst_q = 0.0;
    double worst_cl = 0.0;
    for (int i = -3000; i <= 3000; ++i) {
        const double phi = 1.25 * i / 3000.0;
        release_eval a;
        release_eval b;
        CHECK(release_evaluate("poly5_ic1", phi, 2.0, 0.001, &a) == 0);
        CHECK(release_evaluate_f64("poly5_ic1", phi, 2.0, 0.001, &b) == 0);
        worst_angle = fmax(worst_angle, fmax(fabs(a.alpha_rad - b.alpha_rad), fabs(a.d_rad - b.d_rad)));
        /* X_s = 2 -+ sqrt(|q|) has an infinite slope at q = 0 (the branch
         * point of eqs. 17/18), so compare the smooth q = (2 - X)|2 - X|. */
        worst_q = fmax(worst_q, fmax(branch_gap(a.xs_r, b.xs_r), branch_gap(a.xs_l, b.xs_l)));
        worst_cl = fmax(worst_cl, fabs(a.cl - b.cl));
    }
    CHECK_NEAR(worst_angle, 0.0, 3e-7);
    CHECK_NEAR(worst_q, 0.0, 5e-6);
    CHECK_NEAR(worst_cl, 0.0, 1e-6);
}

/* The algebraic route keeps MODEL.md's reference values (float64 build,
 * values given there to six decimals). */
static void test_route_keeps_reference_values(void)
{
    release_eval ev;
    CHECK(release_evaluate_f64("poly5_ic1", 0.0, 0.0, 0.0, &ev) == 0);
    CHECK_NEAR(ev.xs_r, 0.642233, 1e-6);
    CHECK_NEAR(ev.xs_l, 0.642233, 1e-6);
    CHECK(release_evaluate_f64("poly5_ic1", 0.3, 0.0, 0.0, &ev) == 0);
    CHECK_NEAR(ev.alpha_rad, 0.415856, 1e-6);
    CHECK_NEAR(ev.xs_r, 0.111159, 1e-6);
    CHECK_NEAR(ev.xs_l, 2.438318, 1e-6);
    CHECK(release_evaluate_f64("poly5_ic1", -0.5, 0.0, 0.0, &ev) == 0);
    CHECK_NEAR(ev.xs_r, 3.359817, 1e-6);
    CHECK_NEAR(ev.xs_l, -0.126239, 1e-6);
}

int main(void)
{
    RUN_TEST(test_route_keeps_reference_values);
    RUN_TEST(test_euler_paper_step_within_two_counts);
    RUN_TEST(test_euler_control_rate_within_two_counts);
    RUN_TEST(test_rk4_control_rate_within_two_counts);
    RUN_TEST(test_evaluation_near_float64);
    return harness_finish("test_accuracy_budget");
}
