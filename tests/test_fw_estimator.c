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
        estimator_update_I(&est, true, (float)meas, 0.0f, false);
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
        estimator_update_I(&est, true, (float)(0.5 * accel * t * t), 0.0f, false);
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
        estimator_update_I(&est, true, (float)meas, 0.0f, k > 0);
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

/* A rejected reading: the estimate coasts on its prediction. */
static void test_coasts_without_measurement(void)
{
    init();
    for (int k = 0; k < 500; ++k) {
        estimator_update_I(&est, true, (float)(1.0 * k * DT), 0.0f, false);
    }
    const float rate = est.main.x.phidot;
    const float phi = est.main.x.phi;
    estimator_update_I(&est, false, 123.0f, 0.0f, false);
    CHECK(est.main.x.phidot == rate);
    CHECK_NEAR(est.main.x.phi, (double)phi + DT * (double)rate, 1e-6);
}

int main(void)
{
    RUN_TEST(test_quantization_not_amplified);
    RUN_TEST(test_plain_filter_lag);
    RUN_TEST(test_model_aided_on_model_motion);
    RUN_TEST(test_coasts_without_measurement);
    return harness_finish("test_fw_estimator");
}
