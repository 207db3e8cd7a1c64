/*
 * Why the board restarted: the restart count kept across resets
 * (hal/stm32f4/reset_count.c, run here as on the board) and what the
 * status and counters replies make of the reset flags (through the app and
 * the fake HAL). The expected names follow RM0090's rule that every reset
 * pulls NRST, so the pin flag accompanies the others.
 */
#include <string.h>

#include "app.h"
#include "fw_plant.h"
#include "harness.h"
#include "host/hal_fake.h"
#include "stm32f4/reset_count.h"

static void test_count_survives_resets_not_power(void)
{
    reset_record rec;
    memset(&rec, 0xA5, sizeof rec); /* RAM after a power-on */
    CHECK_EQ_INT(reset_count_restart(&rec, HAL_RESET_POWER_ON | HAL_RESET_BROWN_OUT | HAL_RESET_PIN), 0);
    CHECK_EQ_INT(reset_count_restart(&rec, HAL_RESET_WATCHDOG | HAL_RESET_PIN), 1);
    CHECK_EQ_INT(reset_count_restart(&rec, HAL_RESET_SOFTWARE | HAL_RESET_PIN), 2);
    CHECK_EQ_INT(reset_count_restart(&rec, HAL_RESET_PIN), 3);
    CHECK_EQ_INT(reset_count_restart(&rec, 0u), 4); /* no flag kept: still a restart */
    CHECK_EQ_INT(reset_count_restart(&rec, HAL_RESET_BROWN_OUT | HAL_RESET_PIN), 0);
    CHECK_EQ_INT(reset_count_restart(&rec, HAL_RESET_WATCHDOG | HAL_RESET_PIN), 1);
}

static void test_count_refuses_garbage(void)
{
    reset_record rec;
    memset(&rec, 0, sizeof rec); /* zeroed RAM (QEMU): not a record */
    CHECK_EQ_INT(reset_count_restart(&rec, HAL_RESET_WATCHDOG | HAL_RESET_PIN), 0);
    CHECK_EQ_INT(reset_count_restart(&rec, HAL_RESET_WATCHDOG | HAL_RESET_PIN), 1);
    rec.restarts ^= 1u << 7; /* one bit of the count lost */
    CHECK_EQ_INT(reset_count_restart(&rec, HAL_RESET_PIN), 0);
    rec.magic ^= 1u;
    CHECK_EQ_INT(reset_count_restart(&rec, HAL_RESET_PIN), 0);
    rec.restarts = UINT32_MAX;
    rec.check = 0u;
    CHECK(reset_count_restart(&rec, HAL_RESET_PIN) == UINT32_MAX); /* saturates */
}

static app a;

/* Send line to an app booted with these reset flags (the reply: fw_reply_*). */
static void boot_and_send(uint32_t flags, uint32_t restarts, const char *line)
{
    hal_fake_reset();
    hal_fake_set_reset_cause(flags, restarts);
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    hal_fake_encoder_set_position(0);
    app_control_tick(&a);
    hal_fake_uart_tx_clear();
    fw_send(&a, line);
}

static void test_status_names_the_cause(void)
{
    static const struct {
        uint32_t flags;
        const char *field;
    } cases[] = {
        {HAL_RESET_POWER_ON | HAL_RESET_BROWN_OUT | HAL_RESET_PIN, " reset=power-on "},
        {HAL_RESET_BROWN_OUT | HAL_RESET_PIN, " reset=brown-out "},
        {HAL_RESET_WATCHDOG | HAL_RESET_PIN, " reset=watchdog "},
        {HAL_RESET_WINDOW_WATCHDOG | HAL_RESET_PIN, " reset=window-watchdog "},
        {HAL_RESET_SOFTWARE | HAL_RESET_PIN, " reset=software "},
        {HAL_RESET_LOW_POWER | HAL_RESET_PIN, " reset=low-power "},
        {HAL_RESET_PIN, " reset=pin "},
        {0u, " reset=unknown "},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        boot_and_send(cases[i].flags, 0u, "status\n");
        CHECK(fw_reply_starts("ok status "));
        CHECK(fw_reply_has(cases[i].field));
    }
}

static void test_counters_count_restarts(void)
{
    boot_and_send(HAL_RESET_WATCHDOG | HAL_RESET_PIN, 3u, "counters\n");
    CHECK(fw_reply_has(" restarts=3"));
    boot_and_send(HAL_RESET_POWER_ON, 0u, "counters\n");
    CHECK(fw_reply_has(" restarts=0"));
    /* The cause is taken at boot: a later change of the flags is not seen. */
    boot_and_send(HAL_RESET_WATCHDOG | HAL_RESET_PIN, 1u, "status\n");
    hal_fake_set_reset_cause(HAL_RESET_PIN, 9u);
    hal_fake_uart_tx_clear();
    fw_send(&a, "status\n");
    CHECK(fw_reply_has(" reset=watchdog "));
}

int main(void)
{
    RUN_TEST(test_count_survives_resets_not_power);
    RUN_TEST(test_count_refuses_garbage);
    RUN_TEST(test_status_names_the_cause);
    RUN_TEST(test_counters_count_restarts);
    return harness_finish("test_fw_reset");
}
