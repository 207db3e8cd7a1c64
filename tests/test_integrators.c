/*
 * Integrator accuracy: convergence order of Euler and RK4 (measured on the
 * float64 build, so rounding does not hide the truncation error), RK4's
 * error at the firmware's 1 ms step against the converged solution, and the
 * float32 rounding error against the float64 build of the same source.
 *
 * The static breakdown location switches branch (eqs. 17/18) where D = 0,
 * at |phi| = 0.28 rad, and is not differentiable there (sqrt |D|). A
 * release from -1.12 rad crosses it every half period, which caps the
 * observed order of any fixed-step scheme; the orders are therefore
 * measured on a release from -0.2 rad, which stays on one branch.
 */
#include <math.h>
#include <stdio.h>

#include "harness.h"
#include "support/trajectory.h"

#define T_END 3.0
#define EULER 0
#define RK4 1

/* RK4, float64, dt = 0.025 ms, for each release angle. */
static const double converged_dt = 0.000025;
static trajectory converged_large; /* from -1.12 rad */
static trajectory converged_small; /* from -0.2 rad */

static size_t rows(double dt)
{
    return (size_t)(T_END / dt + 0.5) + 1u;
}

/* Max |phi - phi_converged| over the rows of tr (a coarser grid). */
static double error_vs_converged(const trajectory *tr, const trajectory *converged)
{
    const size_t stride = (size_t)(tr->dt / converged_dt + 0.5);
    double worst = 0.0;
    for (size_t k = 0; k < tr->n; ++k) {
        worst = fmax(worst, fabs(tr->phi[k] - converged->phi[k * stride]));
    }
    return worst;
}

static double run_error(int f64, int integrator, double dt, const trajectory *converged)
{
    const double phi0 = converged == &converged_small ? -0.2 : -1.12;
    trajectory tr;
    double err = NAN;
    if (CHECK(trajectory_alloc(&tr, rows(dt)) == 0)) {
        const int status = f64 ? trajectory_run_f64("poly5_ic1", phi0, dt, integrator, &tr)
                               : trajectory_run("poly5_ic1", phi0, dt, integrator, &tr);
        CHECK_EQ_INT(status, 0);
        err = error_vs_converged(&tr, converged);
        trajectory_free(&tr);
    }
    return err;
}

static void prepare_converged(void)
{
    CHECK(trajectory_alloc(&converged_large, rows(converged_dt)) == 0);
    CHECK(trajectory_alloc(&converged_small, rows(converged_dt)) == 0);
    CHECK_EQ_INT(trajectory_run_f64("poly5_ic1", -1.12, converged_dt, RK4, &converged_large), 0);
    CHECK_EQ_INT(trajectory_run_f64("poly5_ic1", -0.2, converged_dt, RK4, &converged_small), 0);
}

/* The converged solutions are converged: doubling their step moves them by
 * far less than the errors measured below (1 % of a count for the large
 * release, where the branch switch limits the order; nothing for the
 * small one). */
static void test_reference_is_converged(void)
{
    const double large = run_error(1, RK4, 2.0 * converged_dt, &converged_large);
    const double small = run_error(1, RK4, 2.0 * converged_dt, &converged_small);
    printf("RK4 0.05 ms vs 0.025 ms: %.2e rad from -1.12, %.2e rad from -0.2\n", large, small);
    CHECK(large <= 4e-6);
    CHECK(small <= 1e-12);
}

static void test_euler_is_first_order(void)
{
    const double e1 = run_error(1, EULER, 0.0004, &converged_small);
    const double e2 = run_error(1, EULER, 0.0002, &converged_small);
    const double e3 = run_error(1, EULER, 0.0001, &converged_small);
    printf("Euler error 0.4/0.2/0.1 ms: %.3e %.3e %.3e rad, ratios %.2f %.2f\n", e1, e2, e3,
           e1 / e2, e2 / e3);
    CHECK(e1 / e2 > 1.8 && e1 / e2 < 2.2);
    CHECK(e2 / e3 > 1.8 && e2 / e3 < 2.2);
}

static void test_rk4_is_fourth_order(void)
{
    const double e1 = run_error(1, RK4, 0.002, &converged_small);
    const double e2 = run_error(1, RK4, 0.001, &converged_small);
    const double e3 = run_error(1, RK4, 0.0005, &converged_small);
    printf("RK4 error 2/1/0.5 ms: %.3e %.3e %.3e rad, ratios %.1f %.1f\n", e1, e2, e3, e1 / e2,
           e2 / e3);
    CHECK(e1 / e2 > 12.0 && e1 / e2 < 20.0);
    CHECK(e2 / e3 > 12.0 && e2 / e3 < 20.0);
}

/* Issue 2: the default integrator at the firmware's 1 ms step, in float32,
 * within one count of a 16384-count encoder (3.8e-4 rad) of the converged
 * solution; and what Euler at the paper's 0.2 ms gives for comparison. */
static void test_rk4_float32_at_1ms_within_one_count(void)
{
    const double rk4 = run_error(0, RK4, 0.001, &converged_large);
    const double euler = run_error(0, EULER, 0.0002, &converged_large);
    printf("float32 vs converged over 3 s: RK4 1 ms %.2e rad, Euler 0.2 ms %.2e rad\n", rk4,
           euler);
    CHECK(rk4 <= 4e-4);
    CHECK(euler > 10.0 * rk4); /* the reason RK4 is the default */
}

/* float32 against float64, same source and integrator, every preset from
 * its release angle, over 3 s. Measured 0.4-1.2e-6 rad; the bound leaves a
 * factor of ten and so catches a regression long before it reaches the
 * two-count budget (7.7e-4 rad, tests/test_accuracy_budget.c). */
static void test_float32_rounding_bound(void)
{
    const char *names[] = {"linear_ic1", "linear_ic2", "poly5_ic1", "poly5_ic2"};
    const double phi0[] = {-1.12, -0.89, -1.12, -0.89};
    const double steps[] = {0.0002, 0.001};
    for (int integrator = EULER; integrator <= RK4; ++integrator) {
        const double dt = steps[integrator];
        for (size_t j = 0; j < 4; ++j) {
            trajectory a, b;
            if (!CHECK(trajectory_alloc(&a, rows(dt)) == 0 && trajectory_alloc(&b, rows(dt)) == 0)) {
                return;
            }
            CHECK_EQ_INT(trajectory_run(names[j], phi0[j], dt, integrator, &a), 0);
            CHECK_EQ_INT(trajectory_run_f64(names[j], phi0[j], dt, integrator, &b), 0);
            double worst = 0.0;
            for (size_t k = 0; k < a.n; ++k) {
                worst = fmax(worst, fabs(a.phi[k] - b.phi[k]));
            }
            printf("%s %s %.1f ms: float32 vs float64 %.2e rad\n", names[j],
                   integrator == RK4 ? "RK4" : "Euler", dt * 1e3, worst);
            CHECK(worst <= 1e-5);
            trajectory_free(&a);
            trajectory_free(&b);
        }
    }
}

int main(void)
{
    prepare_converged();
    RUN_TEST(test_reference_is_converged);
    RUN_TEST(test_euler_is_first_order);
    RUN_TEST(test_rk4_is_fourth_order);
    RUN_TEST(test_rk4_float32_at_1ms_within_one_count);
    RUN_TEST(test_float32_rounding_bound);
    trajectory_free(&converged_large);
    trajectory_free(&converged_small);
    return harness_finish("test_integrators");
}
