/*
 * The firmware's command interface on arbitrary bytes, at two levels.
 *
 * The parser: every line of the input through command_parse. The result is
 * 0 or one of the documented codes; an accepted command carries only values
 * inside the bounds it was given (torque within the limit, finite numbers,
 * a terminated name that fits).
 *
 * The application: the same bytes arrive on the fake UART of a freshly
 * initialised app (hal/host), the main loop and the control tick take
 * turns. Whatever was sent, the servo never exceeds the torque limit, the
 * critical sections stay balanced, every frame the board sends decodes
 * cleanly, and every line gets exactly one reply (or is counted as a
 * reply the transmit ring had to drop).
 */
#include <math.h>
#include <string.h>

#include "app.h"
#include "fuzz.h"
#include "fw_commands.h"
#include "fw_plant.h"
#include "host/hal_fake.h"
#include "telemetry.h"

const char fuzz_target_name[] = "commands";

#define LIMIT_NM 0.5f

static bool within(float v, float lo, float hi)
{
    return v >= lo && v <= hi; /* false for NaN */
}

static void check_parsed(const command *c)
{
    FUZZ_REQUIRE(c->name_len <= CMD_NAME_MAX);
    FUZZ_REQUIRE(c->name[c->name_len] == '\0');
    if (c->kind != CMD_MODE) {
        return;
    }
    const servo_command *s = &c->servo;
    FUZZ_REQUIRE(s->mode >= SERVO_OFF && s->mode <= SERVO_HOLD);
    FUZZ_REQUIRE(within(s->amplitude_Nm, -LIMIT_NM, LIMIT_NM));
    FUZZ_REQUIRE(within(s->duration_s, 0.0f, 600.0f));
    FUZZ_REQUIRE(within(s->f0_hz, 0.0f, 1e6f) && within(s->f1_hz, 0.0f, 1e6f));
    FUZZ_REQUIRE(within(s->setpoint_rad, -4.0f, 4.0f));
    FUZZ_REQUIRE(within(s->bandwidth_radps, 0.0f, 1e3f));
}

static void parse_lines(const uint8_t *data, size_t size)
{
    const command_limits lim = {LIMIT_NM, 1000.0f, -1.4f, 1.4f};
    size_t start = 0u;
    for (size_t i = 0u; i <= size; ++i) {
        if (i < size && data[i] != '\n') {
            continue;
        }
        command c;
        const int rc = command_parse((const char *)data + start, i - start, &lim, &c);
        FUZZ_REQUIRE(rc <= CMD_OK && rc >= CMD_EEMPTY);
        FUZZ_REQUIRE(strcmp(command_error_name(rc), "?") != 0);
        if (rc == CMD_OK) {
            check_parsed(&c);
        }
        start = i + 1u;
    }
}

static app a;

/* Every frame on the fake UART decodes; returns the number of replies. */
static size_t replies_sent(void)
{
    size_t replies = 0u, bad = 0u;
    (void)fw_decode_tx(NULL, 0u, &replies, &bad);
    FUZZ_REQUIRE(bad == 0u);
    return replies;
}

static void drive_app(const uint8_t *data, size_t size)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    hal_fake_encoder_set_position(0);
    const float limit = a.cfg.torque_limit_Nm;
    size_t lines = 0u;
    for (size_t i = 0u; i < size; ++i) {
        lines += data[i] == '\n';
    }
    size_t fed = 0u;
    /* The main loop takes a bounded number of bytes a turn and one request
     * waits for the tick: enough turns for every line, then some. */
    for (size_t turn = 0u; turn < 2u * lines + 16u + size / 32u; ++turn) {
        if (fed < size) {
            const size_t chunk = size - fed < 512u ? size - fed : 512u;
            fed += hal_fake_uart_inject(data + fed, chunk);
        }
        app_background(&a);
        app_control_tick(&a);
        FUZZ_REQUIRE(fabsf(a.torque_prev_Nm) <= limit);
        const int32_t duty = hal_fake_servo_duty();
        FUZZ_REQUIRE(duty >= -HAL_SERVO_DUTY_MAX && duty <= HAL_SERVO_DUTY_MAX);
        FUZZ_REQUIRE(hal_fake_critical_depth() == 0);
    }
    FUZZ_REQUIRE(fed == size);
    FUZZ_REQUIRE(a.rx.len <= sizeof a.rx.buf);
    FUZZ_REQUIRE(replies_sent() + a.main_reply_drops == lines);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    parse_lines(data, size);
    if (size <= 2048u) {
        drive_app(data, size);
    }
    return 0;
}
