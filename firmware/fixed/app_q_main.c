/*
 * The main-loop side of the FPU-less image (app_q.h): initialisation and
 * the commands. Floating point (software on the M3) is allowed here and
 * only here: parsing numbers, validating and converting a parameter set
 * once at load (model_q_consts_make), making the hold law's gains.
 *
 * Commands (fw_commands.h's syntax and replies): status, counters, reset,
 * release, preset NAME, param KEY VALUE, commit, save, mode off | mode hold
 * PHI_rad [W_radps], start, stop, decimate N. The M4F's open-loop profiles
 * and the look-ahead are refused with "err -1 unknown".
 */
#include <string.h>

#include "app_q.h"
#include "command_loop.h"
#include "command_staging.h"
#include "hal.h"
#include "q_to_f32.h"
#include "reply.h"
#include "telemetry.h"
#include "text_out.h"
#include "tick_watch.h"

#define TWO_PI 6.28318530717958647692
#define DEFAULT_LIMIT_RAD 1.4
#define DEFAULT_SYSCLK_HZ 120000000u

int app_q_config_default(app_q_config *c)
{
    c->control_hz = APP_Q_CONTROL_HZ;
    c->dt_s = 1.0 / (double)APP_Q_CONTROL_HZ;
    c->counts_per_rev = APP_DEFAULT_COUNTS_PER_REV;
    c->torque_limit_Nm = (double)APP_DEFAULT_TORQUE_LIMIT_NM;
    c->sysclk_hz = DEFAULT_SYSCLK_HZ;
    c->period_us = (uint16_t)(1000000u / APP_Q_CONTROL_HZ);
    const double counts_per_rad = (double)c->counts_per_rev / TWO_PI;
    c->limit_min_counts = -(int32_t)(DEFAULT_LIMIT_RAD * counts_per_rad);
    c->limit_max_counts = (int32_t)(DEFAULT_LIMIT_RAD * counts_per_rad);
    c->max_step_counts = encoder_max_step(APP_DEFAULT_MAX_RATE_RADPS, c->counts_per_rev, c->control_hz);
    release_config_default(&c->release, c->control_hz);
    const bool ok = model_q_scale_make(1.0 / counts_per_rad, 0, MODEL_Q_ANGLE_FRAC, &c->rad_per_count) &&
                    servo_q_duty_scale_make((double)APP_DEFAULT_FULL_SCALE_NM, &c->duty_per_Nm) == 0 &&
                    tracker_q_gains_make(c->dt_s, (double)APP_DEFAULT_RATE_BANDWIDTH_RADPS, &c->tracker) == 0;
    return ok ? 0 : MODEL_Q_ERANGE;
}

int app_q_init(app_q *a, const app_q_config *c)
{
    memset(a, 0, sizeof *a);
    a->cfg = *c;
    int err = model_preset(APP_DEFAULT_PRESET, &a->params[0]);
    if (err == 0) {
        param_store_boot(&a->store, &a->boot, a->cfg.dt_s, &a->params[0]);
        err = model_q_consts_make(&a->params[0], a->cfg.dt_s, &a->consts[0]);
    }
    a->params[1] = a->params[0];
    a->staging = a->params[0];
    a->consts[1] = a->consts[0];
    if (err != 0) {
        a->faults |= APP_FAULT_PARAMS;
    }
    encoder_init(&a->enc, a->cfg.max_step_counts);
    release_init_T(&a->release, &a->cfg.release);
    tracker_q_init_T(&a->track, &a->cfg.tracker);
    a->mode = SERVO_OFF;
    a->decimation = 1u;
    a->armed.mode = SERVO_OFF;
    line_buffer_init(&a->rx);
    tick_watch_init(&a->main_tick_watch);
    return err;
}

static void post(app_q *a, const app_q_request *r)
{
    mailbox_post(&a->mail, &a->request, r, sizeof *r);
}

/* The tick frames telemetry itself: reply_send's critical section keeps
 * frames whole. */
static void send(app_q *a, const text_out *t)
{
    if (!reply_send(&a->reply_seq, t, true)) {
        a->main_reply_drops++;
    }
}

static void reply(app_q *a, int code, const char *what, int32_t detail)
{
    text_out t;
    if (code == CMD_OK) {
        reply_text_ok(&t, what);
        a->main_cmd_ok++;
    } else {
        reply_text_error(&t, code, what, detail, &a->rx);
        a->main_cmd_errors++;
    }
    send(a, &t);
}

/* The tick-owned values main reports, copied in one critical section. */
typedef struct {
    app_q_counters counters;
    uint32_t faults;
    servo_mode mode;
    bool shadow_active;
    uint32_t slot;
    uint32_t decimation;
    q31_t phi_q28;
    q31_t rate_q24;
} snapshot;

static void snapshot_take(const app_q *a, snapshot *s)
{
    const uint32_t saved = hal_critical_enter_I();
    s->counters = a->counters;
    s->faults = a->faults;
    s->mode = a->mode;
    s->shadow_active = a->shadow_active;
    s->slot = a->active_slot;
    s->decimation = a->decimation;
    s->phi_q28 = a->track.phi_q28;
    s->rate_q24 = a->track.rate_q24;
    hal_critical_exit_I(saved);
}

static void reply_status(app_q *a, bool float_bits)
{
    snapshot s;
    snapshot_take(a, &s);
    /* Modes are off or hold here (execute refuses the others); no
     * look-ahead. */
    const reply_status_values v = {
        .image_tag = " fixed=q31",
        .mode = s.mode,
        .armed = a->armed.mode,
        .faults = s.faults,
        .shadow_active = s.shadow_active,
        .slot = s.slot,
        .control_hz = a->cfg.control_hz,
        .decimation = s.decimation,
        .phi_bits = q_to_f32_bits_I(s.phi_q28, MODEL_Q_ANGLE_FRAC),
        .rate_bits = q_to_f32_bits_I(s.rate_q24, MODEL_Q_RATE_FRAC),
        .float_bits = float_bits,
    };
    text_out t;
    reply_text_status(&t, &v);
    param_store_text_status(&t, &a->store, &a->boot);
    send(a, &t);
    a->main_cmd_ok++;
}

static void reply_counters(app_q *a)
{
    snapshot s;
    snapshot_take(a, &s);
    const app_q_counters *c = &s.counters;
    const reply_counter_values v = {
        .ticks = c->ticks, .sent = c->tlm_sent, .dropped = c->tlm_dropped,
        .enc_jumps = c->enc_jumps, .releases = c->releases,
        .shadow_faults = c->shadow_faults, .overruns = c->overruns,
        .cycles_max = c->cycles_max, .cmd_ok = a->main_cmd_ok,
        .cmd_errors = a->main_cmd_errors, .reply_drops = a->main_reply_drops,
    };
    text_out t;
    reply_text_counters(&t, &v);
    send(a, &t);
    a->main_cmd_ok++;
}

/* Validate and convert the staging set into the inactive slot. */
static void do_commit(app_q *a)
{
    snapshot s;
    snapshot_take(a, &s);
    if (s.mode != SERVO_OFF) {
        reply(a, CMD_EBUSY, "commit: servo running", 0);
        return;
    }
    const uint32_t slot = 1u - s.slot;
    const int err = model_q_consts_make(&a->staging, a->cfg.dt_s, &a->consts[slot]);
    if (err != MODEL_OK) {
        reply(a, CMD_EPARAMS, "commit: model_q_consts_make", err);
        return;
    }
    a->params[slot] = a->staging;
    const app_q_request r = {.kind = APP_Q_REQ_PARAMS, .slot = slot};
    post(a, &r);
    reply(a, CMD_OK, "commit", 0);
}

/* The active set into flash, with the servo off: the erase freezes the
 * board (docs/firmware.md, "Parameters in flash"); the tick resynchronises
 * after it. */
static void do_save(app_q *a)
{
    snapshot s;
    snapshot_take(a, &s);
    if (s.mode != SERVO_OFF) {
        reply(a, CMD_EBUSY, "save: servo running, stop first", 0);
        return;
    }
    const int err = param_store_save(&a->store, &a->params[s.slot], a->cfg.dt_s);
    const app_q_request r = {.kind = APP_Q_REQ_RESYNC};
    post(a, &r);
    text_out t;
    param_store_text_save(&t, &a->store, err);
    if (err != PARAM_STORE_OK) {
        reply_text_refused(&t, &a->rx);
    }
    send(a, &t);
    if (err == PARAM_STORE_OK) {
        a->main_cmd_ok++;
    } else {
        a->main_cmd_errors++;
    }
}

static void do_start(app_q *a)
{
    snapshot s;
    snapshot_take(a, &s);
    if (s.faults != 0u) {
        reply(a, CMD_EFAULT, "start: fault latched, reset first", 0);
        return;
    }
    app_q_request r = {.kind = APP_Q_REQ_SERVO, .mode = a->armed.mode};
    if (r.mode == SERVO_HOLD) {
        if (servo_q_hold_make((double)a->armed.setpoint_rad, (double)a->armed.bandwidth_radps,
                              &a->params[s.slot], a->cfg.dt_s, a->cfg.torque_limit_Nm,
                              &r.hold) != 0) {
            reply(a, CMD_ERANGE, "start: hold gains outside their Q formats", 0);
            return;
        }
    }
    post(a, &r);
    reply(a, CMD_OK, "start", 0);
}

static void execute(app_q *a, const command *c)
{
    switch (c->kind) {
    case CMD_MODE:
        if (c->servo.mode != SERVO_OFF && c->servo.mode != SERVO_HOLD) {
            reply(a, CMD_EUNKNOWN, "mode: only off and hold on this image", 0);
            return;
        }
        a->armed = c->servo;
        reply(a, CMD_OK, "mode", 0);
        return;
    case CMD_START:
        do_start(a);
        return;
    case CMD_STOP: {
        const app_q_request r = {.kind = APP_Q_REQ_SERVO, .mode = SERVO_OFF};
        post(a, &r);
        reply(a, CMD_OK, "stop", 0);
        return;
    }
    case CMD_RELEASE: {
        const app_q_request r = {.kind = APP_Q_REQ_RELEASE};
        post(a, &r);
        reply(a, CMD_OK, "release", 0);
        return;
    }
    case CMD_RESET: {
        const app_q_request r = {.kind = APP_Q_REQ_RESET};
        post(a, &r);
        reply(a, CMD_OK, "reset", 0);
        return;
    }
    case CMD_PRESET:
    case CMD_PARAM: {
        const char *what;
        const int err = command_staging_apply(&a->staging, c, &what);
        if (err == CMD_OK && c->kind == CMD_PARAM) {
            text_out t;
            reply_text_param(&t, c->name, (float)c->value);
            send(a, &t);
            a->main_cmd_ok++;
        } else {
            reply(a, err, what, 0);
        }
        return;
    }
    case CMD_COMMIT:
        do_commit(a);
        return;
    case CMD_DECIMATE: {
        const app_q_request r = {.kind = APP_Q_REQ_DECIMATE, .decimation = c->count};
        post(a, &r);
        reply(a, CMD_OK, "decimate", 0);
        return;
    }
    case CMD_STATUS:
        reply_status(a, c->count != 0u);
        return;
    case CMD_COUNTERS:
        reply_counters(a);
        return;
    case CMD_SAVE:
        do_save(a);
        return;
    case CMD_LOOKAHEAD:
    default:
        reply(a, CMD_EUNKNOWN, "no look-ahead on this image", 0);
        return;
    }
}

void app_q_background(app_q *a)
{
    tick_watch_update(&a->main_tick_watch, a->tick);
    const float rad_per_count = 6.28318531f / (float)a->cfg.counts_per_rev;
    const command_limits lim = {.torque_limit_Nm = (float)a->cfg.torque_limit_Nm,
                                .control_hz = (float)a->cfg.control_hz,
                                .phi_min_rad = (float)a->cfg.limit_min_counts * rad_per_count,
                                .phi_max_rad = (float)a->cfg.limit_max_counts * rad_per_count};
    uint32_t bytes_left = COMMAND_LOOP_BYTES;
    for (;;) {
        command c;
        int err;
        const char *why;
        const command_input_result got =
            command_loop_next(&a->rx, &a->mail, &lim, &bytes_left, &c, &err, &why);
        if (got == COMMAND_INPUT_READY) {
            execute(a, &c);
        } else if (got == COMMAND_INPUT_REJECTED) {
            reply(a, err, why, 0);
        } else {
            return;
        }
    }
}

bool app_q_healthy(const app_q *a)
{
    return tick_watch_on_time(&a->main_tick_watch, a->cfg.sysclk_hz, a->cfg.control_hz);
}
