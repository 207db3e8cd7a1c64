/*
 * The truth generator's own transcription checked against MODEL.md's
 * reference values (X_s, Q, b, l_ref, the Euler checkpoints), its RK4 with
 * the dense history checked for convergence, and its bearing and encoder
 * checked for what their physics says. The suite's truth is only as good
 * as this.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "truth_sim.h"

#define SAMPLES 3001u /* 3 s at 1 kHz */

static void test_rig_constants(void)
{
    const truth_wing w = truth_wing_table2();
    CHECK_NEAR(truth_wing_Q(&w), 27358.25, 0.01);
    CHECK_NEAR(truth_wing_b(&w), 4.06557, 1e-5);
    CHECK_NEAR(truth_wing_lref(&w), 0.0031823, 1e-7);
}

/* MODEL.md, "Reference values": printed to 6 decimals. */
static void test_static_breakdown(void)
{
    truth_wing w = truth_wing_table2();
    CHECK_EQ_INT(truth_wing_preset(&w, "poly5_ic1"), 0);
    truth_static s = truth_static_breakdown(&w, 0.0);
    CHECK_NEAR(s.X_sr, 0.642233, 1e-6);
    CHECK_NEAR(s.X_sl, 0.642233, 1e-6);
    s = truth_static_breakdown(&w, 0.3);
    CHECK_NEAR(s.alpha, 0.415856, 1e-6);
    CHECK_NEAR(s.X_sr, 0.111159, 1e-6);
    CHECK_NEAR(s.X_sl, 2.438318, 1e-6);
    s = truth_static_breakdown(&w, -0.5);
    CHECK_NEAR(s.X_sr, 3.359817, 1e-6);
    CHECK_NEAR(s.X_sl, -0.126239, 1e-6);
    CHECK_EQ_INT(truth_wing_preset(&w, "no_such_preset"), -1);
}

/* Worst error at MODEL.md's checkpoints (phi every 0.1 s, forward Euler
 * at 0.2 ms from -1.12 rad). */
static double euler_checkpoint_error(const char *preset, const double *expected)
{
    truth_wing w = truth_wing_table2();
    CHECK_EQ_INT(truth_wing_preset(&w, preset), 0);
    static double phi[15001];
    CHECK_EQ_INT(truth_euler_reference(&w, -1.12, 2e-4, 15000u, phi), 0);
    double worst = 0.0;
    for (int i = 0; i <= 30; ++i) {
        worst = fmax(worst, fabs(phi[500 * i] - expected[i]));
    }
    printf("truth Euler checkpoints, %s: worst %.2e rad\n", preset, worst);
    return worst;
}

static void test_euler_checkpoints(void)
{
    static const double poly5_ic1[31] = {
        -1.1200, 0.7336,  0.0651,  -0.6597, 0.6440,  -0.2341, -0.1841, 0.3801,  -0.3131, 0.0766, 0.1714,
        -0.2078, 0.0283,  0.1273,  -0.1039, -0.0218, 0.0862,  -0.0387, -0.0357, 0.0489,  -0.0053, -0.0306,
        0.0223,  0.0075,  -0.0200, 0.0070,  0.0096,  -0.0107, -0.0001, 0.0075,  -0.0045};
    static const double linear_ic1[31] = {
        -1.1200, 0.3262,  0.5762,  -0.6185, 0.0498,  0.3864,  -0.3325, -0.0116, 0.2504,  -0.1538, -0.0872,
        0.1543,  -0.0215, -0.0949, 0.0641,  0.0322,  -0.0606, 0.0089,  0.0370,  -0.0251, -0.0126, 0.0236,
        -0.0034, -0.0145, 0.0097,  0.0050,  -0.0092, 0.0013,  0.0057,  -0.0038, -0.0020};
    /* The checkpoints carry 4 decimals; this transcription and the one
     * that printed them agree to 2.3e-4 rad at worst (poly5_ic1, at 1.0 s
     * and 1.2 s); a one-sample change in the delay line's length moves
     * them by 1-2e-4, a sign or a coefficient wrong by far more. */
    CHECK(euler_checkpoint_error("poly5_ic1", poly5_ic1) <= 3e-4);
    CHECK(euler_checkpoint_error("linear_ic1", linear_ic1) <= 3e-4);
}

static double max_diff(const double *a, const double *b, size_t n)
{
    double worst = 0.0;
    for (size_t i = 0; i < n; ++i) {
        worst = fmax(worst, fabs(a[i] - b[i]));
    }
    return worst;
}

static truth_rig preset_rig(const char *preset, double T_s)
{
    truth_rig r = truth_rig_plain();
    CHECK_EQ_INT(truth_wing_preset(&r.wing, preset), 0);
    r.wing.T_s = T_s;
    return r;
}

/* RK4 at the generator's 0.02 ms against 0.01 ms, T between grid points:
 * converged to far below a count (3.8e-4 rad). The floor is the square
 * root in X_s (eq. 17-18: D changes sign at phi = +-0.274), not the delay
 * history. Against MODEL.md's Euler at 0.2 ms: "off by up to 0.025 rad". */
static void test_rk4_converged(void)
{
    static double fine[SAMPLES], finer[SAMPLES], euler[15001];
    truth_rig r = preset_rig("poly5_ic1", 0.10337);
    truth_run_stats st;
    CHECK_EQ_INT(truth_release(&r, -1.12, NULL, SAMPLES, fine, NULL, &st), 0);
    r.step_s = 1e-5;
    CHECK_EQ_INT(truth_release(&r, -1.12, NULL, SAMPLES, finer, NULL, &st), 0);
    const double step_halved = max_diff(fine, finer, SAMPLES);
    printf("truth RK4 0.02 ms vs 0.01 ms, T = 0.10337 s: worst %.2e rad over 3 s\n", step_halved);
    CHECK(step_halved < 2e-6);

    r = preset_rig("poly5_ic1", 0.11);
    CHECK_EQ_INT(truth_release(&r, -1.12, NULL, SAMPLES, fine, NULL, &st), 0);
    CHECK_EQ_INT(truth_euler_reference(&r.wing, -1.12, 2e-4, 15000u, euler), 0);
    double worst = 0.0;
    for (int i = 0; i <= 30; ++i) {
        worst = fmax(worst, fabs(fine[100 * i] - euler[500 * i]));
    }
    printf("truth RK4 vs Euler 0.2 ms, poly5_ic1: worst %.4f rad at the checkpoints\n", worst);
    CHECK(worst > 0.015 && worst < 0.03);
}

/* The encoder: the transport delay shifts the reading exactly (3 ms lands
 * on the history's nodes), at rest before the release; the zero offset
 * adds; the eccentricity is zero at the index. */
static void test_encoder(void)
{
    static double plain[SAMPLES], delayed[SAMPLES], offset[SAMPLES];
    truth_rig r = preset_rig("poly5_ic2", 0.095);
    truth_run_stats st;
    CHECK_EQ_INT(truth_release(&r, 0.9, NULL, SAMPLES, plain, NULL, &st), 0);
    r.transport_delay_s = 0.003;
    CHECK_EQ_INT(truth_release(&r, 0.9, NULL, SAMPLES, delayed, NULL, &st), 0);
    CHECK_NEAR(delayed[0], 0.9, 0.0);
    CHECK_NEAR(delayed[2], 0.9, 0.0);
    CHECK(max_diff(delayed + 3, plain, SAMPLES - 3u) < 1e-12);
    r.transport_delay_s = 0.0;
    r.encoder_offset_rad = -0.004;
    CHECK_EQ_INT(truth_release(&r, 0.9, NULL, SAMPLES, offset, NULL, &st), 0);
    for (size_t i = 0; i < SAMPLES; i += 250u) {
        CHECK_NEAR(offset[i] - plain[i], -0.004, 1e-12);
    }
    r.encoder_offset_rad = 0.0;
    r.eccentricity_rad = 0.01;
    r.eccentricity_phase_rad = 0.2;
    CHECK_EQ_INT(truth_release(&r, 0.0, NULL, 10u, offset, NULL, &st), 0);
    CHECK_NEAR(offset[0], 0.0, 1e-15);
}

/* Where the wing came to rest for good (the index of the first sample of
 * the final stretch of constant angle), and the torque the bearing holds
 * there once x1 has died out (T after the stop). */
static size_t rest_start(const double *phi, size_t n)
{
    size_t i = n - 1u;
    while (i > 0u && phi[i - 1u] == phi[n - 1u]) {
        --i;
    }
    return i;
}

static double held_at_rest(const truth_rig *r, double phi)
{
    return r->wing.I_w * truth_wing_Q(&r->wing) * truth_roll_coefficient(&r->wing, phi, 0.0, 0.0);
}

/* The bearing: the wing slips through rate reversals where the torque
 * exceeds the break-away torque, sticks at the first where it does not,
 * and never moves again (nothing excites it); where it rests the held
 * torque is within the break-away torque. Without the bearing the wing is
 * still ringing there. */
static void test_bearing(void)
{
    static double measured[SAMPLES], phi[SAMPLES];
    static const double running[2] = {0.05, 0.04}, breakaway[2] = {10.0, 0.04};
    truth_rig r = preset_rig("poly5_ic1", 0.11);
    truth_run_stats st;
    size_t stop[2];
    for (int k = 0; k < 2; ++k) {
        r.bearing_running_Nm = running[k];
        r.bearing_breakaway_Nm = breakaway[k];
        CHECK_EQ_INT(truth_release(&r, -1.12, NULL, SAMPLES, measured, phi, &st), 0);
        stop[k] = rest_start(phi, SAMPLES);
        const double held = held_at_rest(&r, phi[SAMPLES - 1u]);
        printf("truth bearing %.2f/%.2f N m: %lu slips, stuck at %.3f s, phi %.5f rad holding %.4f N m\n",
               running[k], breakaway[k], st.slip_events, (double)stop[k] * 1e-3, phi[SAMPLES - 1u], held);
        CHECK_EQ_INT(st.stick_events, 1);
        CHECK(stop[k] < SAMPLES - 200u);
        CHECK(fabs(held) <= breakaway[k] + 1e-9);
        CHECK(fabs(phi[stop[k] - 1u] - phi[stop[k]]) < 1e-3); /* it stopped: it did not jump */
    }
    CHECK(stop[0] < stop[1]);                            /* the stronger bearing stops it sooner */
    r.bearing_running_Nm = 0.0;
    r.bearing_breakaway_Nm = 0.0;
    CHECK_EQ_INT(truth_release(&r, -1.12, NULL, SAMPLES, measured, phi, &st), 0);
    CHECK(rest_start(phi, SAMPLES) == SAMPLES - 1u);
}

/* The servo: a constant command with a lagging motor reaches the same
 * angle as the ideal motor once the lag has died out; invalid rigs are
 * refused. */
static void test_servo_and_validation(void)
{
    static double ideal[SAMPLES], lagged[SAMPLES], u[SAMPLES];
    for (size_t i = 0; i < SAMPLES; ++i) {
        u[i] = 0.5;
    }
    truth_rig r = preset_rig("linear_ic1", 0.1);
    truth_run_stats st;
    CHECK_EQ_INT(truth_release(&r, 0.0, u, SAMPLES, ideal, NULL, &st), 0);
    r.motor_lag_s = 0.01;
    CHECK_EQ_INT(truth_release(&r, 0.0, u, SAMPLES, lagged, NULL, &st), 0);
    CHECK(fabs(lagged[50] - ideal[50]) > 1e-4);
    CHECK_NEAR(lagged[SAMPLES - 1u], ideal[SAMPLES - 1u], 1e-4);
    r.bearing_running_Nm = 0.05;
    r.bearing_breakaway_Nm = 0.03; /* below the running torque */
    CHECK_EQ_INT(truth_release(&r, 0.0, u, SAMPLES, lagged, NULL, &st), -1);
    r = preset_rig("linear_ic1", 0.1);
    r.step_s = 3e-5; /* does not divide the sample period */
    CHECK_EQ_INT(truth_release(&r, 0.0, u, SAMPLES, lagged, NULL, &st), -1);
}

int main(void)
{
    RUN_TEST(test_rig_constants);
    RUN_TEST(test_static_breakdown);
    RUN_TEST(test_euler_checkpoints);
    RUN_TEST(test_rk4_converged);
    RUN_TEST(test_encoder);
    RUN_TEST(test_bearing);
    RUN_TEST(test_servo_and_validation);
    return harness_finish("test_truth_sim");
}
