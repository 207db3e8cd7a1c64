/*
 * Forward sensitivities of the simulation (host-sim/ident/sim.c) against
 * central differences of the simulation, for every parameter kind: the e_j,
 * T, and each effect a candidate can fit. The float64 build bounds the
 * derivative's own error; the float32 build (what the fit uses) bounds it
 * with the simulation's rounding in the differences.
 */
#include <stdio.h>

#include "harness.h"
#include "support/sens_check.h"

static void report(const char *what, const sens_report *r, double tol, double t_tol)
{
    for (size_t k = 0; k < r->count; ++k) {
        const double bound = r->name[k][0] == 'T' ? t_tol : tol;
        if (!(r->error[k] <= bound)) {
            printf("  %s: %s relative error %.3g (bound %.3g), size %.3g\n", what, r->name[k],
                   r->error[k], bound, r->size[k]);
        }
        CHECK(r->error[k] <= bound);
        CHECK(r->size[k] > 0.0);
    }
}

/* Releases from large angles, where X_s crosses the trailing edge (its
 * square-root singularity) and the rate passes through the friction band,
 * every effect on. */
static const sens_case free_release = {
    "poly5_ic1", -1.0, 2000u, 2u, 0.0, 0.03, 0.05, 0.004, 0.02, -0.01, 0.005, 0.00225, 1e-8, 0.0};
static const sens_case servo_run = {
    "linear_ic2", 0.4, 2000u, 2u, 0.3, 0.02, 0.05, 0.002, -0.01, 0.03, -0.004, 0.00125, 1e-8, 0.0};

/* float64, differences of 1e-8 of each size (the friction's ramp through
 * its 0.05 rad/s band is so curved that at 1e-7 the difference itself is
 * off by 3e-4 after a turning point; at 1e-8 and 1e-9 it agrees with the
 * sensitivity to 1e-8): the sensitivities are the derivative of the
 * simulation to 1e-5 of each column's largest value, but
 * for T: the simulation's T moves in whole steps (0.5 ms), and the
 * sensitivity takes the delayed rate's slope from differences of the delay
 * line, both O(h^2): 5e-3. */
static void test_sens_f64(void)
{
    sens_report r;
    CHECK_EQ_INT(sens_check_f64(&free_release, &r), 0);
    CHECK(r.same_samples);
    report("f64 free", &r, 1e-5, 5e-3);
    CHECK_EQ_INT(sens_check_f64(&servo_run, &r), 0);
    CHECK(r.same_samples);
    report("f64 servo", &r, 1e-5, 5e-3);
}

/* Stick-slip (breakaway 0.3 N m over a running 0.05 N m, no band): the
 * samples still the library's bit for bit, and the sensitivities the
 * derivative between sticking events (differences of 1e-8 do not move an
 * event): 2e-5 of each column; T's whole-step difference (0.5 ms) does move
 * them: 2e-2. Across an event no derivative exists (the instant of sticking
 * moves with the parameters, which the sensitivities leave out), so
 * differences of 1 % part from them by 10-20 %. */
static void test_sens_stick_slip(void)
{
    const sens_case c = {"poly5_ic1", -1.0, 3000u, 2u, 0.0, 0.05, 0.0, 0.002, 0.01, 0.01,
                         0.002, 0.00125, 1e-8, 0.3};
    sens_report r;
    CHECK_EQ_INT(sens_check_f64(&c, &r), 0);
    CHECK(r.same_samples);
    report("f64 stick-slip", &r, 2e-5, 2e-2);
    CHECK_EQ_INT(sens_check(&c, &r), 0);
    CHECK(r.same_samples);
}

/* float32, what the fit uses, on a release that stay clear of the X_s
 * singularity (|phi| < 0.27 rad; across it the float32 difference step of
 * C_l in phi makes a secant, sim.c) with a friction band of 0.5 rad/s (a
 * 1 % difference across the 0.05 rad/s ramp is no derivative, above):
 * differences with steps of 1 % of each size, so that the simulation's
 * rounding (about 1e-6 rad) stays near 1e-4 of them, but T, whose
 * whole-step difference moves the angle by only about 1e-4 rad: 3e-2. */
static void test_sens_f32(void)
{
    sens_report r;
    sens_case c = free_release;
    c.phi0 = 0.25;
    c.band_radps = 0.5;
    c.rel_step = 1e-2;
    CHECK_EQ_INT(sens_check(&c, &r), 0);
    CHECK(r.same_samples);
    report("f32 free", &r, 5e-3, 3e-2);
}

int main(void)
{
    RUN_TEST(test_sens_f64);
    RUN_TEST(test_sens_f32);
    RUN_TEST(test_sens_stick_slip);
    return harness_finish("test_sens");
}
