/*
 * firmware/safety.c on its own: each fault injected, the latch, the torque
 * cut in the same tick, the shaping (saturation, slew) while healthy, and
 * the reset.
 */
#include <math.h>

#include "harness.h"
#include "safety.h"

#define DT 1e-3f
#define COUNTS_PER_RAD (16384.0f / 6.28318530717958647692f)

static safety s;

static void start_with_slew(float slew_Nm_per_s)
{
    safety_config c;
    safety_config_default(&c);
    c.slew_Nm_per_s = slew_Nm_per_s;
    safety_init(&s, &c, DT, COUNTS_PER_RAD);
}

static void start(void)
{
    start_with_slew(2000.0f);
}

static safety_inputs at(int32_t position, float predicted_rate, bool running)
{
    const safety_inputs in = {
        .position = position,
        .phi_rad = (float)position / COUNTS_PER_RAD,
        .predicted_rate_radps = predicted_rate,
        .outside_envelope = false,
        .has_envelope = false,
        .running = running,
    };
    return in;
}

static uint32_t check_at(int32_t position, float predicted_rate, bool running)
{
    const safety_inputs in = at(position, predicted_rate, running);
    return safety_check_T(&s, &in);
}

/* Saturation at the configured limit, counted; nothing latches. */
static void test_torque_saturated(void)
{
    start_with_slew(50.0f);
    float u = 0.0f;
    for (int i = 0; i < 200; ++i) { /* 0.2 s: past the 0.1 s slew to full torque */
        CHECK_EQ_INT(check_at(0, 0.0f, true), 0);
        u = safety_torque_T(&s, 40.0f, true);
        CHECK(u <= 5.0f);
    }
    CHECK(u == 5.0f);
    CHECK_EQ_INT(s.saturated_ticks, 200);
    for (int i = 0; i < 200; ++i) { /* 10 N m down at 0.05 N m per tick */
        u = safety_torque_T(&s, -1e30f, true);
        CHECK(u >= -5.0f);
    }
    CHECK(u == -5.0f);
    CHECK_EQ_INT(s.faults, 0);
}

/* At 50 N m/s a step request rises by 0.05 N m per 1 ms tick, exactly,
 * and comes down the same way while the servo runs. */
static void test_torque_slew_limited(void)
{
    start_with_slew(50.0f);
    float prev = 0.0f;
    for (int i = 1; i <= 40; ++i) {
        const float u = safety_torque_T(&s, 2.0f, true);
        CHECK_NEAR(u - prev, 0.05, 1e-6);
        prev = u;
    }
    CHECK_NEAR(prev, 2.0, 1e-5);
    CHECK(safety_torque_T(&s, 2.0f, true) == 2.0f); /* arrived: no more limiting */
    CHECK_EQ_INT(s.slew_ticks, 40);
    const float down = safety_torque_T(&s, -2.0f, true);
    CHECK_NEAR(down, 1.95, 1e-6);
}

/* The default: a full-scale reversal takes five periods, not one; a
 * +-0.8 N m PRBS flip passes in one. */
static void test_default_slew(void)
{
    safety_config c;
    safety_config_default(&c);
    safety_init(&s, &c, DT, COUNTS_PER_RAD);
    const float up[] = {2.0f, 4.0f, 5.0f};
    for (int i = 0; i < 3; ++i) {
        CHECK_NEAR(safety_torque_T(&s, 5.0f, true), up[i], 1e-6);
    }
    const float down[] = {3.0f, 1.0f, -1.0f, -3.0f, -5.0f, -5.0f};
    for (int i = 0; i < 6; ++i) {
        CHECK_NEAR(safety_torque_T(&s, -5.0f, true), down[i], 1e-6);
    }
    safety_init(&s, &c, DT, COUNTS_PER_RAD);
    CHECK(safety_torque_T(&s, 0.8f, true) == 0.8f);
    CHECK(safety_torque_T(&s, -0.8f, true) == -0.8f);
    CHECK_EQ_INT(s.slew_ticks, 0);
}

/* Switching the servo off cuts at once, from full torque. */
static void test_off_cuts_without_slew(void)
{
    start_with_slew(50.0f);
    for (int i = 0; i < 200; ++i) {
        (void)safety_torque_T(&s, 5.0f, true);
    }
    CHECK(safety_torque_T(&s, 5.0f, false) == 0.0f);
    /* and starts again from zero */
    CHECK_NEAR(safety_torque_T(&s, 5.0f, true), 0.05, 1e-6);
}

/* Beyond the mechanical limit while running: latched, torque zero in the
 * same tick, stays zero back inside the limits, until cleared. */
static void test_mechanical_limit_cuts(void)
{
    start();
    for (int i = 0; i < 100; ++i) {
        (void)check_at(3000, 0.0f, true);
        (void)safety_torque_T(&s, 3.0f, true);
    }
    const int32_t beyond = (int32_t)(1.41f * COUNTS_PER_RAD);
    CHECK_EQ_INT(check_at(beyond, 0.0f, true), SAFETY_FAULT_LIMIT);
    CHECK(safety_torque_T(&s, 3.0f, true) == 0.0f);
    CHECK_EQ_INT(s.trips, 1);
    CHECK_EQ_INT(check_at(0, 0.0f, true), SAFETY_FAULT_LIMIT);
    CHECK(safety_torque_T(&s, 3.0f, true) == 0.0f);
    safety_clear_T(&s);
    CHECK_EQ_INT(check_at(0, 0.0f, true), 0);
    CHECK(safety_torque_T(&s, 3.0f, true) > 0.0f);
    /* The other side, and a NaN angle (a broken conversion) trips too. */
    CHECK_EQ_INT(check_at(-beyond, 0.0f, true), SAFETY_FAULT_LIMIT);
    safety_clear_T(&s);
    safety_inputs nan_angle = at(0, 0.0f, true);
    nan_angle.phi_rad = NAN;
    CHECK_EQ_INT(safety_check_T(&s, &nan_angle), SAFETY_FAULT_LIMIT);
}

/* With the servo off, a wing beyond the limits latches nothing. */
static void test_limit_ignored_with_servo_off(void)
{
    start();
    const int32_t beyond = (int32_t)(2.0f * COUNTS_PER_RAD);
    CHECK_EQ_INT(check_at(beyond, 0.0f, false), 0);
    CHECK_EQ_INT(s.trips, 0);
}

/* Outside the envelope while running trips only for a set that has an
 * envelope. */
static void test_envelope(void)
{
    start();
    safety_inputs in = at(0, 0.0f, true);
    in.outside_envelope = true;
    in.has_envelope = false;
    CHECK_EQ_INT(safety_check_T(&s, &in), 0);
    in.has_envelope = true;
    in.running = false;
    CHECK_EQ_INT(safety_check_T(&s, &in), 0);
    in.running = true;
    CHECK_EQ_INT(safety_check_T(&s, &in), SAFETY_FAULT_ENVELOPE);
    CHECK(safety_torque_T(&s, 1.0f, true) == 0.0f);
}

/* The model predicts 5 rad/s (13 counts per tick); the encoder reads the
 * same count: stuck after the tenth still tick, not before. */
static void test_stuck_encoder(void)
{
    start();
    (void)check_at(100, 5.0f, false);
    for (int i = 1; i < 10; ++i) {
        CHECK_EQ_INT(check_at(100, 5.0f, false), 0);
    }
    CHECK_EQ_INT(check_at(100, 5.0f, false), SAFETY_FAULT_STUCK);
    CHECK(safety_torque_T(&s, 1.0f, true) == 0.0f);
    CHECK_EQ_INT(s.trips, 1);
}

/* A wing that really moves slowly changes count now and then: never stuck;
 * a wing at rest with the model at rest: never stuck. */
static void test_slow_motion_and_rest_are_not_stuck(void)
{
    start();
    /* 0.05 rad/s: a count every 7.7 ticks; the model predicts the same. */
    for (int i = 0; i < 5000; ++i) {
        const int32_t pos = (int32_t)((float)i * DT * 0.05f * COUNTS_PER_RAD);
        CHECK_EQ_INT(check_at(pos, 0.05f, true), 0);
    }
    for (int i = 0; i < 5000; ++i) {
        CHECK_EQ_INT(check_at(42, 0.0f, true), 0);
    }
    /* Predicted travel just short of 16 counts over a long still spell. */
    start();
    const float rate = 15.5f / (1000.0f * DT * COUNTS_PER_RAD);
    for (int i = 0; i < 1000; ++i) {
        CHECK_EQ_INT(check_at(7, rate, true), 0);
    }
}

/* A non-finite request latches TORQUE and gives zero. */
static void test_nonfinite_request(void)
{
    start();
    CHECK(safety_torque_T(&s, NAN, true) == 0.0f);
    CHECK_EQ_INT(s.faults, SAFETY_FAULT_TORQUE);
    CHECK(safety_torque_T(&s, 1.0f, true) == 0.0f);
    safety_clear_T(&s);
    CHECK(safety_torque_T(&s, INFINITY, true) == 0.0f);
    CHECK_EQ_INT(s.faults, SAFETY_FAULT_TORQUE);
    CHECK_EQ_INT(s.trips, 2);
}

int main(void)
{
    RUN_TEST(test_torque_saturated);
    RUN_TEST(test_torque_slew_limited);
    RUN_TEST(test_default_slew);
    RUN_TEST(test_off_cuts_without_slew);
    RUN_TEST(test_mechanical_limit_cuts);
    RUN_TEST(test_limit_ignored_with_servo_off);
    RUN_TEST(test_envelope);
    RUN_TEST(test_stuck_encoder);
    RUN_TEST(test_slow_motion_and_rest_are_not_stuck);
    RUN_TEST(test_nonfinite_request);
    return harness_finish("test_faults_fw_safety");
}
