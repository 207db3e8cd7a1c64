/*
 * The control application: the tick (estimate, prediction, servo,
 * telemetry) and the main-loop side (commands, replies, health).
 */
#include "app.h"

#include <string.h>

#include "command_loop.h"
#include "command_staging.h"
#include "hal.h"
#include "lookahead.h"
#include "param_block.h"
#include "param_store_text.h"
#include "reply.h"
#include "rmath.h"
#include "telemetry.h"
#include "text_out.h"
#include "tick_watch.h"

#define TWO_PI_F 6.28318530717958647692f
#define DEFAULT_HORIZON_S 0.05
#define DEFAULT_STRIDE 5u
/* RK4 steps one look-ahead may take in a tick: about 1.1k instructions each
 * (make bench), so 20 keep it near 13 % of a 1 kHz period at 168 MHz. */
#define LOOKAHEAD_MAX_RK4_STEPS 20u
#define DEFAULT_SYSCLK_HZ 168000000u

/* ---- tick side: everything here runs in the control tick (T) ---------- */

/* (Re)start everything that depends on the active parameter set: the
 * estimate from rest, the release detector, an empty look-ahead ring, servo
 * off (the shadow, main's, stops at the record that says so). Context:
 * tick, or main before the tick runs. */
static void restart_estimate(app *a, uint32_t horizon_steps, uint32_t stride)
{
    const uint32_t slot = a->active_slot;
    servo_stop_T(&a->servo);
    release_init_T(&a->release, &a->cfg.release);
    predictor_init(&a->pred, horizon_steps, stride);
    /* Validated by main when the set came (prepare_slot): the tick only
     * starts from the constants, no double-precision check here. */
    a->model_ready = a->prepared_status[slot] == MODEL_OK;
    if (a->model_ready) {
        estimator_start_T(&a->est, &a->params[slot], &a->prepared[slot],
                          a->cfg.rate_bandwidth_radps);
    }
    if (!a->model_ready ||
        model_lookahead_check(&a->est.main, horizon_steps, stride) != MODEL_LOOKAHEAD_OK) {
        a->faults |= APP_FAULT_PARAMS;
    }
}

/* Take main's request, if one is new. Returns TICK_EVENT_RESTART when the
 * estimate restarted, TICK_EVENT_RELEASE for a commanded release (applied
 * after this tick's measurement), else 0. Context: tick. */
static uint32_t take_request(app *a)
{
    uint32_t seq;
    if (!mailbox_take(&a->mail, &seq)) {
        return 0u;
    }
    const app_request *r = &a->request;
    uint32_t events = 0u;
    switch (r->kind) {
    case APP_REQ_SERVO:
        if (r->servo.mode == SERVO_OFF || a->faults != 0u) {
            servo_stop_T(&a->servo);
        } else {
            servo_start_T(&a->servo, &r->servo);
        }
        break;
    case APP_REQ_RELEASE:
        events = TICK_EVENT_RELEASE;
        break;
    case APP_REQ_RESET: {
        encoder_restart_T(&a->enc);
        a->faults = 0u;
        safety_clear_T(&a->safety);
        restart_estimate(a, a->pred.horizon_steps, a->pred.stride);
        events = TICK_EVENT_RESTART;
        break;
    }
    case APP_REQ_PARAMS:
        a->active_slot = r->slot;
        a->faults &= ~APP_FAULT_PARAMS;
        restart_estimate(a, a->pred.horizon_steps, a->pred.stride);
        events = TICK_EVENT_RESTART;
        break;
    case APP_REQ_LOOKAHEAD:
        a->pred.stride = r->stride;
        predictor_flush_T(&a->pred, r->horizon_steps);
        break;
    case APP_REQ_DECIMATE:
        a->decimation = r->decimation;
        break;
    case APP_REQ_RESYNC:
        /* Ticks went missing while the wing may have moved: the last
         * reading is no reference for the next, nor the estimate. */
        encoder_restart_T(&a->enc);
        restart_estimate(a, a->pred.horizon_steps, a->pred.stride);
        events = TICK_EVENT_RESTART;
        break;
    default:
        break;
    }
    mailbox_ack(&a->mail, seq);
    return events;
}

static bool state_finite(const model_state *s)
{
    return rm_isfinite(s->x.x1) && rm_isfinite(s->x.x2) && rm_isfinite(s->x.phi) &&
           rm_isfinite(s->x.phidot) && (s->out.flags & MODEL_FLAG_NONFINITE) == 0u;
}

/* What the tick hands to main besides its record's measured fields. */
typedef struct {
    float torque_Nm;   /* to apply over the coming period */
    uint32_t flags;    /* TLM_FLAG_*, the shadow's still to come */
    uint32_t events;   /* TICK_EVENT_RELEASE, _RESTART */
    float phi0_rad;    /* release: the rest angle */
    uint32_t ticks_out;
} tick_outcome;

/* Queue this tick's record for main (tick_ring.h): every tick, since the
 * shadow steps on each; main frames those the decimation keeps. A full
 * ring loses the record: a frame to send is counted dropped and flagged in
 * the next one queued, and the next record says a gap came before it. */
static void queue_record(app *a, int32_t position, float phi_meas, const prediction *pr,
                         const tick_outcome *o)
{
    const bool send = a->tick % a->decimation == 0u;
    const uint32_t seq = a->tlm_seq;
    if (send) {
        a->tlm_seq = seq + 1u;
    }
    tick_record *r = tick_ring_claim_T(&a->ring);
    if (r == NULL) {
        tick_loss_note_T(&a->loss,
                         a->torque_prev_Nm != 0.0f ||
                             (o->events & (TICK_EVENT_RELEASE | TICK_EVENT_RESTART)) != 0u,
                         send);
        if (send) {
            a->counters.tlm_dropped++;
        }
        return;
    }
    uint32_t flags = o->flags;
    uint32_t events = o->events | (send ? TICK_EVENT_SEND : 0u);
    const uint32_t lost = tick_loss_report_T(&a->loss, send, &flags, &events);
    const model_state *est = &a->est.main;
    tlm_record *t = &r->tlm;
    t->servo_mode = (uint8_t)a->servo.cmd.mode;
    t->period_us = a->period_us;
    t->seq = seq;
    t->tick = a->tick;
    t->enc_position = position;
    t->phi_meas = phi_meas;
    t->rate = est->x.phidot;
    t->x1 = est->x.x1;
    t->x2 = est->x.x2;
    t->lookahead = pr->lookahead;
    t->lookahead_err = pr->lookahead_err;
    t->torque_Nm = o->torque_Nm;
    t->flags = flags;
    r->u_prev_Nm = a->torque_prev_Nm;
    r->phi0_rad = o->phi0_rad;
    r->ticks_out = o->ticks_out;
    r->params_slot = a->active_slot;
    r->lost_ticks = lost;
    r->events = events;
    tick_ring_publish_T(&a->ring);
}

void app_control_tick(app *a)
{
    const uint32_t start_cycles = hal_cycles_I();
    const uint32_t requested = take_request(a);
    const bool release_commanded = (requested & TICK_EVENT_RELEASE) != 0u;
    tick_outcome o = {.events = requested & TICK_EVENT_RESTART};

    const bool accepted = encoder_update_T(&a->enc, hal_encoder_count_I());
    if (a->enc.fault) {
        a->faults |= APP_FAULT_ENCODER;
    }
    const int32_t position = a->enc.position;
    const float phi_meas = (float)position * a->rad_per_count;

    int32_t rest_position = position;
    /* With the servo on, the wing is not held but driven: no release to
     * detect, and the model (with the servo torque) applies. The detector
     * follows the wing all the same, so that it holds no stale rest when a
     * profile ends with the wing somewhere else. */
    const bool servo_off = a->servo.cmd.mode == SERVO_OFF;
    const bool moved_from_rest =
        accepted && release_update_T(&a->release, position, &rest_position, &o.ticks_out);
    const bool detected = moved_from_rest && servo_off;
    const bool held = servo_off && release_at_rest_I(&a->release);
    estimator_update_T(&a->est, accepted, phi_meas, a->torque_prev_Nm, !held);

    if ((detected || release_commanded) && a->model_ready) {
        o.phi0_rad = detected ? (float)rest_position * a->rad_per_count : phi_meas;
        if (detected) {
            estimator_release_T(&a->est, o.phi0_rad, phi_meas, a->torque_prev_Nm);
        }
        a->counters.releases++;
        o.flags |= TLM_FLAG_RELEASE;
        o.events |= TICK_EVENT_RELEASE;
    }
    const model_state *est = &a->est.main;
    if (!state_finite(est)) {
        a->faults |= APP_FAULT_ESTIMATE;
    }

    const bool running = a->servo.cmd.mode != SERVO_OFF;
    const bool outside_envelope =
        (est->out.flags & (MODEL_FLAG_ENVELOPE_R | MODEL_FLAG_ENVELOPE_L)) != 0u;
    /* The shadow runs in main, a record behind: its rate at the last tick
     * main completed (0 while idle), one word read once. */
    const float shadow_rate = a->main_shadow_rate_radps;
    const safety_inputs checks = {
        .position = position,
        .phi_rad = phi_meas,
        .predicted_rate_radps = shadow_rate,
        .outside_envelope = outside_envelope,
        .has_envelope = a->params[a->active_slot].has_envelope,
        .running = running,
    };
    a->faults |= safety_check_T(&a->safety, &checks) << APP_FAULT_SAFETY_SHIFT;

    float torque = 0.0f;
    if (a->faults == 0u && running) {
        torque = servo_torque_T(&a->servo, est);
    }
    /* The guard has the last word: a latch, a saturation, the slew. A
     * profile that ended this tick is off now, not ramped down. */
    torque = safety_torque_T(&a->safety, torque,
                             a->servo.cmd.mode != SERVO_OFF && a->faults == 0u);
    a->faults |= a->safety.faults << APP_FAULT_SAFETY_SHIFT;
    if (a->faults != 0u) {
        servo_stop_T(&a->servo);
        torque = 0.0f;
    }

    prediction pr;
    predictor_update_T(&a->pred, est, a->tick, accepted, phi_meas, torque, &pr);
    if (pr.lookahead_matured) {
        a->counters.lookahead_matured++;
    }

    if (a->servo.cmd.mode == SERVO_OFF) {
        hal_servo_off_I();
    } else {
        hal_servo_set_I(servo_duty(&a->servo, torque));
    }

    o.torque_Nm = torque;
    o.flags |= pr.lookahead_matured ? TLM_FLAG_LOOKAHEAD_ERR : 0u;
    o.flags |= accepted ? 0u : TLM_FLAG_ENCODER_JUMP;
    o.flags |= a->servo.saturated && a->servo.cmd.mode != SERVO_OFF ? TLM_FLAG_SATURATED : 0u;
    o.flags |= outside_envelope ? TLM_FLAG_ENVELOPE : 0u;
    o.flags |= a->faults != 0u ? TLM_FLAG_FAULT : 0u;
    o.events |= accepted ? TICK_EVENT_MEASURED : 0u;
    queue_record(a, position, phi_meas, &pr, &o);

    a->torque_prev_Nm = torque;
    a->counters.enc_jumps = a->enc.jumps;
    a->tick++;
    a->counters.ticks = a->tick;
    tick_watch_cost_T(start_cycles, a->cfg.sysclk_hz / a->cfg.control_hz,
                      &a->counters.cycles_max, &a->counters.overruns);
}

/* ---- main side: everything here runs in the main loop ------------------ */

/* params[0] into both slots, active, prepared (validated) here in main,
 * and the staging set. Context: main, the tick not running or not yet
 * told of a new slot. */
static void use_in_both_slots(app *a)
{
    a->prepared_status[0] = estimator_prepare(&a->prepared[0], &a->params[0], a->cfg.dt_s);
    a->params[1] = a->params[0];
    a->prepared[1] = a->prepared[0];
    a->prepared_status[1] = a->prepared_status[0];
    a->staging = a->params[0];
    a->active_slot = 0u;
}

app_config app_config_default(void)
{
    app_config c = {
        .control_hz = APP_CONTROL_HZ,
        .dt_s = 1.0 / (double)APP_CONTROL_HZ,
        .counts_per_rev = APP_DEFAULT_COUNTS_PER_REV,
        .max_rate_radps = APP_DEFAULT_MAX_RATE_RADPS,
        .rate_bandwidth_radps = APP_DEFAULT_RATE_BANDWIDTH_RADPS,
        .torque_limit_Nm = APP_DEFAULT_TORQUE_LIMIT_NM,
        .full_scale_Nm = APP_DEFAULT_FULL_SCALE_NM,
        .sysclk_hz = DEFAULT_SYSCLK_HZ,
    };
    release_config_default(&c.release, c.control_hz);
    return c;
}

void app_init(app *a, const app_config *c)
{
    memset(a, 0, sizeof *a);
    a->reset = hal_reset_cause();
    a->cfg = *c;

    /* The newest set saved in flash, else the preset. */
    (void)model_preset(APP_DEFAULT_PRESET, &a->params[0]);
    param_store_boot(&a->store, &a->boot, c->dt_s, &a->params[0]);
    use_in_both_slots(a);
    a->rad_per_count = TWO_PI_F / (float)c->counts_per_rev;
    encoder_init(&a->enc, encoder_max_step(c->max_rate_radps, c->counts_per_rev, c->control_hz));
    servo_init(&a->servo, (float)c->dt_s, c->torque_limit_Nm, c->full_scale_Nm);
    safety_config guard;
    safety_config_default(&guard);
    guard.torque_limit_Nm = c->torque_limit_Nm;
    safety_init(&a->safety, &guard, (float)c->dt_s, 1.0f / a->rad_per_count);
    const uint32_t horizon = (uint32_t)(DEFAULT_HORIZON_S * (double)c->control_hz + 0.5);
    restart_estimate(a, horizon, DEFAULT_STRIDE);
    shadow_init(&a->shadow);
    tick_ring_init(&a->ring);
    const uint32_t period_us = 1000000u / c->control_hz;
    a->period_us = (uint16_t)(period_us > 65535u ? 65535u : period_us);
    a->decimation = 1u;
    a->armed.mode = SERVO_OFF;
    line_buffer_init(&a->rx);
    tick_watch_init(&a->main_tick_watch);
}

int app_load_param_block(app *a, const uint8_t *block, size_t len)
{
    int model_error = MODEL_OK;
    const int status = param_block_decode(block, len, a->cfg.dt_s, &a->params[0], &model_error);
    a->param_block_status = status;
    if (status != PARAM_BLOCK_OK) {
        a->faults |= APP_FAULT_PARAMS;
        return status;
    }
    use_in_both_slots(a);
    restart_estimate(a, a->pred.horizon_steps, a->pred.stride);
    shadow_init(&a->shadow);
    return status;
}

void app_snapshot_take(const app *a, app_snapshot *s)
{
    const uint32_t saved = hal_critical_enter_I();
    s->counters = a->counters;
    s->faults = a->faults;
    s->mode = a->servo.cmd.mode;
    s->active_slot = a->active_slot;
    s->horizon_steps = a->pred.horizon_steps;
    s->stride = a->pred.stride;
    s->decimation = a->decimation;
    s->phi_rad = a->est.main.x.phi;
    s->rate_radps = a->est.main.x.phidot;
    hal_critical_exit_I(saved);
}

static void post(app *a, const app_request *r)
{
    mailbox_post(&a->mail, &a->request, r, sizeof *r);
}

/* Main is the UART's only writer (telemetry frames and replies), so
 * frames never interleave; a frame that does not fit is cut short, and the
 * next frame's leading zero closes it. */
static bool uart_send(const uint8_t *wire, size_t n)
{
    return hal_uart_write_I(wire, n) == n;
}

static void send_reply(app *a, const text_out *t)
{
    if (!reply_send(&a->reply_seq, t, false)) {
        a->main_reply_drops++;
    }
}

static void send_record(app *a, tlm_record *t)
{
    if (a->main_uart_drop_pending) {
        t->flags |= TLM_FLAG_TLM_DROPPED;
    }
    uint8_t wire[TLM_WIRE_MAX];
    const size_t n = tlm_encode_record_I(t, wire);
    if (uart_send(wire, n)) {
        a->main_tlm_sent++;
        a->main_uart_drop_pending = false;
    } else {
        a->main_tlm_uart_drops++;
        a->main_uart_drop_pending = true;
    }
}

/* One tick's record, in tick order: the shadow follows it (stops at a
 * restart or a gap, starts at a release, else steps with the torque the
 * tick applied), fills its fields in, and the record is framed when the
 * tick chose to send it. */
static void complete_record(app *a, tick_record *r)
{
    tlm_record *t = &r->tlm;
    if ((r->events & TICK_EVENT_RESTART) != 0u) {
        shadow_init(&a->shadow);
    } else if ((r->events & TICK_EVENT_GAP) != 0u) {
        /* Lost ticks of a free roll need only their count: the shadow (and
         * with it the stuck-encoder check) goes on. Otherwise their torque,
         * or a release, are unknown. */
        if ((r->events & TICK_EVENT_GAP_FREE) == 0u ||
            shadow_skip(&a->shadow, r->lost_ticks) != 0) {
            shadow_stop(&a->shadow);
        }
    }
    const bool shadow_was_ok = !a->shadow.fault;
    if ((r->events & TICK_EVENT_RELEASE) != 0u &&
        shadow_start(&a->shadow, &a->params[r->params_slot], a->cfg.dt_s, r->phi0_rad, t->phi_meas,
                     r->ticks_out, r->u_prev_Nm) != MODEL_OK) {
        /* Cannot happen: the tick releases only on a set estimator_init took. */
        a->shadow.fault = true;
    }
    shadow_update(&a->shadow, (r->events & TICK_EVENT_MEASURED) != 0u, t->phi_meas, r->u_prev_Nm,
                  t);
    if (shadow_was_ok && a->shadow.fault) {
        a->main_shadow_faults++;
    }
    t->flags |= a->shadow.active ? TLM_FLAG_SHADOW_ACTIVE : 0u;
    t->flags |= a->shadow.fault ? TLM_FLAG_SHADOW_FAULT : 0u;
    a->main_shadow_rate_radps = a->shadow.active ? a->shadow.model.x.phidot : 0.0f;
    if ((r->events & TICK_EVENT_SEND) != 0u) {
        send_record(a, t);
    }
}

/* The records the tick has queued, oldest first; at most a ring's worth
 * per call, so that a tick rate main cannot follow still returns. */
static void drain_records(app *a)
{
    for (uint32_t i = 0u; i < TICK_RING_SIZE; ++i) {
        tick_record *r = tick_ring_oldest(&a->ring);
        if (r == NULL) {
            return;
        }
        complete_record(a, r);
        tick_ring_release(&a->ring);
    }
}

static void reply_error_detail(app *a, int code, const char *what, int32_t detail)
{
    text_out t;
    reply_text_error(&t, code, what, detail, &a->rx);
    send_reply(a, &t);
    a->main_cmd_errors++;
}

static void reply_error(app *a, int code, const char *what)
{
    reply_error_detail(a, code, what, 0);
}

static void reply_ok(app *a, const char *what)
{
    text_out t;
    reply_text_ok(&t, what);
    send_reply(a, &t);
    a->main_cmd_ok++;
}

static void reply_status(app *a, bool float_bits)
{
    app_snapshot s;
    app_snapshot_take(a, &s);
    reply_status_values v = {
        .image_tag = "",
        .mode = s.mode,
        .armed = a->armed.mode,
        .faults = s.faults,
        .block_error = a->param_block_status != PARAM_BLOCK_OK
                           ? param_block_error_name(a->param_block_status)
                           : NULL,
        .shadow_active = a->shadow.active,
        .slot = s.active_slot,
        .control_hz = a->cfg.control_hz,
        .has_lookahead = true,
        .horizon_steps = s.horizon_steps,
        .stride = s.stride,
        .decimation = s.decimation,
        .float_bits = float_bits,
        .has_reset = true,
        .reset_flags = a->reset.flags,
    };
    memcpy(&v.phi_bits, &s.phi_rad, sizeof v.phi_bits);
    memcpy(&v.rate_bits, &s.rate_radps, sizeof v.rate_bits);
    text_out t;
    reply_text_status(&t, &v);
    param_store_text_status(&t, &a->store, &a->boot);
    send_reply(a, &t);
    a->main_cmd_ok++;
}

static void reply_counters(app *a)
{
    app_snapshot s;
    app_snapshot_take(a, &s);
    const app_counters *c = &s.counters;
    /* Frames lost to the ring (the tick) or to the UART (main) alike. */
    const reply_counter_values v = {
        .ticks = c->ticks, .sent = a->main_tlm_sent,
        .dropped = c->tlm_dropped + a->main_tlm_uart_drops,
        .enc_jumps = c->enc_jumps, .releases = c->releases,
        .has_lookahead = true, .lookahead_matured = c->lookahead_matured,
        .shadow_faults = a->main_shadow_faults, .overruns = c->overruns,
        .cycles_max = c->cycles_max, .cmd_ok = a->main_cmd_ok,
        .cmd_errors = a->main_cmd_errors, .reply_drops = a->main_reply_drops,
        .has_reset = true, .restarts = a->reset.restarts,
    };
    text_out t;
    reply_text_counters(&t, &v);
    send_reply(a, &t);
    a->main_cmd_ok++;
}

static void do_commit(app *a)
{
    app_snapshot s;
    app_snapshot_take(a, &s);
    if (s.mode != SERVO_OFF) {
        reply_error(a, CMD_EBUSY, "commit: servo running");
        return;
    }
    model_consts k;
    const int err = estimator_prepare(&k, &a->staging, a->cfg.dt_s);
    if (err != MODEL_OK) {
        reply_error_detail(a, CMD_EPARAMS, "commit: model_params_validate", err);
        return;
    }
    const double steps = a->staging.T_s / a->cfg.dt_s;
    if ((double)(s.horizon_steps + 1u) > steps + 0.5) {
        reply_error(a, CMD_EPARAMS, "commit: T shorter than the look-ahead horizon");
        return;
    }
    const uint32_t slot = 1u - s.active_slot;
    a->params[slot] = a->staging;
    a->prepared[slot] = k;
    a->prepared_status[slot] = MODEL_OK;
    const app_request r = {.kind = APP_REQ_PARAMS, .slot = slot};
    post(a, &r);
    reply_ok(a, "commit");
}

/* The active set into flash. Never from the tick: the erase freezes the
 * board (docs/firmware.md, "Parameters in flash"), so only with the servo
 * off, and the tick resynchronises after it. */
static void do_save(app *a)
{
    app_snapshot s;
    app_snapshot_take(a, &s);
    if (s.mode != SERVO_OFF) {
        reply_error(a, CMD_EBUSY, "save: servo running, stop first");
        return;
    }
    const int err = param_store_save(&a->store, &a->params[s.active_slot], a->cfg.dt_s);
    const app_request r = {.kind = APP_REQ_RESYNC};
    post(a, &r);
    text_out t;
    param_store_text_save(&t, &a->store, err);
    if (err != PARAM_STORE_OK) {
        reply_text_refused(&t, &a->rx);
    }
    send_reply(a, &t);
    if (err == PARAM_STORE_OK) {
        a->main_cmd_ok++;
    } else {
        a->main_cmd_errors++;
    }
}

static void do_lookahead(app *a, const command *c)
{
    app_snapshot s;
    app_snapshot_take(a, &s);
    const double exact = c->value * (double)a->cfg.control_hz;
    const uint32_t steps = (uint32_t)(exact + 0.5);
    const uint32_t stride = c->count != 0u ? c->count : s.stride;
    const model_params *p = &a->params[s.active_slot];
    /* the delayed rate must have happened: H + dt <= the whole ticks of T */
    uint32_t delay_steps;
    double delay_fraction;
    model_delay_split(p->T_s, a->cfg.dt_s, &delay_steps, &delay_fraction);
    const double off = exact - (double)steps;
    if (off > 1e-6 || off < -1e-6 || steps == 0u || steps >= PREDICTOR_RING ||
        steps % stride != 0u || steps + 1u > delay_steps ||
        steps / stride > LOOKAHEAD_MAX_RK4_STEPS) {
        reply_error(a, CMD_ERANGE,
                    "lookahead: H must be whole ticks, a multiple of the stride, below T, "
                    "at most 20 strides");
        return;
    }
    const app_request r = {.kind = APP_REQ_LOOKAHEAD, .horizon_steps = steps, .stride = stride};
    post(a, &r);
    reply_ok(a, "lookahead");
}

static void execute(app *a, const command *c)
{
    switch (c->kind) {
    case CMD_MODE:
        a->armed = c->servo;
        reply_ok(a, "mode");
        return;
    case CMD_START: {
        app_snapshot s;
        app_snapshot_take(a, &s);
        if (s.faults != 0u) {
            reply_error(a, CMD_EFAULT, "start: fault latched, reset first");
            return;
        }
        const app_request r = {.kind = APP_REQ_SERVO, .servo = a->armed};
        post(a, &r);
        reply_ok(a, "start");
        return;
    }
    case CMD_STOP: {
        const app_request r = {.kind = APP_REQ_SERVO, .servo = {.mode = SERVO_OFF}};
        post(a, &r);
        reply_ok(a, "stop");
        return;
    }
    case CMD_RELEASE: {
        const app_request r = {.kind = APP_REQ_RELEASE};
        post(a, &r);
        reply_ok(a, "release");
        return;
    }
    case CMD_RESET: {
        const app_request r = {.kind = APP_REQ_RESET};
        post(a, &r);
        reply_ok(a, "reset");
        return;
    }
    case CMD_PRESET:
    case CMD_PARAM: {
        const char *what;
        const int err = command_staging_apply(&a->staging, c, &what);
        if (err == CMD_OK && c->kind == CMD_PARAM) {
            text_out t;
            reply_text_param(&t, c->name, (float)c->value);
            send_reply(a, &t);
            a->main_cmd_ok++;
        } else if (err == CMD_OK) {
            reply_ok(a, what);
        } else {
            reply_error(a, err, what);
        }
        return;
    }
    case CMD_COMMIT:
        do_commit(a);
        return;
    case CMD_LOOKAHEAD:
        do_lookahead(a, c);
        return;
    case CMD_SAVE:
        do_save(a);
        return;
    case CMD_DECIMATE: {
        const app_request r = {.kind = APP_REQ_DECIMATE, .decimation = c->count};
        post(a, &r);
        reply_ok(a, "decimate");
        return;
    }
    case CMD_STATUS:
        reply_status(a, c->count != 0u);
        return;
    case CMD_COUNTERS:
    default:
        reply_counters(a);
        return;
    }
}

void app_background(app *a)
{
    tick_watch_update(&a->main_tick_watch, a->tick);
    drain_records(a);
    const command_limits lim = {.torque_limit_Nm = a->cfg.torque_limit_Nm,
                                .control_hz = (float)a->cfg.control_hz,
                                .phi_min_rad = a->safety.cfg.phi_min_rad,
                                .phi_max_rad = a->safety.cfg.phi_max_rad};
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
            reply_error(a, err, why);
        } else {
            return;
        }
    }
}

bool app_healthy(const app *a)
{
    return tick_watch_on_time(&a->main_tick_watch, a->cfg.sysclk_hz, a->cfg.control_hz);
}
