/*
 * The control tick of the FPU-less image (app_q.h): integer arithmetic
 * only. Everything here runs in the control-timer interrupt.
 */
#include "app_q.h"

#include "fixed/qmath.h"
#include "hal.h"
#include "q_to_f32.h"
#include "telemetry.h"
#include "tick_watch.h"

static q31_t counts_to_q28(const app_q *a, int32_t counts)
{
    return q_scale_apply(counts, a->cfg.rad_per_count);
}

/* A set that would not convert leaves its slot's constants unusable: no
 * estimate runs on them. */
static bool model_ready(const app_q *a)
{
    return (a->faults & APP_FAULT_PARAMS) == 0u;
}

/* Servo off, the detector restarted, the estimate from rest on the active
 * set (main's shadow stops at the record that says so). */
static void restart_estimate(app_q *a)
{
    servo_q_stop_T(&a->servo);
    release_init_T(&a->release, &a->cfg.release);
    if (model_ready(a)) {
        estimator_q_start_T(&a->est, &a->consts[a->active_slot], &a->cfg.tracker,
                            a->cfg.control_hz);
    }
    /* main checked the set against the horizon (commit): never taken */
    if (!predictor_q_fits(a->horizon_steps, a->stride, a->consts[a->active_slot].delay_steps)) {
        a->faults |= APP_FAULT_PARAMS;
    }
}

/* Take main's request, if one is new. Returns TICK_EVENT_RESTART when the
 * estimate restarted, TICK_EVENT_RELEASE for a commanded release, else 0. */
static uint32_t take_request(app_q *a)
{
    uint32_t seq;
    if (!mailbox_take(&a->mail, &seq)) {
        return 0u;
    }
    const app_q_request *r = &a->request;
    uint32_t events = 0u;
    switch (r->kind) {
    case APP_Q_REQ_SERVO:
        if (r->servo.mode == SERVO_OFF || a->faults != 0u) {
            servo_q_stop_T(&a->servo);
        } else {
            servo_q_start_T(&a->servo, &r->servo);
        }
        break;
    case APP_Q_REQ_RELEASE:
        events = TICK_EVENT_RELEASE;
        break;
    case APP_Q_REQ_RESET:
        encoder_restart_T(&a->enc);
        /* A set that would not convert stays refused until one does. */
        a->faults &= APP_FAULT_PARAMS;
        restart_estimate(a);
        events = TICK_EVENT_RESTART;
        break;
    case APP_Q_REQ_PARAMS:
        a->active_slot = r->slot;
        a->faults &= ~APP_FAULT_PARAMS;
        restart_estimate(a);
        events = TICK_EVENT_RESTART;
        break;
    case APP_Q_REQ_LOOKAHEAD:
        a->horizon_steps = r->horizon_steps;
        a->stride = r->stride;
        break;
    case APP_Q_REQ_DECIMATE:
        a->decimation = r->decimation;
        break;
    case APP_Q_REQ_RESYNC:
        /* Ticks went missing while the wing may have moved: the last
         * reading is no reference for the next, nor the estimate. */
        encoder_restart_T(&a->enc);
        restart_estimate(a);
        events = TICK_EVENT_RESTART;
        break;
    default:
        break;
    }
    mailbox_ack(&a->mail, seq);
    return events;
}

/* What the tick hands to main besides its record's measured fields. */
typedef struct {
    q31_t torque_q24; /* to apply over the coming period */
    uint32_t flags;   /* TLM_FLAG_*, the shadow's still to come */
    uint32_t events;  /* TICK_EVENT_* */
    q31_t phi0_q28;   /* release: the rest angle */
    uint32_t ticks_out;
} tick_outcome;

/* Queue this tick's record for main (tick_ring.h), as app.c does: a full
 * ring loses it, a frame to send is counted dropped and flagged in the
 * next one queued, and the next record says a gap came before it. */
static void queue_record(app_q *a, int32_t position, q31_t phi_meas_q28, const tick_outcome *o)
{
    const bool send = a->tick % a->decimation == 0u;
    const uint32_t seq = a->tlm_seq;
    if (send) {
        a->tlm_seq = seq + 1u;
    }
    tick_record *r = tick_ring_claim_T(&a->ring);
    if (r == NULL) {
        tick_loss_note_T(&a->loss,
                         a->torque_prev_q24 != 0 ||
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
    const model_q_x *est = &a->est.main.x;
    tlm_record *t = &r->tlm;
    t->servo_mode = (uint8_t)a->servo.cmd.mode;
    t->period_us = a->cfg.period_us;
    t->seq = seq;
    t->tick = a->tick;
    t->enc_position = position;
    t->phi_meas = q_to_f32_I(phi_meas_q28, MODEL_Q_ANGLE_FRAC);
    t->rate = q_to_f32_I(est->phidot_q24, MODEL_Q_RATE_FRAC);
    t->x1 = q_to_f32_I(est->x1_q34, MODEL_Q_VORTEX_FRAC);
    t->x2 = q_to_f32_I(est->x2_q34, MODEL_Q_VORTEX_FRAC);
    t->lookahead = 0.0f;
    t->lookahead_err = 0.0f;
    t->torque_Nm = q_to_f32_I(o->torque_q24, MODEL_Q_TORQUE_FRAC);
    t->flags = flags;
    r->u_prev_Nm = q_to_f32_I(a->torque_prev_q24, MODEL_Q_TORQUE_FRAC);
    r->phi0_rad = q_to_f32_I(o->phi0_q28, MODEL_Q_ANGLE_FRAC);
    app_q_record *q = &a->records[r - a->ring.slot];
    q->u_prev_q24 = a->torque_prev_q24;
    q->phi0_q28 = o->phi0_q28;
    lookahead_q_capture_T(&a->est.main, o->torque_q24, model_ready(a) ? a->horizon_steps : 0u,
                          a->stride, &q->ahead);
    r->ticks_out = o->ticks_out;
    r->params_slot = a->active_slot;
    r->lost_ticks = lost;
    r->events = events;
    tick_ring_publish_T(&a->ring);
}

void app_q_control_tick(app_q *a)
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
    const q31_t phi_meas_q28 = counts_to_q28(a, position);

    /* As app.c: a driven wing is not released, but the detector follows
     * it; held at rest, the holder takes the model's moment. */
    int32_t rest_position = position;
    const bool servo_off = a->servo.cmd.mode == SERVO_OFF;
    const bool moved_from_rest =
        accepted && release_update_T(&a->release, position, &rest_position, &o.ticks_out);
    const bool detected = moved_from_rest && servo_off;
    const bool held = servo_off && release_at_rest_I(&a->release);
    if (model_ready(a)) {
        estimator_q_update_T(&a->est, accepted, phi_meas_q28, a->torque_prev_q24, !held);
    }

    if ((detected || release_commanded) && model_ready(a)) {
        o.phi0_q28 = detected ? counts_to_q28(a, rest_position) : phi_meas_q28;
        if (detected) {
            estimator_q_release_T(&a->est, o.phi0_q28, phi_meas_q28, a->torque_prev_q24);
        }
        a->counters.releases++;
        o.flags |= TLM_FLAG_RELEASE;
        o.events |= TICK_EVENT_RELEASE;
    }
    const model_q_state *est = &a->est.main;
    const bool running = a->servo.cmd.mode != SERVO_OFF;
    /* While the servo runs: with it off there is no torque to cut, and a
     * wing moved by hand past the model's formats (X_vb beyond 16 near
     * the limits) must not latch anything. */
    if (running && (est->out.flags & MODEL_Q_FLAG_SATURATED) != 0u) {
        a->faults |= APP_FAULT_ESTIMATE;
    }
    /* As the M4F's guard (safety.h): the torque law would act on an
     * extrapolation of the set's identification data. */
    const bool outside_envelope =
        (est->out.flags & (MODEL_FLAG_ENVELOPE_R | MODEL_FLAG_ENVELOPE_L)) != 0u;
    if (running && est->k.has_envelope && outside_envelope) {
        a->faults |= APP_FAULT_ENVELOPE;
    }
    if (running && (position < a->cfg.limit_min_counts || position > a->cfg.limit_max_counts)) {
        a->faults |= APP_FAULT_LIMIT;
    }
    q31_t torque_q24 = 0;
    if (a->faults != 0u) {
        servo_q_stop_T(&a->servo);
    } else if (running) {
        torque_q24 = servo_q_torque_T(&a->servo, est);
    }
    if (a->servo.cmd.mode == SERVO_OFF) {
        torque_q24 = 0;
        hal_servo_off_I();
    } else {
        hal_servo_set_I(servo_q_duty_I(torque_q24, a->cfg.duty_per_Nm));
    }

    o.torque_q24 = torque_q24;
    o.flags |= accepted ? 0u : TLM_FLAG_ENCODER_JUMP;
    o.flags |= a->servo.saturated && a->servo.cmd.mode != SERVO_OFF ? TLM_FLAG_SATURATED : 0u;
    o.flags |= outside_envelope ? TLM_FLAG_ENVELOPE : 0u;
    o.flags |= a->faults != 0u ? TLM_FLAG_FAULT : 0u;
    o.events |= accepted ? TICK_EVENT_MEASURED : 0u;
    queue_record(a, position, phi_meas_q28, &o);

    a->torque_prev_q24 = torque_q24;
    a->counters.enc_jumps = a->enc.jumps;
    a->tick++;
    a->counters.ticks = a->tick;
    tick_watch_cost_T(start_cycles, a->cfg.sysclk_hz / a->cfg.control_hz,
                      &a->counters.cycles_max, &a->counters.overruns);
}
