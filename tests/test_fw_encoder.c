/* Encoder unwrap: the 16-bit counter wraps, the position does not. */
#include <stdint.h>

#include "encoder.h"
#include "harness.h"

/* Fastest the rig may turn, with margin: 100 rad/s at 1 kHz. */
#define RATE_MAX_RADPS 100.0f
#define HZ 1000u
#define CPR 16384u

static void sweep_through_wrap(int32_t start, int32_t step_counts, uint32_t ticks)
{
    encoder e;
    const uint16_t max_step = encoder_max_step(RATE_MAX_RADPS, CPR, HZ);
    encoder_init(&e, max_step);
    int32_t truth = start;
    CHECK(encoder_update_T(&e, (uint16_t)(uint32_t)truth));
    CHECK_EQ_INT(e.position, truth);
    bool all_ok = true;
    for (uint32_t i = 0u; i < ticks; ++i) {
        truth += step_counts;
        all_ok &= encoder_update_T(&e, (uint16_t)(uint32_t)truth);
        all_ok &= e.position == truth;
    }
    CHECK(all_ok);
    CHECK_EQ_INT(e.position, truth);
    CHECK_EQ_INT(e.jumps, 0);
}

static void test_max_step_covers_rig(void)
{
    /* 100 rad/s * 16384 / (2 pi) / 1000 Hz = 260.8 counts per tick. */
    CHECK_EQ_INT(encoder_max_step(RATE_MAX_RADPS, CPR, HZ), 261);
}

/* Up through 32767 -> -32768 (raw 0x7FFF -> 0x8000) and through
 * 65535 -> 0 (raw 0xFFFF -> 0x0000), at the fastest believable step. */
static void test_wrap_upward_at_top_speed(void)
{
    const int32_t step = 261;
    sweep_through_wrap(32767 - 5 * step, step, 20u);
    sweep_through_wrap(-5 * step, step, 20u);
    /* Many revolutions: the raw counter wraps again and again. */
    sweep_through_wrap(0, step, 1000u);
}

static void test_wrap_downward_at_top_speed(void)
{
    const int32_t step = -261;
    sweep_through_wrap(5 * 261, step, 20u);
    sweep_through_wrap(-32768 + 5 * 261, step, 20u);
    sweep_through_wrap(0, step, 1000u);
}

static void test_slow_crossing_each_count(void)
{
    sweep_through_wrap(-3, 1, 6u);
    sweep_through_wrap(3, -1, 6u);
    sweep_through_wrap(32765, 1, 6u);
}

static void test_first_reading_is_signed(void)
{
    encoder e;
    encoder_init(&e, 261u);
    encoder_update_T(&e, (uint16_t)(uint32_t)-2920);
    CHECK_EQ_INT(e.position, -2920);
}

static void test_jump_rejected_and_counted(void)
{
    encoder e;
    encoder_init(&e, 261u);
    encoder_update_T(&e, 100u);
    CHECK(!encoder_update_T(&e, 100u + 262u));
    CHECK_EQ_INT(e.position, 100);
    CHECK_EQ_INT(e.jumps, 1);
    CHECK(!e.fault);
    /* The glitch passes: the next true reading is accepted. */
    CHECK(encoder_update_T(&e, 105u));
    CHECK_EQ_INT(e.position, 105);
    /* A jump that persists latches the fault after ENCODER_FAULT_RUN. */
    for (uint32_t i = 0u; i < ENCODER_FAULT_RUN; ++i) {
        CHECK(!e.fault);
        CHECK(!encoder_update_T(&e, 5000u));
    }
    CHECK(e.fault);
    CHECK_EQ_INT(e.jumps, 1 + ENCODER_FAULT_RUN);
    CHECK_EQ_INT(e.position, 105);
}

/* A reset after the fault: the next reading is the position again (as
 * the first one was), the fault is gone, the jump count and limit stay. */
static void test_restart_keeps_count_and_limit(void)
{
    encoder e;
    encoder_init(&e, 261u);
    encoder_update_T(&e, 100u);
    for (uint32_t i = 0u; i <= ENCODER_FAULT_RUN; ++i) {
        encoder_update_T(&e, 5000u);
    }
    CHECK(e.fault);
    const uint32_t jumps = e.jumps;
    encoder_restart_T(&e);
    CHECK(!e.fault);
    CHECK_EQ_INT(e.jumps, jumps);
    CHECK_EQ_INT(e.max_step_counts, 261);
    CHECK(encoder_update_T(&e, 5000u));
    CHECK_EQ_INT(e.position, 5000);
    CHECK(!encoder_update_T(&e, 5000u + 262u));
}

int main(void)
{
    RUN_TEST(test_max_step_covers_rig);
    RUN_TEST(test_wrap_upward_at_top_speed);
    RUN_TEST(test_wrap_downward_at_top_speed);
    RUN_TEST(test_slow_crossing_each_count);
    RUN_TEST(test_first_reading_is_signed);
    RUN_TEST(test_jump_rejected_and_counted);
    RUN_TEST(test_restart_keeps_count_and_limit);
    return harness_finish("test_fw_encoder");
}
