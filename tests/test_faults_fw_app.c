/*
 * Faults injected into the whole control application through the fake HAL
 * (hal/host), each asserting the state, the flag and the counter that
 * result: a stuck encoder, an estimate outside the identified envelope, a
 * roll beyond the mechanical limits, the torque's saturation and slew, a
 * refused stored parameter block, the counter wrap at top speed, an
 * overrun reported, the watchdog rule of the main loop, and command lines
 * that lost bytes in reception (discarded whole, one error reply).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "fw_plant.h"
#include "harness.h"
#include "host/hal_fake.h"
#include "param_block.h"

#define COUNTS_PER_RAD (16384.0 / 6.283185307179586)

static app a;
static tlm_record frames[64];

static void start(int32_t position)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    hal_fake_encoder_set_position(position);
}

static void ticks(int n)
{
    fw_ticks(&a, n);
}

static void send(const char *line)
{
    fw_send(&a, line);
}

static int32_t duty_for(float torque_Nm)
{
    return servo_duty(&a.servo, torque_Nm);
}

/* The last telemetry record sent. */
static tlm_record last_frame(void)
{
    const size_t n = fw_decode_tx(frames, 64u, NULL, NULL);
    tlm_record r;
    memset(&r, 0, sizeof r);
    if (n > 0u) {
        r = frames[n - 1u];
    }
    return r;
}

/*
 * Released (on command) at -1.12 rad, the shadow model accelerates at
 * about 250 rad/s^2, while the encoder keeps reading the same count: the
 * tenth still tick, with 30 counts of predicted travel, latches STUCK.
 */
static void test_stuck_encoder_after_release(void)
{
    start(-2920);
    ticks(150);
    send("release\n");
    CHECK(a.shadow.active);
    int latched_at = -1;
    for (int k = 0; k < 50 && latched_at < 0; ++k) {
        ticks(1);
        if ((a.faults & APP_FAULT_STUCK) != 0u) {
            latched_at = k;
        }
    }
    printf("  stuck encoder latched %d ticks after the release command's tick\n", latched_at);
    CHECK(latched_at >= 0 && latched_at <= 12);
    CHECK_EQ_INT(a.safety.trips, 1);
    CHECK(!hal_fake_servo_enabled());
    hal_fake_uart_tx_clear();
    ticks(1);
    CHECK((last_frame().flags & TLM_FLAG_FAULT) != 0u);
    CHECK(app_healthy(&a)); /* latched and safe: the watchdog keeps the latch */
    send("status\n");
    CHECK(fw_reply_has("faults=0x00000020"));
    send("mode step 1 1\n");
    send("start\n");
    CHECK(fw_reply_starts("err -10 fault"));
    CHECK(!hal_fake_servo_enabled());
    send("reset\n");
    CHECK_EQ_INT(a.faults, 0);
}

/* A main loop that fell behind by more than the tick ring during a free
 * roll: the shadow steps over the lost ticks, so when the encoder sticks
 * later the check still has its prediction (it used to stop the shadow,
 * and with it the check, for the rest of the release). */
static void test_stuck_encoder_after_a_starved_main_loop(void)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    fw_plant plant;
    CHECK_EQ_INT(fw_plant_init(&plant, "poly5_ic1", 1000u, 10u, -1.12f, 200u), 0);
    for (int k = 0; k < 220; ++k) {
        fw_plant_loop_tick(&plant, &a);
    }
    CHECK(a.shadow.active);
    for (uint32_t k = 0u; k < TICK_RING_SIZE + 4u; ++k) {
        hal_fake_encoder_set_position(fw_plant_counts(&plant));
        app_control_tick(&a);
        fw_plant_step(&plant);
    }
    CHECK(a.counters.tlm_dropped > 0u);
    for (int k = 0; k < 30; ++k) {
        fw_plant_loop_tick(&plant, &a);
    }
    CHECK(a.shadow.active);
    CHECK_EQ_INT(a.faults, 0);
    int latched_at = -1;
    for (int k = 0; k < 50 && latched_at < 0; ++k) {
        ticks(1); /* the encoder stays where the plant left it */
        if ((a.faults & APP_FAULT_STUCK) != 0u) {
            latched_at = k;
        }
    }
    printf("  after %u starved ticks: stuck encoder latched %d ticks after it stuck\n",
           TICK_RING_SIZE + 4u, latched_at);
    CHECK(latched_at >= 0 && latched_at <= 12);
    CHECK(!hal_fake_servo_enabled());
}

/* The same release with the encoder following the wing (the model as the
 * plant): three seconds of motion, no fault. */
static void test_moving_wing_is_not_stuck(void)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    fw_plant plant;
    CHECK_EQ_INT(fw_plant_init(&plant, "poly5_ic1", 1000u, 10u, -1.12f, 200u), 0);
    for (int k = 0; k < 3200; ++k) {
        fw_plant_loop_tick(&plant, &a);
    }
    CHECK(a.shadow.active);
    CHECK_EQ_INT(a.faults, 0);
    CHECK_EQ_INT(a.safety.trips, 0);
}

/* Move the encoder to target counts at at most step counts a tick. */
static void move_to(int32_t target, int32_t step, bool check_same_tick_cut)
{
    int32_t pos = a.enc.position;
    while (pos != target) {
        pos += target > pos ? (target - pos < step ? target - pos : step)
                            : (pos - target < step ? target - pos : -step);
        hal_fake_encoder_set_position(pos);
        ticks(1);
        if (check_same_tick_cut && a.faults != 0u) {
            /* the tick that latched has already cut the PWM */
            CHECK(!hal_fake_servo_enabled());
            CHECK_EQ_INT(hal_fake_servo_duty(), 0);
            return;
        }
    }
}

/*
 * A parameter set identified on X_vbr in [0, 2]: holding at 0 rad (X_vb
 * 0.64) runs; driven towards -0.5 rad (X_vbr 3.36) the estimate leaves
 * the envelope and the tick that sees it cuts the torque and latches
 * ENVELOPE. With the servo off the same excursion latches nothing.
 */
static void test_envelope_cuts_torque(void)
{
    start(0);
    ticks(5);
    send("param has_envelope 1\n");
    send("param envelope_xvbr_min 0\n");
    send("param envelope_xvbr_max 2\n");
    send("param envelope_xvbl_min -1\n");
    send("param envelope_xvbl_max 3\n");
    send("commit\n");
    CHECK(fw_reply_starts("ok commit"));
    ticks(5);
    CHECK(a.params[a.active_slot].has_envelope);
    /* servo off: reported, not latched */
    move_to(-1304, 100, false);
    ticks(5);
    CHECK((a.est.main.out.flags & MODEL_FLAG_ENVELOPE_R) != 0u);
    CHECK_EQ_INT(a.faults, 0);
    hal_fake_uart_tx_clear();
    ticks(1);
    CHECK((last_frame().flags & TLM_FLAG_ENVELOPE) != 0u);
    move_to(0, 100, false);
    ticks(20);
    CHECK((a.est.main.out.flags & MODEL_FLAG_ENVELOPE_R) == 0u);
    /* servo on */
    send("mode hold 0\n");
    send("start\n");
    CHECK(hal_fake_servo_enabled());
    move_to(-1304, 100, true);
    CHECK((a.faults & APP_FAULT_ENVELOPE) != 0u);
    CHECK(!hal_fake_servo_enabled());
    CHECK_EQ_INT(a.servo.cmd.mode, SERVO_OFF);
    CHECK_EQ_INT(a.safety.trips, 1);
}

/* A step drives the wing beyond +1.4 rad: the tick that measures it cuts
 * the torque, latches LIMIT, and it stays cut back inside the limits. */
static void test_mechanical_limit_cuts_torque(void)
{
    start(3000);
    ticks(5);
    send("mode step 1 5\n");
    send("start\n");
    CHECK(hal_fake_servo_enabled());
    move_to((int32_t)(1.45 * COUNTS_PER_RAD), 50, true);
    CHECK((a.faults & APP_FAULT_LIMIT) != 0u);
    CHECK(a.enc.position > (int32_t)(1.4 * COUNTS_PER_RAD));
    hal_fake_uart_tx_clear();
    move_to(3000, 100, false);
    ticks(5);
    CHECK(!hal_fake_servo_enabled());
    CHECK((last_frame().flags & TLM_FLAG_FAULT) != 0u);
    CHECK(last_frame().torque_Nm == 0.0f);
    send("reset\n");
    send("start\n");
    CHECK(hal_fake_servo_enabled());
}

/* A 4.9 N m step reaches the motor as 2, 4, 4.9 N m (the default slew of
 * 2000 N m/s at 1 kHz); stop is immediate; a request beyond the limit never
 * reaches it. */
static void test_torque_slew_and_limit(void)
{
    start(0);
    ticks(5);
    send("mode step 4.9 2\n");
    hal_fake_uart_inject_str("start\n");
    app_background(&a);
    const float expect[] = {2.0f, 4.0f, 4.9f, 4.9f};
    for (int k = 0; k < 4; ++k) {
        app_control_tick(&a);
        CHECK_EQ_INT(hal_fake_servo_duty(), duty_for(expect[k]));
    }
    CHECK(a.safety.slew_ticks >= 2u);
    hal_fake_uart_inject_str("stop\n");
    app_background(&a);
    app_control_tick(&a);
    CHECK(!hal_fake_servo_enabled());
    CHECK_EQ_INT(hal_fake_servo_duty(), 0);
    /* The hold law asks for more than 5 N m to hold 0.3 rad: never more
     * than the limit reaches the PWM. */
    send("mode hold 1.2\n");
    send("start\n");
    int32_t worst = 0;
    for (int k = 0; k < 200; ++k) {
        ticks(1);
        const int32_t d = hal_fake_servo_duty();
        worst = d > worst ? d : (-d > worst ? -d : worst);
    }
    CHECK(worst <= duty_for(5.0f));
    CHECK(worst == duty_for(5.0f));
}

/* The encoder counter wraps from 65535 to 0 (and back) at 261 counts a
 * tick, the fastest the rig can turn: the position runs on, nothing is
 * rejected; one count more than that in a tick is a jump. */
static void test_counter_wrap_at_top_speed(void)
{
    start(0);
    hal_fake_encoder_set(65535u - 5u * 261u);
    ticks(1);
    const int32_t first = a.enc.position;
    uint16_t raw = (uint16_t)(65535u - 5u * 261u);
    for (int k = 0; k < 10; ++k) {
        raw = (uint16_t)(raw + 261u);
        hal_fake_encoder_set(raw);
        ticks(1);
    }
    CHECK_EQ_INT(a.enc.position, first + 10 * 261);
    CHECK_EQ_INT(a.counters.enc_jumps, 0);
    for (int k = 0; k < 10; ++k) {
        raw = (uint16_t)(raw - 261u);
        hal_fake_encoder_set(raw);
        ticks(1);
    }
    CHECK_EQ_INT(a.enc.position, first);
    CHECK_EQ_INT(a.counters.enc_jumps, 0);
    raw = (uint16_t)(raw - 262u);
    hal_fake_encoder_set(raw);
    ticks(1);
    CHECK_EQ_INT(a.counters.enc_jumps, 1);
    CHECK_EQ_INT(a.enc.position, first);
}

/* A stored block: a good one becomes the active set; a damaged one, one
 * of another version, and erased flash are refused with their code, the
 * servo stays off and start is refused until reset. */
static void test_stored_parameter_block(void)
{
    model_params p;
    model_preset("poly5_ic2", &p);
    uint8_t block[PARAM_BLOCK_SIZE];
    param_block_encode(&p, block);

    start(-2920);
    CHECK_EQ_INT(app_load_param_block(&a, block, sizeof block), PARAM_BLOCK_OK);
    ticks(2);
    CHECK(a.params[a.active_slot].T_s == 0.12);
    CHECK_EQ_INT(a.est.main.k.delay_steps, 120);
    CHECK_EQ_INT(a.faults, 0);

    const struct {
        size_t byte;
        uint8_t flip;
        const char *name;
    } damage[] = {{40u, 0x01u, "block=crc"}, {4u, 0x02u, "block=crc"}, {0u, 0xFFu, "block=magic"}};
    for (size_t i = 0; i < sizeof damage / sizeof damage[0]; ++i) {
        uint8_t bad[PARAM_BLOCK_SIZE];
        memcpy(bad, block, sizeof bad);
        bad[damage[i].byte] ^= damage[i].flip;
        start(-2920);
        CHECK(app_load_param_block(&a, bad, sizeof bad) < 0);
        ticks(2);
        CHECK((a.faults & APP_FAULT_PARAMS) != 0u);
        CHECK(a.params[a.active_slot].T_s == 0.11); /* the default set stays */
        send("status\n");
        CHECK(fw_reply_has(damage[i].name));
        send("mode step 1 1\n");
        send("start\n");
        CHECK(fw_reply_starts("err -10 fault"));
        CHECK(!hal_fake_servo_enabled());
    }
    uint8_t erased[PARAM_BLOCK_SIZE];
    memset(erased, 0xFF, sizeof erased);
    start(-2920);
    CHECK_EQ_INT(app_load_param_block(&a, erased, sizeof erased), PARAM_BLOCK_EMAGIC);
    send("reset\n");
    CHECK_EQ_INT(a.faults, 0);
    send("start\n");
    CHECK(fw_reply_starts("ok start"));
}

/* Two overrunning ticks are counted and show in the counters reply. */
static void test_overrun_reported(void)
{
    start(0);
    ticks(3);
    hal_fake_cycles_per_call(200000u);
    ticks(2);
    hal_fake_cycles_per_call(1u);
    send("counters\n");
    CHECK(fw_reply_has(" overruns=2"));
}

/* n passes of the board's main loop (firmware/main.c), each after a tick
 * when ticking; returns how many refreshed the watchdog. */
static uint32_t main_loop_refreshes(int n, bool ticking)
{
    const uint32_t before = hal_fake_watchdog_refreshes();
    for (int k = 0; k < n; ++k) {
        if (ticking) {
            app_control_tick(&a);
        }
        app_background(&a);
        if (app_healthy(&a)) {
            hal_watchdog_refresh();
        }
    }
    return hal_fake_watchdog_refreshes() - before;
}

/* The main loop's rule (firmware/main.c): refresh the watchdog only when
 * app_healthy. Healthy ticks: every pass refreshes; ticks that stop: none
 * does. A latched fault has already made the servo safe and refreshes on:
 * a reset would clear the latch and re-zero the encoder (firmware/app.h). */
static void test_watchdog_only_from_healthy_loop(void)
{
    start(0);
    ticks(5);
    CHECK_EQ_INT(main_loop_refreshes(10, true), 10);
    /* ticks stop: the main loop runs on, the watchdog is left to bite */
    hal_fake_cycles_advance(5u * 168000u);
    CHECK_EQ_INT(main_loop_refreshes(10, false), 0);
    /* a latched fault: safe, and the latch survives */
    send("mode step 1 5\n");
    send("start\n");
    move_to((int32_t)(1.45 * COUNTS_PER_RAD), 200, false);
    CHECK(a.faults != 0u);
    CHECK(!hal_fake_servo_enabled());
    CHECK_EQ_INT(main_loop_refreshes(10, true), 10);
    CHECK(a.faults != 0u);
}


/* Main-loop passes until the receive ring is empty (no tick is needed:
 * '\r' and parameter edits are handled in the main loop). */
static void drain_rx(void)
{
    for (int i = 0; i < 200; ++i) {
        app_background(&a);
    }
}

static size_t replies_sent(void)
{
    size_t replies = 0u;
    fw_decode_tx(frames, 64u, &replies, NULL);
    return replies;
}

/*
 * "param e0 1" + bytes lost + "5" must not become "param e0 15": with the
 * receive ring full after "param e0 1", the "0\n" that follows is lost,
 * and "5\n" ends the damaged line. The loss falls at every index of the
 * fake's ring in turn (the filler '\r' bytes before the command shift it).
 * Every time: e0 unchanged, exactly one error reply naming the overflow,
 * and the next intact line is executed. (On main: "ok param", e0 = 15.)
 */
static void test_rx_overflow_discards_line_at_every_ring_position(void)
{
    static uint8_t filler[HAL_FAKE_RX_CAP];
    memset(filler, '\r', sizeof filler);
    const char *cmd = "param e0 1";
    size_t failures = 0u;
    for (size_t pos = 0u; pos < HAL_FAKE_RX_CAP && failures < 3u; ++pos) {
        start(0);
        hal_fake_uart_inject(filler, pos); /* move the ring's tail to pos */
        drain_rx();
        const float e0_before = a.staging.e[0];
        hal_fake_uart_tx_clear();
        const size_t fill = HAL_FAKE_RX_CAP - strlen(cmd);
        hal_fake_uart_inject(filler, fill);
        hal_fake_uart_inject_str(cmd);
        hal_fake_uart_inject_str("0\n"); /* the ring is full: lost */
        drain_rx();
        hal_fake_uart_inject_str("5\n");
        drain_rx();
        const bool ok = a.staging.e[0] == e0_before && replies_sent() == 1u &&
                        fw_reply_starts("err -13 lost") && fw_reply_has("receive overflow");
        if (!CHECK(ok)) {
            fprintf(stderr, "  ring position %zu\n", pos);
            failures++;
        }
        send("param e0 2\n");
        if (!CHECK(fw_reply_starts("ok") && a.staging.e[0] == 2.0f)) {
            failures++;
        }
    }
}

/* A byte with a framing or a noise error: its line is dropped whole. */
static void test_damaged_byte_discards_line(void)
{
    const uint32_t causes[] = {HAL_UART_RX_FRAMING, HAL_UART_RX_NOISE};
    const char *names[] = {"framing error", "noise error"};
    for (size_t k = 0; k < 2; ++k) {
        start(0);
        const float e0_before = a.staging.e[0];
        hal_fake_uart_tx_clear();
        hal_fake_uart_inject_str("param e0 1");
        hal_fake_uart_inject_damaged(causes[k]);
        hal_fake_uart_inject_str("5\n");
        drain_rx();
        CHECK(a.staging.e[0] == e0_before);
        CHECK_EQ_INT(replies_sent(), 1);
        CHECK(fw_reply_has(names[k]));
        send("status\n");
        CHECK(fw_reply_starts("ok status"));
    }
}

int main(void)
{
    RUN_TEST(test_stuck_encoder_after_release);
    RUN_TEST(test_stuck_encoder_after_a_starved_main_loop);
    RUN_TEST(test_moving_wing_is_not_stuck);
    RUN_TEST(test_envelope_cuts_torque);
    RUN_TEST(test_mechanical_limit_cuts_torque);
    RUN_TEST(test_torque_slew_and_limit);
    RUN_TEST(test_counter_wrap_at_top_speed);
    RUN_TEST(test_stored_parameter_block);
    RUN_TEST(test_overrun_reported);
    RUN_TEST(test_watchdog_only_from_healthy_loop);
    RUN_TEST(test_rx_overflow_discards_line_at_every_ring_position);
    RUN_TEST(test_damaged_byte_discards_line);
    return harness_finish("test_faults_fw_app");
}
