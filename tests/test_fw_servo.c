/*
 * Servo modes through the command interface and the fake HAL, with the
 * model as the plant for the closed loop.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "fw_plant.h"
#include "harness.h"
#include "host/hal_fake.h"

#define COUNT_RAD (6.283185307179586 / FW_PLANT_CPR)

static app a;
static fw_plant plant;

static bool command_ok(const char *line)
{
    hal_fake_uart_inject_str(line);
    app_background(&a);
    char reply[TLM_REPLY_TEXT_MAX + 1];
    fw_last_reply(reply, sizeof reply);
    const bool ok = strncmp(reply, "ok", 2) == 0;
    if (!ok) {
        fprintf(stderr, "  '%s' -> '%s'\n", line, reply);
    }
    return ok;
}

/* The duty for torque u at the default 5 N m full scale. */
static int32_t duty_for(double u)
{
    return (int32_t)lround(u / 5.0 * HAL_SERVO_DUTY_MAX);
}

static void start_app(void)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    hal_fake_encoder_set_position(0);
}

static void test_off_is_default_and_zero(void)
{
    start_app();
    bool all_off = true;
    for (int k = 0; k < 100; ++k) {
        app_control_tick(&a);
        all_off &= hal_fake_servo_duty() == 0 && !hal_fake_servo_enabled();
    }
    CHECK(all_off);
    /* Armed is not running. */
    CHECK(command_ok("mode step 1 0.5\n"));
    app_control_tick(&a);
    CHECK(!hal_fake_servo_enabled());
    CHECK(command_ok("start\n"));
    app_control_tick(&a);
    CHECK(hal_fake_servo_enabled());
    CHECK(command_ok("stop\n"));
    app_control_tick(&a);
    CHECK(!hal_fake_servo_enabled());
    CHECK_EQ_INT(hal_fake_servo_duty(), 0);
}

static void test_step_profile(void)
{
    start_app();
    CHECK(command_ok("mode step -1.25 0.2\n"));
    CHECK(command_ok("start\n"));
    int on = 0;
    bool right_level = true;
    for (int k = 0; k < 400; ++k) {
        app_control_tick(&a);
        if (hal_fake_servo_enabled()) {
            on++;
            right_level &= hal_fake_servo_duty() == duty_for(-1.25);
        }
    }
    CHECK(right_level);
    CHECK_EQ_INT(on, 200);
    CHECK_EQ_INT(a.servo.cmd.mode, SERVO_OFF);
    CHECK_EQ_INT(hal_fake_servo_duty(), 0);
}

static void test_chirp_profile(void)
{
    start_app();
    CHECK(command_ok("mode chirp 0.5 1 20 1\n"));
    CHECK(command_ok("start\n"));
    static float u[1100];
    int n = 0;
    for (int k = 0; k < 1100; ++k) {
        app_control_tick(&a);
        if (hal_fake_servo_enabled()) {
            u[n++] = (float)hal_fake_servo_duty() / HAL_SERVO_DUTY_MAX * 5.0f;
        }
    }
    CHECK_EQ_INT(n, 1000);
    float peak = 0.0f;
    int crossings = 0, first_half = 0;
    for (int k = 1; k < n; ++k) {
        peak = fmaxf(peak, fabsf(u[k]));
        if ((u[k - 1] < 0.0f) != (u[k] < 0.0f)) {
            crossings++;
            first_half += k < n / 2;
        }
    }
    CHECK_NEAR(peak, 0.5, 2e-3);
    /* The phase runs 2 pi (f0 + f1) / 2 * D = 2 pi * 10.5: 21 half cycles;
     * the first half second (1 -> 10.5 Hz) holds 2.875 cycles, 5.75 half
     * cycles: the frequency rises. */
    CHECK(crossings >= 20 && crossings <= 22);
    CHECK(first_half >= 5 && first_half <= 6);
}

static void test_prbs_profile(void)
{
    start_app();
    CHECK(command_ok("mode prbs 0.8 0.002 2.2\n"));
    CHECK(command_ok("start\n"));
    static int bits[1100];
    int n = 0;
    bool two_levels = true;
    for (int k = 0; k < 2300; ++k) {
        app_control_tick(&a);
        if (!hal_fake_servo_enabled()) {
            continue;
        }
        const int32_t d = hal_fake_servo_duty();
        two_levels &= d == duty_for(0.8) || d == duty_for(-0.8);
        if (n < 1100 && a.servo.ticks % 2u == 1u) {
            bits[n++] = d > 0;
        }
    }
    CHECK(two_levels);
    CHECK_EQ_INT(n, 1100);
    /* Maximal length: period 511 bits, none shorter, 256 ones per period. */
    bool period_511 = true;
    for (int k = 0; k + 511 < n; ++k) {
        period_511 &= bits[k] == bits[k + 511];
    }
    CHECK(period_511);
    int ones = 0;
    for (int k = 0; k < 511; ++k) {
        ones += bits[k];
    }
    CHECK_EQ_INT(ones, 256);
    bool no_shorter = true;
    for (int p = 1; p < 511; ++p) {
        bool same = true;
        for (int k = 0; k < 511 && same; ++k) {
            same = bits[k] == bits[k + p];
        }
        no_shorter &= !same;
    }
    CHECK(no_shorter);
}

typedef struct {
    double worst_after; /* max |phi - set| after the settling time */
    double final_error; /* mean phi - set over the last 200 ms */
    double max_torque;
    bool saturated_at_end;
} hold_result;

/* Closed loop on the model for 2 s. */
static hold_result run_hold(const char *plant_preset, float phi0, const char *hold_line,
                            double set, double settle_s)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    CHECK_EQ_INT(fw_plant_init(&plant, plant_preset, 1000u, 8u, phi0, 0u), 0);
    fw_plant_loop_tick(&plant, &a);
    CHECK(command_ok(hold_line));
    CHECK(command_ok("start\n"));
    hold_result r = {0};
    for (int k = 0; k < 2000; ++k) {
        fw_plant_loop_tick(&plant, &a);
        const double error = (double)plant.s.x.phi - set;
        r.max_torque = fmax(r.max_torque, fabs((double)plant.u_Nm));
        if (k >= settle_s * 1000.0) {
            r.worst_after = fmax(r.worst_after, fabs(error));
        }
        if (k >= 1800) {
            r.final_error += error / 200.0;
        }
    }
    r.saturated_at_end = a.servo.saturated;
    return r;
}

/*
 * Hold with the model right: the error decays as (1 + w t + (w t)^2 / 2)
 * e^{-w t}, w = 20 rad/s by default, after a start at the torque limit.
 * From 1.15 rad away it is inside two encoder counts after 0.6 s and stays
 * there (measured 1.4e-4 rad).
 */
static void test_hold_converges_on_model(void)
{
    hold_result r = run_hold("poly5_ic1", -1.0f, "mode hold 0.15\n", 0.15, 0.6);
    printf("  hold 0.15 rad from -1.0: worst |error| after 0.6 s %.3g rad, peak torque %.3g N m\n",
           r.worst_after, r.max_torque);
    CHECK(r.worst_after <= 2.0 * COUNT_RAD);
    CHECK(r.max_torque <= 5.0);
    r = run_hold("poly5_ic1", 0.5f, "mode hold -0.2 30\n", -0.2, 0.5);
    printf("  hold -0.2 rad (w 30) from 0.5: worst |error| after 0.5 s %.3g rad\n", r.worst_after);
    CHECK(r.worst_after <= 2.0 * COUNT_RAD);
}

/* 0.3 rad needs more than the 5 N m limit against the aerodynamic moment:
 * the torque stays at the limit, the flag says so, and the wing stops
 * short of the setpoint where 5 N m balances it. */
static void test_hold_saturates_at_limit(void)
{
    const hold_result r = run_hold("poly5_ic1", -0.5f, "mode hold 0.3\n", 0.3, 1.0);
    printf("  hold 0.3 rad: final error %.3g rad at the torque limit\n", r.final_error);
    CHECK(r.max_torque <= 5.0);
    CHECK(r.saturated_at_end);
    CHECK(r.final_error < -4.0 * COUNT_RAD && r.final_error > -0.05);
}

/*
 * With the wrong model (the plant is poly5_ic2, the board believes
 * poly5_ic1) the cancelled moment is off by Q dC_l. A PD law would settle
 * off by Q dC_l / (3 w^2) (more through the estimate's rate bias); the
 * integral removes that, and what is left is the estimate's own angle
 * bias, Q dC_l / w_f^2 with the estimator bandwidth w_f = 150 rad/s
 * (estimator.h): checked to 1.5 times that.
 */
static void test_hold_with_model_error_integral_removes_offset(void)
{
    const double set = 0.15;
    const hold_result r = run_hold("poly5_ic2", -0.5f, "mode hold 0.15\n", set, 1.0);
    model_params right, believed;
    model_preset("poly5_ic2", &right);
    model_preset("poly5_ic1", &believed);
    model_state s;
    model_init(&s, &believed, 1e-3, MODEL_INTEGRATOR_RK4, (float)set);
    model_eval ev_right, ev_believed;
    model_evaluate(&right, s.k.tan_sigma, (float)set, 0.0f, 0.0f, &ev_right);
    model_evaluate(&believed, s.k.tan_sigma, (float)set, 0.0f, 0.0f, &ev_believed);
    const double moment_error = (double)s.k.Q * ((double)ev_right.cl - (double)ev_believed.cl);
    const double pd_offset = moment_error / (3.0 * 400.0);
    const double estimate_bias = moment_error / (150.0 * 150.0);
    printf("  hold 0.15 rad, plant poly5_ic2: final error %.3g rad (PD would leave %.3g, "
           "estimate bias %.3g)\n",
           r.final_error, pd_offset, estimate_bias);
    CHECK(fabs(pd_offset) > 10.0 * COUNT_RAD); /* the model error matters */
    CHECK(fabs(r.final_error) <= 1.5 * fabs(estimate_bias));
}

int main(void)
{
    RUN_TEST(test_off_is_default_and_zero);
    RUN_TEST(test_step_profile);
    RUN_TEST(test_chirp_profile);
    RUN_TEST(test_prbs_profile);
    RUN_TEST(test_hold_converges_on_model);
    RUN_TEST(test_hold_saturates_at_limit);
    RUN_TEST(test_hold_with_model_error_integral_removes_offset);
    return harness_finish("test_fw_servo");
}
