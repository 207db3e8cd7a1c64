/* The command parser, the line assembler, and every reply of the app. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "fw_commands.h"
#include "harness.h"
#include "host/hal_fake.h"
#include "param_keys.h"
#include "reply.h"
#include "telemetry.h"
#include "fw_plant.h"

static const command_limits limits = {.torque_limit_Nm = 5.0f, .control_hz = 1000.0f,
                                      .phi_min_rad = -1.4f, .phi_max_rad = 1.4f};

static int parse(const char *line, command *c)
{
    return command_parse(line, strlen(line), &limits, c);
}

static void test_every_command_parses(void)
{
    command c;
    CHECK_EQ_INT(parse("mode off", &c), CMD_OK);
    CHECK_EQ_INT(c.kind, CMD_MODE);
    CHECK_EQ_INT(c.servo.mode, SERVO_OFF);
    CHECK_EQ_INT(parse("mode step -1.5 0.25", &c), CMD_OK);
    CHECK_EQ_INT(c.servo.mode, SERVO_STEP);
    CHECK(c.servo.amplitude_Nm == -1.5f && c.servo.duration_s == 0.25f);
    CHECK_EQ_INT(parse("mode chirp 0.5 1 20 10", &c), CMD_OK);
    CHECK(c.servo.mode == SERVO_CHIRP && c.servo.f0_hz == 1.0f && c.servo.f1_hz == 20.0f &&
          c.servo.duration_s == 10.0f);
    CHECK_EQ_INT(parse("mode prbs 0.8 0.005 30", &c), CMD_OK);
    CHECK(c.servo.mode == SERVO_PRBS && c.servo.bit_ticks == 5u);
    CHECK_EQ_INT(parse("mode hold 0.2", &c), CMD_OK);
    CHECK(c.servo.mode == SERVO_HOLD && c.servo.setpoint_rad == 0.2f &&
          c.servo.bandwidth_radps == 20.0f);
    CHECK_EQ_INT(parse("mode  hold   -0.1  35 ", &c), CMD_OK);
    CHECK(c.servo.setpoint_rad == -0.1f && c.servo.bandwidth_radps == 35.0f);
    const struct {
        const char *line;
        command_kind kind;
    } bare[] = {{"start", CMD_START},   {"stop", CMD_STOP},     {"release", CMD_RELEASE},
                {"reset", CMD_RESET},   {"commit", CMD_COMMIT}, {"status", CMD_STATUS},
                {"counters", CMD_COUNTERS}};
    for (size_t i = 0u; i < sizeof bare / sizeof bare[0]; ++i) {
        CHECK_EQ_INT(parse(bare[i].line, &c), CMD_OK);
        CHECK_EQ_INT(c.kind, bare[i].kind);
    }
    CHECK_EQ_INT(parse("preset poly5_ic2", &c), CMD_OK);
    CHECK(c.kind == CMD_PRESET && strcmp(c.name, "poly5_ic2") == 0);
    CHECK_EQ_INT(parse("param e3 -176.9133e-5", &c), CMD_OK);
    CHECK(c.kind == CMD_PARAM && strcmp(c.name, "e3") == 0);
    CHECK((float)c.value == -176.9133e-5f);
    CHECK_EQ_INT(parse("param I_w_kgm2 0x3cf9db23", &c), CMD_OK);
    CHECK((float)c.value == 0.0305f);
    CHECK_EQ_INT(parse("lookahead 0.04", &c), CMD_OK);
    CHECK(c.kind == CMD_LOOKAHEAD && c.value == 0.04 && c.count == 0u);
    CHECK_EQ_INT(parse("lookahead 0.05 10", &c), CMD_OK);
    CHECK_EQ_INT(c.count, 10);
    CHECK_EQ_INT(parse("decimate 4", &c), CMD_OK);
    CHECK(c.kind == CMD_DECIMATE && c.count == 4u);
}

static void test_numbers(void)
{
    command c;
    const struct {
        const char *text;
        float value;
    } good[] = {{"1", 1.0f},        {"-1.12", -1.12f},   {"+0.5", 0.5f},  {".25", 0.25f},
                {"3.", 3.0f},       {"1e-5", 1e-5f},     {"2.5E+2", 250.0f},
                {"0x3f800000", 1.0f}, {"0xBF8F5C29", -1.12f},
                {"0.000000000000000000000000012345678901234567890123", 1.2345678901234567890123e-26f}};
    for (size_t i = 0u; i < sizeof good / sizeof good[0]; ++i) {
        char line[96];
        snprintf(line, sizeof line, "param e0 %s", good[i].text);
        CHECK_EQ_INT(parse(line, &c), CMD_OK);
        if (!CHECK((float)c.value == good[i].value)) {
            fprintf(stderr, "  %s -> %.9g\n", good[i].text, c.value);
        }
    }
    const char *bad[] = {"-", ".", "1e", "1e+", "0x3f80000", "0x3f80000g", "1.2.3", "abc",
                         "1,5", "--1", "nan", "inf"};
    for (size_t i = 0u; i < sizeof bad / sizeof bad[0]; ++i) {
        char line[96];
        snprintf(line, sizeof line, "param e0 %s", bad[i]);
        if (!CHECK_EQ_INT(parse(line, &c), CMD_ENUMBER)) {
            fprintf(stderr, "  accepted '%s'\n", bad[i]);
        }
    }
}

static void test_every_parse_error(void)
{
    command c;
    CHECK_EQ_INT(parse("", &c), CMD_EEMPTY);
    CHECK_EQ_INT(parse("   ", &c), CMD_EEMPTY);
    CHECK_EQ_INT(parse("launch", &c), CMD_EUNKNOWN);
    CHECK_EQ_INT(parse("mode spin 1", &c), CMD_EUNKNOWN);
    CHECK_EQ_INT(parse("START", &c), CMD_EUNKNOWN);
    CHECK_EQ_INT(parse("start now", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("mode", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("mode off 1", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("mode step 1", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("mode chirp 1 2 3", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("mode prbs 1 2", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("mode hold", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("mode hold 1 2 3", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("preset", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("param e0", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("lookahead", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("decimate", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("a b c d e f g h", &c), CMD_EARGS);
    CHECK_EQ_INT(parse("mode step x 1", &c), CMD_ENUMBER);
    CHECK_EQ_INT(parse("mode hold 0.1 fast", &c), CMD_ENUMBER);
    CHECK_EQ_INT(parse("decimate two", &c), CMD_ENUMBER);
    CHECK_EQ_INT(parse("mode step 5.01 1", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("mode step 1 -1", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("mode step 1 601", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("mode chirp 1 0 251 10", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("mode chirp 1 1 10 0", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("mode prbs 1 0.0001 10", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("mode hold 4 20", &c), CMD_ERANGE);
    /* beyond the +-1.4 rad angle limit (on main: accepted up to 3.2) */
    CHECK_EQ_INT(parse("mode hold 1.5 20", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("mode hold -1.41", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("mode hold 1.39", &c), CMD_OK);
    CHECK_EQ_INT(parse("mode hold 0.1 500", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("mode step 0x7fc00000 1", &c), CMD_ERANGE); /* NaN bits */
    CHECK_EQ_INT(parse("mode step 0x7f800000 1", &c), CMD_ERANGE); /* +inf bits */
    CHECK_EQ_INT(parse("lookahead 2", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("lookahead 0.05 0", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("lookahead 0.05 2.5", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("decimate 0", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("decimate 1.5", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("decimate 1001", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("preset a_name_longer_than_thirty_one_bytes", &c), CMD_ERANGE);
    CHECK_EQ_INT(parse("param a_key_longer_than_thirty_one_bytes 1", &c), CMD_EKEY);
    const char tab[] = "status\tnow";
    CHECK_EQ_INT(command_parse(tab, sizeof tab - 1u, &limits, &c), CMD_EBADCHAR);
    const char high[] = "mode \xff";
    CHECK_EQ_INT(command_parse(high, sizeof high - 1u, &limits, &c), CMD_EBADCHAR);
    char longer[CMD_LINE_MAX + 2];
    memset(longer, 'a', sizeof longer);
    CHECK_EQ_INT(command_parse(longer, sizeof longer, &limits, &c), CMD_ETOOLONG);
    CHECK(strcmp(command_error_name(CMD_EKEY), "key") == 0);
    CHECK(strcmp(command_error_name(-99), "?") == 0);
    CHECK(strcmp(command_error_name(3), "?") == 0);
}

static void test_param_keys(void)
{
    model_params p;
    model_preset("poly5_ic1", &p);
    CHECK_EQ_INT(param_key_set(&p, "e8", 2u, 1.5), PARAM_KEY_OK);
    CHECK(p.e[8] == 1.5f);
    CHECK_EQ_INT(param_key_set(&p, "order", 5u, 3.0), PARAM_KEY_OK);
    CHECK_EQ_INT(p.order, 3);
    CHECK_EQ_INT(param_key_set(&p, "order", 5u, 3.5), PARAM_KEY_ERANGE);
    CHECK_EQ_INT(param_key_set(&p, "order", 5u, 8.0), PARAM_KEY_ERANGE);
    CHECK_EQ_INT(param_key_set(&p, "structure", 9u, 1.0), PARAM_KEY_OK);
    CHECK_EQ_INT(p.form, MODEL_CL_STATIC);
    CHECK_EQ_INT(param_key_set(&p, "structure", 9u, 2.0), PARAM_KEY_ERANGE);
    CHECK_EQ_INT(param_key_set(&p, "T_s", 3u, 0.12), PARAM_KEY_OK);
    CHECK(p.T_s == 0.12);
    CHECK(!p.has_envelope);
    CHECK_EQ_INT(param_key_set(&p, "envelope_xvbl_max", 17u, 4.5), PARAM_KEY_OK);
    CHECK(p.envelope_l.max == 4.5f);
    CHECK(p.has_envelope);
    CHECK_EQ_INT(param_key_set(&p, "has_envelope", 12u, 0.0), PARAM_KEY_OK);
    CHECK(!p.has_envelope);
    CHECK_EQ_INT(param_key_set(&p, "effect.coulomb_Nm", 17u, 0.02), PARAM_KEY_OK);
    CHECK(p.effects.coulomb_Nm == 0.02f);
    CHECK_EQ_INT(param_key_set(&p, "u_inf_mps", 9u, 1e39), PARAM_KEY_ERANGE);
    CHECK_EQ_INT(param_key_set(&p, "e9", 2u, 1.0), PARAM_KEY_EUNKNOWN);
    CHECK_EQ_INT(param_key_set(&p, "e", 1u, 1.0), PARAM_KEY_EUNKNOWN);
    /* The key is compared over its length only: "e10" is not "e1". */
    CHECK_EQ_INT(param_key_set(&p, "e10", 3u, 1.0), PARAM_KEY_EUNKNOWN);
}

/* Every key of the parameter file, as a line through the parser and into
 * the staging set: the board can load whatever identify and trace write. */
static void test_every_parameter_key_through_the_parser(void)
{
    static const char *const other_keys[] = {"structure", "order", "T_s", "e0", "e8",
                                             "envelope_xvbr_min", "envelope_xvbl_max"};
    const size_t n_other = sizeof other_keys / sizeof other_keys[0];
    const char *keys[sizeof other_keys / sizeof other_keys[0] + PARAM_SCALAR_KEY_COUNT];
    for (size_t i = 0; i < n_other; ++i) {
        keys[i] = other_keys[i];
    }
    /* the rig constants and every row of model/effects.def */
    for (size_t i = 0; i < PARAM_SCALAR_KEY_COUNT; ++i) {
        keys[n_other + i] = param_scalar_keys[i].name;
    }
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; ++i) {
        char line[CMD_LINE_MAX];
        snprintf(line, sizeof line, "param %s 1", keys[i]);
        command c;
        if (!CHECK_EQ_INT(parse(line, &c), CMD_OK)) {
            fprintf(stderr, "  key %s\n", keys[i]);
            continue;
        }
        CHECK_EQ_INT(c.kind, CMD_PARAM);
        model_params p;
        model_preset("poly5_ic1", &p);
        CHECK_EQ_INT(param_key_set(&p, c.name, c.name_len, c.value), PARAM_KEY_OK);
    }
}

static void test_line_buffer(void)
{
    line_buffer lb;
    line_buffer_init(&lb);
    int status = 1;
    const char *text = "status\r\n";
    bool done = false;
    for (const char *s = text; *s != '\0'; ++s) {
        done = line_buffer_push(&lb, (uint8_t)*s, &status);
    }
    CHECK(done);
    CHECK_EQ_INT(status, CMD_OK);
    CHECK_EQ_INT(lb.len, 6);
    CHECK(memcmp(lb.buf, "status", 6) == 0);
    line_buffer_clear(&lb);
    /* Overlong: the whole line is refused, nothing beyond buf is written,
     * and the next line is read whole. */
    for (int i = 0; i < 500; ++i) {
        CHECK(!line_buffer_push(&lb, 'x', &status));
    }
    CHECK_EQ_INT(lb.len, CMD_LINE_MAX);
    CHECK(line_buffer_push(&lb, '\n', &status));
    CHECK_EQ_INT(status, CMD_ETOOLONG);
    line_buffer_clear(&lb);
    line_buffer_push(&lb, 's', &status);
    line_buffer_push(&lb, 0x01u, &status);
    CHECK(line_buffer_push(&lb, '\n', &status));
    CHECK_EQ_INT(status, CMD_EBADCHAR);
}

/* ---- through the app ---- */

static app a;

static void start(void)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    hal_fake_encoder_set_position(0);
    app_control_tick(&a);
}

/* Send bytes, give the main loop and the tick a few turns (the main loop
 * takes 64 bytes a turn), return the last reply ("" if none). */
static const char *say(const char *line)
{
    static char reply[TLM_REPLY_TEXT_MAX + 1];
    hal_fake_uart_tx_clear();
    hal_fake_uart_inject_str(line);
    for (int turn = 0; turn < 8; ++turn) {
        app_background(&a);
        app_control_tick(&a);
    }
    fw_last_reply(reply, sizeof reply);
    return reply;
}

static bool starts(const char *text, const char *prefix)
{
    const bool ok = strncmp(text, prefix, strlen(prefix)) == 0;
    if (!ok) {
        fprintf(stderr, "  reply '%s', expected '%s...'\n", text, prefix);
    }
    return ok;
}

static void test_app_replies_ok(void)
{
    start();
    CHECK(starts(say("mode hold 0.1\n"), "ok mode"));
    CHECK_EQ_INT(a.armed.mode, SERVO_HOLD);
    CHECK(starts(say("start\n"), "ok start"));
    CHECK_EQ_INT(a.servo.cmd.mode, SERVO_HOLD);
    CHECK(starts(say("status\n"), "ok status mode=hold armed=hold faults=0x00000000 shadow=0"));
    CHECK(starts(say("stop\n"), "ok stop"));
    CHECK_EQ_INT(a.servo.cmd.mode, SERVO_OFF);
    CHECK(starts(say("release\n"), "ok release"));
    CHECK(a.shadow.active);
    CHECK(starts(say("lookahead 0.08 4\n"), "ok lookahead"));
    CHECK_EQ_INT(a.pred.horizon_steps, 80);
    CHECK_EQ_INT(a.pred.stride, 4);
    CHECK(starts(say("decimate 10\n"), "ok decimate"));
    CHECK_EQ_INT(a.decimation, 10);
    CHECK(starts(say("preset poly5_ic2\n"), "ok preset"));
    CHECK(starts(say("param e0 0\n"), "ok param"));
    CHECK(starts(say("commit\n"), "ok commit"));
    CHECK_EQ_INT(a.active_slot, 1);
    CHECK(a.params[1].T_s == 0.12 && a.params[1].e[0] == 0.0f);
    CHECK(a.est.main.params == &a.params[1]);
    CHECK(starts(say("reset\n"), "ok reset"));
    const char *counters = say("counters\n");
    CHECK(starts(counters, "ok counters ticks="));
    CHECK(strstr(counters, " cmd_err=0 ") != NULL);
    CHECK(strstr(counters, " reply_drops=0") != NULL);
    CHECK_EQ_INT(hal_fake_critical_depth(), 0);
}

static void test_app_replies_err(void)
{
    start();
    CHECK(starts(say("fly\n"), "err -1 unknown"));
    CHECK(starts(say("stop 2\n"), "err -2 args"));
    CHECK(starts(say("mode step one 1\n"), "err -3 number"));
    CHECK(starts(say("mode step 9 1\n"), "err -4 range"));
    char longer[300];
    memset(longer, 'x', sizeof longer);
    longer[sizeof longer - 1u] = '\0';
    CHECK(strcmp(say(longer), "") == 0); /* no reply before the newline */
    CHECK(starts(say("\n"), "err -5 too-long"));
    CHECK(starts(say("sta\x01tus\n"), "err -6 bad-char"));
    CHECK(starts(say("\n"), "err -11 empty"));
    CHECK(starts(say("preset poly7\n"), "err -1 unknown"));
    CHECK(starts(say("param flux 1\n"), "err -9 key"));
    CHECK(starts(say("param order 12\n"), "err -4 range"));
    CHECK(starts(say("lookahead 0.0505\n"), "err -4 range")); /* not whole ticks */
    CHECK(starts(say("lookahead 0.052\n"), "err -4 range"));  /* not a multiple of 5 */
    CHECK(starts(say("lookahead 0.11 1\n"), "err -4 range")); /* not below T */
    CHECK(starts(say("lookahead 0.1 1\n"), "err -4 range"));  /* 100 RK4 steps: over budget */
    CHECK(starts(say("lookahead 0.3\n"), "err -4 range"));    /* beyond the ring */
    /* A set that fails validation is refused with the model's code and the
     * active set stays. */
    CHECK(starts(say("param T_s 0.1105\n"), "ok param"));
    CHECK(starts(say("commit\n"), "err -8 params: commit: model_params_validate -4"));
    CHECK(starts(say("param T_s 0.3\n"), "ok param"));
    CHECK(starts(say("commit\n"), "err -8 params: commit: model_params_validate -2"));
    CHECK(starts(say("param T_s 0.04\n"), "ok param"));
    CHECK(starts(say("commit\n"), "err -8 params: commit: T shorter than the look-ahead"));
    CHECK(starts(say("param T_s 0.11\n"), "ok param"));
    CHECK(starts(say("param I_w_kgm2 -1\n"), "ok param"));
    CHECK(starts(say("commit\n"), "err -8 params: commit: model_params_validate -8"));
    CHECK_EQ_INT(a.active_slot, 0);
    /* Busy: no new parameters while the servo runs. */
    CHECK(starts(say("preset poly5_ic1\n"), "ok preset"));
    CHECK(starts(say("mode step 1 5\n"), "ok mode"));
    CHECK(starts(say("start\n"), "ok start"));
    CHECK(starts(say("commit\n"), "err -7 busy"));
    CHECK(starts(say("stop\n"), "ok stop"));
    CHECK(starts(say("commit\n"), "ok commit"));
    CHECK(starts(say("counters\n"), "ok counters"));
    CHECK_EQ_INT(a.main_cmd_errors, 20);
    CHECK_EQ_INT(hal_fake_critical_depth(), 0);
}

/* Lines that arrive while a request is in flight wait for the tick. */
static void test_one_request_in_flight(void)
{
    start();
    hal_fake_uart_tx_clear();
    hal_fake_uart_inject_str("mode step 1 1\nstart\nstop\nstatus\n");
    app_background(&a);
    size_t replies = 0u;
    fw_decode_tx(NULL, 0u, &replies, NULL);
    CHECK_EQ_INT(replies, 2); /* mode, start; stop waits */
    app_control_tick(&a);
    CHECK_EQ_INT(a.servo.cmd.mode, SERVO_STEP);
    app_background(&a);
    app_control_tick(&a);
    CHECK_EQ_INT(a.servo.cmd.mode, SERVO_OFF);
    app_background(&a);
    fw_decode_tx(NULL, 0u, &replies, NULL);
    CHECK_EQ_INT(replies, 4);
}

/* The status floats in decimal read back to the same binary32 under the C
 * library's strtof (the truth here), over a spread of bit patterns; `bits`
 * gives the 0x form. */
static void test_status_floats_decimal(void)
{
    uint32_t bits = 0x00000001u;
    for (int k = 0; k < 20000; ++k) {
        bits = bits * 1664525u + 1013904223u;
        float f;
        memcpy(&f, &bits, sizeof f);
        if (f != f || f - f != 0.0f) {
            continue;
        }
        reply_status_values v = {.image_tag = "", .phi_bits = bits, .rate_bits = bits ^ 0x80000000u};
        text_out t;
        reply_text_status(&t, &v);
        CHECK(!t.truncated);
        char text[TEXT_OUT_MAX + 1];
        memcpy(text, t.buf, t.len);
        text[t.len] = '\0';
        const char *phi = strstr(text, " phi=");
        const char *rate = strstr(text, " rate=");
        CHECK(phi != NULL && rate != NULL);
        if (phi == NULL || rate == NULL) {
            return;
        }
        const float back = strtof(phi + 5, NULL);
        const float back_rate = strtof(rate + 6, NULL);
        uint32_t got, got_rate;
        memcpy(&got, &back, sizeof got);
        memcpy(&got_rate, &back_rate, sizeof got_rate);
        if (got != bits || got_rate != (bits ^ 0x80000000u)) {
            fprintf(stderr, "  0x%08x -> '%s'\n", (unsigned)bits, text);
            CHECK(false);
            return;
        }
    }
    start();
    CHECK(starts(say("status\n"), "ok status mode=off armed=off"));
    CHECK(strstr(say("status\n"), " phi=0.00000000e+00 rate=") != NULL);
    CHECK(strstr(say("status bits\n"), " phi=0x00000000 rate=0x") != NULL);
    CHECK(starts(say("status hex\n"), "err -2 args: command rejected | status hex"));
}

/* param echoes the value as the board holds it; an error echoes the line. */
static void test_replies_echo(void)
{
    start();
    CHECK(starts(say("param e1 -1.12\n"), "ok param e1 0xbf8f5c29"));
    CHECK(starts(say("param e1 0x3f800000\n"), "ok param e1 0x3f800000"));
    CHECK(starts(say("param flux 1\n"), "err -9 key: param: no such key | param flux 1"));
    CHECK(starts(say("mode step one 1\n"), "err -3 number: command rejected | mode step one 1"));
    CHECK(starts(say("param order 12\n"), "err -4 range: param: value out of range | param order 12"));
}

int main(void)
{
    RUN_TEST(test_every_command_parses);
    RUN_TEST(test_numbers);
    RUN_TEST(test_every_parse_error);
    RUN_TEST(test_param_keys);
    RUN_TEST(test_every_parameter_key_through_the_parser);
    RUN_TEST(test_line_buffer);
    RUN_TEST(test_app_replies_ok);
    RUN_TEST(test_status_floats_decimal);
    RUN_TEST(test_replies_echo);
    RUN_TEST(test_app_replies_err);
    RUN_TEST(test_one_request_in_flight);
    return harness_finish("test_fw_commands");
}
