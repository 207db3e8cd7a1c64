/*
 * The rate filter: quantization is not amplified, the lag is what
 * estimator.h says, and on the model's own motion the model-aided filter
 * has none; x1, x2 follow the model's.
 */
#include <math.h>
#include <stdio.h>

#include "estimator.h"
#include "fw_plant.h"
#include "harness.h"

#define DT 1e-3
#define BANDWIDTH 150.0f
#define COUNT_RAD (6.283185307179586 / 16384.0)

static estimator est;
static model_params params;
static fw_plant plant;

static void init(void)
{
    CHECK_EQ_INT(model_preset("poly5_ic1", &params), 0);
    CHECK_EQ_INT(estimator_init(&est, &params, DT, BANDWIDTH), 0);
}

static double quantised(double phi)
{
    return round(phi / COUNT_RAD) * COUNT_RAD;
}

/* A constant 2.05 rad/s read through the encoder: differencing the counts
 * gives 0.38 rad/s steps; the filter's rms error is a fifth of that or
 * less. */
static void test_quantization_not_amplified(void)
{
    init();
    const double rate = 2.05;
    double sq_filter = 0.0, sq_diff = 0.0, prev = quantised(0.0);
    int n = 0;
    for (int k = 0; k < 2000; ++k) {
        const double meas = quantised(rate * k * DT);
        estimator_update_T(&est, true, (float)meas, 0.0f, false);
        if (k > 200) {
            const double e = (double)est.main.x.phidot - rate;
            const double d = (meas - prev) / DT - rate;
            sq_filter += e * e;
            sq_diff += d * d;
            n++;
        }
        prev = meas;
    }
    const double rms_filter = sqrt(sq_filter / n), rms_diff = sqrt(sq_diff / n);
    printf("  2.05 rad/s through the encoder: rms rate error %.3g rad/s (differencing %.3g)\n",
           rms_filter, rms_diff);
    CHECK(rms_diff > 0.1);
    CHECK(rms_filter <= rms_diff / 5.0);
}

/* Without the model (the wing held, or the model unknown) the filter is a
 * plain alpha-beta filter: under a constant acceleration a its rate lags
 * by a * dt * (alpha / beta - 1/2), the discrete form of the 2 / w of
 * estimator.h (12.8 ms at 150 rad/s and 1 kHz). */
static void test_plain_filter_lag(void)
{
    init();
    const double accel = 50.0;
    double t = 0.0;
    for (int k = 0; k < 300; ++k) {
        t = k * DT;
        estimator_update_T(&est, true, (float)(0.5 * accel * t * t), 0.0f, false);
    }
    const double lag_s = (accel * t - (double)est.main.x.phidot) / accel;
    const double expected = DT * ((double)est.alpha / (double)est.beta - 0.5);
    printf("  plain filter: rate lag %.4g s (alpha/beta form %.4g s, 2/w %.4g s)\n", lag_s,
           expected, 2.0 / (double)BANDWIDTH);
    CHECK_NEAR(lag_s, expected, 0.02 * expected);
    CHECK_NEAR(lag_s, 2.0 / (double)BANDWIDTH, 0.1 * 2.0 / (double)BANDWIDTH);
}

/* On the model's own release (the estimator alone, free from the first
 * tick: no hand-over from the shadow), the rate follows the model with no
 * lag: rms error after the first 50 ms under 0.05 rad/s (a plain
 * filter would be off by up to 3.4 rad/s at the release's 255 rad/s^2),
 * and x1 within 3e-5 of the model's (its peak is 4e-3). */
static void test_model_aided_on_model_motion(void)
{
    init();
    CHECK_EQ_INT(fw_plant_init(&plant, "poly5_ic1", 1000u, 8u, -1.12f, 0u), 0);
    double sq = 0.0, worst_x1 = 0.0, peak_x1 = 0.0;
    int n = 0;
    for (int k = 0; k < 3000; ++k) {
        const double meas = quantised((double)plant.s.x.phi);
        estimator_update_T(&est, true, (float)meas, 0.0f, k > 0);
        if (k > 50) {
            const double e = (double)est.main.x.phidot - (double)plant.s.x.phidot;
            sq += e * e;
            n++;
            worst_x1 = fmax(worst_x1, fabs((double)est.main.x.x1 - (double)plant.s.x.x1));
            peak_x1 = fmax(peak_x1, fabs((double)plant.s.x.x1));
        }
        fw_plant_step(&plant);
    }
    const double rms = sqrt(sq / n);
    printf("  model-aided on the model's release: rms rate error %.3g rad/s, x1 error %.3g "
           "(peak x1 %.3g)\n",
           rms, worst_x1, peak_x1);
    CHECK(rms <= 0.05);
    CHECK(worst_x1 <= 3e-5);
    CHECK(peak_x1 > 1e-3);
}

/* The vortex states' step the estimator used to take: model_derivative()'s
 * RK4 over the tick, the rate linear from rate0 to rate1, on the history
 * of `before` (the state before the tick). */
static void reference_vortex_step(const model_state *before, float rate0, float rate1, float *x1,
                                  float *x2)
{
    const uint32_t n = before->k.delay_steps;
    const real_t p_start = delay_line_at(&before->history, n);
    const real_t p_half = model_delayed_rate_midpoint(before, n);
    const real_t p_end = delay_line_at(&before->history, n - 1u);
    const real_t dt = before->k.dt;
    const real_t half = 0.5f * dt;
    model_x k1, k2, k3, k4;
    model_eval ev = before->out;
    model_x y = {*x1, *x2, before->x.phi, rate0};
    model_derivative(before, &y, p_start, 0.0f, &ev, &k1);
    y.x1 = *x1 + half * k1.x1;
    y.x2 = *x2 + half * k1.x2;
    y.phidot = 0.5f * (rate0 + rate1);
    model_derivative(before, &y, p_half, 0.0f, &ev, &k2);
    y.x1 = *x1 + half * k2.x1;
    y.x2 = *x2 + half * k2.x2;
    model_derivative(before, &y, p_half, 0.0f, &ev, &k3);
    y.x1 = *x1 + dt * k3.x1;
    y.x2 = *x2 + dt * k3.x2;
    y.phidot = rate1;
    model_derivative(before, &y, p_end, 0.0f, &ev, &k4);
    const real_t sixth = dt / 6.0f;
    *x1 += sixth * (k1.x1 + 2.0f * (k2.x1 + k3.x1) + k4.x1);
    *x2 += sixth * (k1.x2 + 2.0f * (k2.x2 + k3.x2) + k4.x2);
}

/*
 * The estimator's vortex step (a 2 x 5 matrix, the RK4 step of the linear
 * equations) against model_derivative()'s RK4 on the same rates over a
 * release: the same step up to float rounding. Each tick from the
 * estimator's own state: within 2e-7 of the peak (a few float ulps);
 * carried on its own over the 3 s: within 1e-5 of the peak.
 */
static void test_vortex_step_matches_model_rk4(void)
{
    init();
    CHECK_EQ_INT(fw_plant_init(&plant, "poly5_ic1", 1000u, 8u, -1.12f, 0u), 0);
    static model_state before;
    float ref_x1 = 0.0f, ref_x2 = 0.0f;
    double worst_step = 0.0, worst_carried = 0.0, peak = 0.0;
    for (int k = 0; k < 3000; ++k) {
        before = est.main;
        const bool primed = est.primed;
        estimator_update_T(&est, true, (float)quantised((double)plant.s.x.phi), 0.0f, k > 0);
        if (primed) {
            float x1 = before.x.x1, x2 = before.x.x2;
            reference_vortex_step(&before, before.x.phidot, est.main.x.phidot, &x1, &x2);
            reference_vortex_step(&before, before.x.phidot, est.main.x.phidot, &ref_x1, &ref_x2);
            worst_step = fmax(worst_step, fmax(fabs((double)x1 - (double)est.main.x.x1),
                                               fabs((double)x2 - (double)est.main.x.x2)));
            worst_carried =
                fmax(worst_carried, fmax(fabs((double)ref_x1 - (double)est.main.x.x1),
                                         fabs((double)ref_x2 - (double)est.main.x.x2)));
            peak = fmax(peak, fmax(fabs((double)est.main.x.x1), fabs((double)est.main.x.x2)));
        }
        fw_plant_step(&plant);
    }
    printf("  vortex step vs model_derivative RK4: %.3g per tick, %.3g carried over 3 s "
           "(peak %.3g)\n",
           worst_step, worst_carried, peak);
    CHECK(peak > 1e-3);
    CHECK(worst_step <= 2e-7 * peak);
    CHECK(worst_carried <= 1e-5 * peak);
}

/*
 * The release take-up on its own: from rest at -1.12 rad the wing is found
 * 9 counts further on. The model's own acceleration at rest there (a fresh
 * model_state) gives tau and the rate sqrt(2 a0 moved): the same whether
 * a0 comes from the last held tick or, with no held tick, from a new
 * evaluation (to float rounding); a move against a0 leaves the estimate.
 */
static void test_release_take_up(void)
{
    const float phi0 = -1.12f;
    const float moved = (float)(9.0 * COUNT_RAD);
    static model_state rest;
    CHECK_EQ_INT(model_preset("poly5_ic1", &params), 0);
    CHECK_EQ_INT(model_init(&rest, &params, DT, MODEL_INTEGRATOR_RK4, phi0), 0);
    model_x dx;
    model_derivative(&rest, &rest.x, 0.0f, 0.0f, &rest.out, &dx);
    const double a0 = (double)dx.phidot;
    CHECK(a0 > 100.0);
    const double tau = sqrt(2.0 * (double)moved / a0);
    const double expected = a0 * tau;
    for (int held = 1; held >= 0; --held) {
        CHECK_EQ_INT(estimator_init(&est, &params, DT, BANDWIDTH), 0);
        for (int k = 0; k < 100; ++k) {
            estimator_update_T(&est, true, phi0, 0.0f, held == 0);
        }
        if (held == 0) {
            /* never held: the model pulled the estimate; put it back */
            est.main.x.phi = phi0;
            est.main.x.phidot = 0.0f;
        }
        estimator_release_T(&est, phi0, phi0 + moved, 0.0f);
        printf("  take-up (%s): rate %.6g rad/s, expected %.6g; x2 %.3g, x1 %.3g\n",
               held ? "held C_l" : "new evaluation", (double)est.main.x.phidot, expected,
               (double)est.main.x.x2, (double)est.main.x.x1);
        CHECK_NEAR(est.main.x.phidot, expected, 1e-5 * expected);
        CHECK(est.main.x.phi == phi0 + moved);
        const double p_now = (double)params.rig.l_ref_s * expected;
        CHECK_NEAR(est.main.x.x2, 0.5 * p_now * tau, 1e-4 * 0.5 * p_now * tau);
    }
    /* Against the model's acceleration: not a release it recognises. */
    CHECK_EQ_INT(estimator_init(&est, &params, DT, BANDWIDTH), 0);
    for (int k = 0; k < 100; ++k) {
        estimator_update_T(&est, true, phi0, 0.0f, false);
    }
    const model_x before = est.main.x;
    estimator_release_T(&est, phi0, phi0 - moved, 0.0f);
    CHECK(est.main.x.phidot == before.phidot && est.main.x.phi == before.phi &&
          est.main.x.x1 == before.x1);
}

/* A rejected reading: the estimate coasts on its prediction. */
static void test_coasts_without_measurement(void)
{
    init();
    for (int k = 0; k < 500; ++k) {
        estimator_update_T(&est, true, (float)(1.0 * k * DT), 0.0f, false);
    }
    const float rate = est.main.x.phidot;
    const float phi = est.main.x.phi;
    estimator_update_T(&est, false, 123.0f, 0.0f, false);
    CHECK(est.main.x.phidot == rate);
    CHECK_NEAR(est.main.x.phi, (double)phi + DT * (double)rate, 1e-6);
}

int main(void)
{
    RUN_TEST(test_quantization_not_amplified);
    RUN_TEST(test_plain_filter_lag);
    RUN_TEST(test_model_aided_on_model_motion);
    RUN_TEST(test_vortex_step_matches_model_rk4);
    RUN_TEST(test_release_take_up);
    RUN_TEST(test_coasts_without_measurement);
    return harness_finish("test_fw_estimator");
}
