/* The app as a whole through the fake HAL: telemetry stream, drops,
 * encoder faults, model faults, health. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "fw_plant.h"
#include "harness.h"
#include "host/hal_fake.h"

static app a;
static tlm_record frames[4096];

static void start(void)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    hal_fake_encoder_set_position(-2920);
}

static void ticks(int n)
{
    fw_ticks(&a, n);
}

static void send(const char *line)
{
    fw_send(&a, line);
}

static void test_boot_state(void)
{
    start();
    CHECK_EQ_INT(a.cfg.control_hz, 1000);
    CHECK_EQ_INT(a.est.main.k.delay_steps, 110);
    CHECK_EQ_INT(a.params[0].order, 5);
    CHECK_EQ_INT(a.pred.horizon_steps, 50);
    CHECK_EQ_INT(a.servo.cmd.mode, SERVO_OFF);
    CHECK_EQ_INT(a.faults, 0);
    ticks(1);
    CHECK(!hal_fake_servo_enabled());
    /* Held at -1.12 rad from boot: the model's moment is the holder's, the
     * estimate does not drift (it did, at 0.7 rad/s, when the model's
     * acceleration was applied before the detector had seen 100 ms of
     * rest). */
    ticks(150);
    CHECK(a.est.main.x.phidot == 0.0f);
    CHECK(a.est.main.x.x1 == 0.0f);
}

static void test_frames_in_sequence(void)
{
    start();
    ticks(500);
    const size_t n = fw_decode_tx(frames, 4096u, NULL, NULL);
    CHECK_EQ_INT(n, 500);
    bool in_order = true;
    for (size_t i = 0u; i < n; ++i) {
        in_order &= frames[i].seq == i && frames[i].tick == i && frames[i].period_us == 1000u &&
                    frames[i].enc_position == -2920;
    }
    CHECK(in_order);
    CHECK_NEAR(frames[0].phi_meas, -2920.0 * 6.283185307179586 / 16384.0, 1e-6);
    CHECK_EQ_INT(a.main_tlm_sent, 500);
    /* decimate 5: one frame in five, seq still counts frames. */
    send("decimate 5\n");
    hal_fake_uart_tx_clear();
    ticks(100);
    const size_t m = fw_decode_tx(frames, 4096u, NULL, NULL);
    CHECK_EQ_INT(m, 20);
    CHECK(frames[1].seq == frames[0].seq + 1u && frames[1].tick == frames[0].tick + 5u);
    CHECK_EQ_INT(frames[0].period_us, 1000);
}

/* The tick only queues its record; the main loop frames it. */
static void test_main_loop_frames_each_tick(void)
{
    start();
    hal_fake_uart_tx_clear();
    app_control_tick(&a);
    size_t len;
    (void)hal_fake_uart_tx(&len);
    CHECK_EQ_INT(len, 0);
    app_control_tick(&a);
    app_background(&a);
    const size_t n = fw_decode_tx(frames, 4096u, NULL, NULL);
    CHECK_EQ_INT(n, 2);
    CHECK(frames[0].tick == 0u && frames[1].tick == 1u);
    CHECK(frames[0].seq == 0u && frames[1].seq == 1u);
}

/* A full UART transmit ring drops whole frames (or a tail): counted, a gap
 * in seq, flagged in the next frame sent, and the stream resynchronises. */
static void test_drops_when_uart_full(void)
{
    start();
    hal_fake_uart_tx_room(200u); /* less than three frames */
    for (int k = 0; k < 10; ++k) {
        app_control_tick(&a);
        app_background(&a);
    }
    hal_fake_uart_drain();
    for (int k = 0; k < 10; ++k) {
        app_control_tick(&a);
        app_background(&a);
        hal_fake_uart_drain();
    }
    size_t bad = 0u;
    const size_t n = fw_decode_tx(frames, 4096u, NULL, &bad);
    CHECK_EQ_INT(a.main_tlm_uart_drops, 8);
    CHECK_EQ_INT(a.counters.tlm_dropped, 0);
    CHECK_EQ_INT(a.main_tlm_sent, 12);
    CHECK_EQ_INT(n, 12);
    CHECK_EQ_INT(bad, 1); /* the third frame, cut short */
    CHECK_EQ_INT(frames[2].seq, 10);
    CHECK((frames[2].flags & TLM_FLAG_TLM_DROPPED) != 0u);
    CHECK((frames[3].flags & TLM_FLAG_TLM_DROPPED) == 0u);
}

/* A main loop that falls behind by more than the tick ring: the records
 * that fit come out in order, the rest are lost, counted and flagged in
 * the next frame, and the shadow, which cannot know the lost ticks'
 * torque, stops. */
static void test_drops_when_tick_ring_full(void)
{
    start();
    ticks(150);
    send("release\n");
    CHECK(a.shadow.active);
    hal_fake_uart_tx_clear();
    const uint32_t first_tick = a.tick;
    const uint32_t first_seq = a.tlm_seq;
    for (uint32_t k = 0u; k < TICK_RING_SIZE + 4u; ++k) {
        app_control_tick(&a);
    }
    CHECK_EQ_INT(a.counters.tlm_dropped, 4);
    app_background(&a);
    CHECK(a.shadow.active); /* the records that fit were complete */
    ticks(1);
    const size_t n = fw_decode_tx(frames, 4096u, NULL, NULL);
    CHECK_EQ_INT(n, TICK_RING_SIZE + 1u);
    bool in_order = true;
    for (uint32_t i = 0u; i < TICK_RING_SIZE; ++i) {
        in_order &= frames[i].tick == first_tick + i && frames[i].seq == first_seq + i &&
                    (frames[i].flags & TLM_FLAG_TLM_DROPPED) == 0u &&
                    (frames[i].flags & TLM_FLAG_SHADOW_ACTIVE) != 0u;
    }
    CHECK(in_order);
    const tlm_record *after = &frames[TICK_RING_SIZE];
    CHECK_EQ_INT(after->seq, first_seq + TICK_RING_SIZE + 4u);
    CHECK((after->flags & TLM_FLAG_TLM_DROPPED) != 0u);
    /* A free roll (servo off): the shadow steps over the lost ticks and
     * goes on where a main loop that kept up would have it, bit for bit. */
    CHECK((after->flags & TLM_FLAG_SHADOW_ACTIVE) != 0u);
    CHECK(a.shadow.active && !a.shadow.fault);
    const float starved_pred = after->phi_pred;
    const uint32_t starved_tick = after->tick;
    char reply[TLM_REPLY_TEXT_MAX + 1];
    send("counters\n");
    fw_last_reply(reply, sizeof reply);
    CHECK(strstr(reply, " dropped=4 ") != NULL);

    start();
    ticks(150);
    send("release\n");
    hal_fake_uart_tx_clear();
    ticks((int)TICK_RING_SIZE + 5);
    const size_t m = fw_decode_tx(frames, 4096u, NULL, NULL);
    CHECK_EQ_INT(m, TICK_RING_SIZE + 5u);
    CHECK_EQ_INT(frames[m - 1u].tick, starved_tick);
    CHECK(frames[m - 1u].phi_pred == starved_pred);
    CHECK(starved_pred != frames[0].phi_pred); /* the shadow moved meanwhile */
}

/* Lost ticks with the servo driving: their torque is unknown, so the
 * shadow stops rather than guess. (The encoder creeps a count a tick, so
 * that the stuck check, which has the shadow's motion, stays quiet.) */
static void test_driven_gap_stops_the_shadow(void)
{
    start();
    ticks(150);
    send("mode hold -1.0\n");
    send("start\n");
    ticks(20);
    send("release\n");
    CHECK(a.shadow.active);
    int32_t counts = -2920;
    for (uint32_t k = 0u; k < TICK_RING_SIZE + 2u; ++k) {
        hal_fake_encoder_set_position(++counts);
        app_control_tick(&a);
    }
    CHECK(a.torque_prev_Nm != 0.0f);
    CHECK_EQ_INT(a.faults, 0);
    app_background(&a);
    CHECK(a.shadow.active); /* the records that fit */
    hal_fake_encoder_set_position(++counts);
    ticks(1);
    CHECK(!a.shadow.active && !a.shadow.fault);
}

/* A glitch is rejected and counted, not fed to the estimate; a jump that
 * persists latches the encoder fault: servo off, fault flag, start
 * refused, until reset. */
static void test_encoder_faults(void)
{
    start();
    ticks(10);
    send("mode hold -1.1\n");
    send("start\n");
    CHECK(hal_fake_servo_enabled());
    hal_fake_uart_tx_clear();
    hal_fake_encoder_glitch(5000);
    ticks(1);
    CHECK_EQ_INT(a.counters.enc_jumps, 1);
    CHECK_EQ_INT(a.enc.position, -2920);
    CHECK(hal_fake_servo_enabled());
    CHECK_EQ_INT(fw_decode_tx(frames, 4096u, NULL, NULL), 1);
    CHECK((frames[0].flags & TLM_FLAG_ENCODER_JUMP) != 0u);
    CHECK_NEAR(frames[0].phi_meas, -2920.0 * 6.283185307179586 / 16384.0, 1e-6);
    /* Persisting: the wing "moved" 3000 counts in a tick. */
    hal_fake_encoder_set_position(80);
    ticks((int)ENCODER_FAULT_RUN);
    CHECK((a.faults & APP_FAULT_ENCODER) != 0u);
    CHECK(!hal_fake_servo_enabled());
    CHECK_EQ_INT(hal_fake_servo_duty(), 0);
    /* Safe and latched, and still refreshing the watchdog: a reset would
     * lose the latch and the absolute angle. */
    CHECK(app_healthy(&a));
    send("start\n");
    CHECK(!hal_fake_servo_enabled());
    char reply[TLM_REPLY_TEXT_MAX + 1];
    fw_last_reply(reply, sizeof reply);
    CHECK(strncmp(reply, "err -10 fault", 13) == 0);
    send("reset\n");
    CHECK_EQ_INT(a.faults, 0);
    CHECK_EQ_INT(a.enc.position, 80);
    CHECK(app_healthy(&a));
}

/* A parameter set that validates but makes C_l overflow: the estimate goes
 * non-finite, the fault latches and the servo is off within the tick. */
static void test_nonfinite_model_is_a_fault(void)
{
    start();
    hal_fake_encoder_set_position(800); /* 0.3 rad: X_vbl - X_vbr = 2.3 */
    ticks(5);
    send("param e2 3e38\n");
    send("commit\n");
    CHECK_EQ_INT(a.active_slot, 1);
    send("mode step 1 1\n");
    send("start\n");
    ticks(2);
    CHECK((a.faults & APP_FAULT_ESTIMATE) != 0u);
    CHECK(!hal_fake_servo_enabled());
    hal_fake_uart_tx_clear();
    ticks(1);
    CHECK_EQ_INT(fw_decode_tx(frames, 4u, NULL, NULL), 1);
    CHECK((frames[0].flags & TLM_FLAG_FAULT) != 0u);
    CHECK(frames[0].torque_Nm == 0.0f);
}

/* Healthy while ticks arrive; not once they stop for four periods. */
/* A profile that drives the wing elsewhere and ends there is not a release:
 * the detector must not compare the new rest with the one before the run. */
static void test_servo_run_is_not_a_release(void)
{
    start();
    ticks(300); /* at rest: the detector is armed */
    send("mode step 0.5 0.3\n");
    send("start\n");
    for (int k = 0; k < 300; ++k) { /* driven 500 counts in 0.3 s */
        hal_fake_encoder_set_position(-2920 + (500 * k) / 300);
        ticks(1);
    }
    hal_fake_encoder_set_position(-2420);
    ticks(500); /* the profile has ended; the wing stays */
    CHECK_EQ_INT(a.servo.cmd.mode, SERVO_OFF);
    CHECK_EQ_INT(a.counters.releases, 0);
}

static void test_health_follows_ticks(void)
{
    start();
    ticks(5);
    CHECK(app_healthy(&a));
    hal_fake_cycles_advance(3u * 168000u);
    CHECK(app_healthy(&a));
    hal_fake_cycles_advance(2u * 168000u);
    CHECK(!app_healthy(&a));
    ticks(1);
    CHECK(app_healthy(&a));
}

/* A tick longer than the period is counted (the fake's cycle counter
 * advances 200000 per read: longer than 168000). */
static void test_overrun_counted(void)
{
    start();
    ticks(3);
    CHECK_EQ_INT(a.counters.overruns, 0);
    hal_fake_cycles_per_call(200000u);
    ticks(2);
    CHECK_EQ_INT(a.counters.overruns, 2);
    CHECK(a.counters.cycles_max >= 200000u);
}

int main(void)
{
    RUN_TEST(test_boot_state);
    RUN_TEST(test_frames_in_sequence);
    RUN_TEST(test_main_loop_frames_each_tick);
    RUN_TEST(test_drops_when_uart_full);
    RUN_TEST(test_drops_when_tick_ring_full);
    RUN_TEST(test_driven_gap_stops_the_shadow);
    RUN_TEST(test_encoder_faults);
    RUN_TEST(test_nonfinite_model_is_a_fault);
    RUN_TEST(test_servo_run_is_not_a_release);
    RUN_TEST(test_health_follows_ticks);
    RUN_TEST(test_overrun_counted);
    return harness_finish("test_fw_app");
}
