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

/* The model's steps in one tick at most: this tick's and one owed. */
#define SHADOW_STEPS_PER_TICK_MAX 2u
/* n^2 of the dating in Q16, n in Q8 after the root. */
#define DATING_FRAC 16u

static q31_t counts_to_q28(const app_q *a, int32_t counts)
{
    return q_scale_apply(counts, a->cfg.rad_per_count);
}

/* Servo off, tracker and detector restarted, shadow idle. */
static void restart(app_q *a)
{
    a->mode = SERVO_OFF;
    a->saturated = false;
    release_init_T(&a->release, &a->cfg.release);
    tracker_q_init_T(&a->track, &a->cfg.tracker);
    a->shadow_active = false;
    a->shadow_fault = false;
    a->shadow_owed = 0u;
}

static bool take_request(app_q *a)
{
    uint32_t seq;
    if (!mailbox_take(&a->mail, &seq)) {
        return false;
    }
    const app_q_request *r = &a->request;
    bool release = false;
    switch (r->kind) {
    case APP_Q_REQ_SERVO:
        if (r->mode == SERVO_HOLD && a->faults == 0u &&
            model_q_start(&a->hold_model, &a->consts[a->active_slot], APP_Q_INTEGRATOR,
                          a->track.phi_q28) == 0) {
            a->mode = SERVO_HOLD;
            a->hold = r->hold;
            a->hold_model.x.phidot_q24 = a->track.rate_q24;
            a->hold_integral_q28 = 0;
        } else {
            a->mode = SERVO_OFF;
        }
        break;
    case APP_Q_REQ_RELEASE:
        release = true;
        break;
    case APP_Q_REQ_RESET: {
        encoder_restart_T(&a->enc);
        /* A set that would not convert stays refused until one does. */
        a->faults &= APP_FAULT_PARAMS;
        restart(a);
        break;
    }
    case APP_Q_REQ_PARAMS:
        a->active_slot = r->slot;
        a->faults &= ~APP_FAULT_PARAMS;
        restart(a);
        break;
    case APP_Q_REQ_DECIMATE:
        a->decimation = r->decimation;
        break;
    case APP_Q_REQ_RESYNC:
        /* Ticks went missing while the wing may have moved: the last
         * reading is no reference for the next, nor the rate. */
        encoder_restart_T(&a->enc);
        restart(a);
        break;
    default:
        break;
    }
    mailbox_ack(&a->mail, seq);
    return release;
}

/*
 * Steps since the wing left phi0 at rest: n^2 = 2 |phi - phi0| / (a0 dt^2)
 * with a0 dt = dt Q C_l(phi0) (the model's rate increment per step at
 * rest, consts.dt_Q), or ticks_out when a0 is zero or points the other way.
 */
static uint32_t release_lag_steps(const app_q *a, int32_t position, int32_t rest_position,
                                  uint32_t ticks_out)
{
    const q31_t a0_dt_q24 = q_scale_apply(a->shadow.out.cl_q29, a->shadow.k.dt_Q);
    const int32_t moved = position - rest_position;
    uint32_t lag = ticks_out;
    if ((moved > 0 && a0_dt_q24 > 0) || (moved < 0 && a0_dt_q24 < 0)) {
        const q31_t moved_q28 = counts_to_q28(a, moved < 0 ? -moved : moved);
        const uint32_t a0_mag = a0_dt_q24 < 0 ? 0u - (uint32_t)a0_dt_q24 : (uint32_t)a0_dt_q24;
        const uint64_t n2 = q_div_u64(2u * (uint64_t)(uint32_t)moved_q28 * a->cfg.control_hz,
                                      MODEL_Q_ANGLE_FRAC, a0_mag, MODEL_Q_RATE_FRAC, DATING_FRAC);
        lag = (q_sqrt_u64(n2) + (1u << (DATING_FRAC / 2u - 1u))) >> (DATING_FRAC / 2u);
    }
    return lag < APP_Q_MAX_CATCH_UP ? lag : APP_Q_MAX_CATCH_UP;
}

/* The shadow at rest at phi0 now, owing no step yet. */
static bool start_shadow(app_q *a, q31_t phi0_q28)
{
    if (model_q_start(&a->shadow, &a->consts[a->active_slot], APP_Q_INTEGRATOR, phi0_q28) !=
        MODEL_OK) {
        return false;
    }
    a->shadow_active = true;
    a->shadow_fault = false;
    a->shadow_owed = 0u;
    a->counters.releases++;
    return true;
}

/* Bring the shadow to now: this tick's step and at most one owed. */
static void advance_shadow(app_q *a, bool started_now)
{
    if (!a->shadow_active) {
        return;
    }
    uint32_t due = a->shadow_owed + (started_now ? 0u : 1u);
    for (uint32_t taken = 0u; due > 0u && taken < SHADOW_STEPS_PER_TICK_MAX; ++taken) {
        model_q_step(&a->shadow, a->torque_prev_q24);
        --due;
    }
    a->shadow_owed = due;
    if ((a->shadow.out.flags & MODEL_Q_FLAG_SATURATED) != 0u) {
        a->shadow_active = false;
        a->shadow_fault = true;
        a->counters.shadow_faults++;
    }
}

/* The shadow runs and is at this tick's time. */
static bool shadow_caught_up(const app_q *a)
{
    return a->shadow_active && a->shadow_owed == 0u;
}

static void send_telemetry(app_q *a, int32_t position, q31_t phi_meas_q28, q31_t torque_q24,
                           uint32_t flags)
{
    const model_q_state *s = &a->shadow;
    /* A shadow still owing catch-up steps is behind the wing: its fields
     * would be stale by as many ticks (5-10 counts of innovation). */
    const bool active = shadow_caught_up(a);
    if (a->tlm_drop_pending) {
        flags |= TLM_FLAG_TLM_DROPPED;
    }
    const q31_t phi_pred_q28 = active ? s->x.phi_q28 : 0;
    const tlm_record r = {
        .servo_mode = (uint8_t)a->mode,
        .period_us = a->cfg.period_us,
        .seq = a->tlm_seq,
        .tick = a->tick,
        .enc_position = position,
        .phi_meas = q_to_f32_I(phi_meas_q28, MODEL_Q_ANGLE_FRAC),
        .rate = q_to_f32_I(a->track.rate_q24, MODEL_Q_RATE_FRAC),
        .x1 = q_to_f32_I(active ? s->x.x1_q34 : 0, MODEL_Q_VORTEX_FRAC),
        .x2 = q_to_f32_I(active ? s->x.x2_q34 : 0, MODEL_Q_VORTEX_FRAC),
        .phi_pred = q_to_f32_I(phi_pred_q28, MODEL_Q_ANGLE_FRAC),
        .xvb_r = q_to_f32_I(active ? s->out.xvb_r_q27 : 0, MODEL_Q_X_FRAC),
        .xvb_l = q_to_f32_I(active ? s->out.xvb_l_q27 : 0, MODEL_Q_X_FRAC),
        .cl = q_to_f32_I(active ? s->out.cl_q29 : 0, MODEL_Q_CL_FRAC),
        .innovation = q_to_f32_I(active ? q_sat((q63_t)phi_meas_q28 - phi_pred_q28) : 0,
                               MODEL_Q_ANGLE_FRAC),
        .lookahead = q_to_f32_I(0, 0u),
        .lookahead_err = q_to_f32_I(0, 0u),
        .torque_Nm = q_to_f32_I(torque_q24, MODEL_Q_TORQUE_FRAC),
        .flags = flags,
    };
    uint8_t wire[TLM_WIRE_MAX];
    const size_t n = tlm_encode_record_I(&r, wire);
    a->tlm_seq++;
    if (hal_uart_write_I(wire, n) == n) {
        a->counters.tlm_sent++;
        a->tlm_drop_pending = false;
    } else {
        a->counters.tlm_dropped++;
        a->tlm_drop_pending = true;
    }
}

/* The hold law on a model-aided estimate: the model's prediction from the
 * last tick (stepped under the torque applied) corrected toward the
 * measured angle with the tracker's gains, so that the rate does not lag
 * an accelerating wing as the model-free tracker's does; the law cancels
 * the model's C_l and effects there, and the model steps on under the
 * new torque. */
static q31_t hold_torque(app_q *a, bool accepted, q31_t phi_meas_q28)
{
    model_q_state *m = &a->hold_model;
    if (accepted) {
        tracker_q_correct_I(&a->cfg.tracker, phi_meas_q28, &m->x.phi_q28, &m->x.phidot_q24);
    }
    model_q_evaluate(&m->k, m->x.phi_q28, m->x.phidot_q24, m->x.x1_q34, &m->out);
    const q31_t effects_q24 = model_q_effect_torque(&m->k.effects, m->x.phi_q28, m->x.phidot_q24);
    const q31_t torque_q24 =
        servo_q_hold_torque_I(&a->hold, m->x.phi_q28, m->x.phidot_q24, m->out.cl_q29, effects_q24,
                              &a->hold_integral_q28, &a->saturated);
    model_q_step(m, torque_q24);
    return torque_q24;
}

void app_q_control_tick(app_q *a)
{
    const uint32_t start_cycles = hal_cycles_I();
    const bool release_commanded = take_request(a);

    const bool accepted = encoder_update_T(&a->enc, hal_encoder_count_I());
    if (a->enc.fault) {
        a->faults |= APP_FAULT_ENCODER;
    }
    const int32_t position = a->enc.position;
    const q31_t phi_meas_q28 = counts_to_q28(a, position);
    tracker_q_update_T(&a->track, accepted, phi_meas_q28);

    /* As app.c: a driven wing is not released, but the detector follows it. */
    int32_t rest_position = position;
    uint32_t ticks_out = 0u;
    const bool moved_from_rest =
        accepted && release_update_T(&a->release, position, &rest_position, &ticks_out);
    const bool detected = moved_from_rest && a->mode == SERVO_OFF;

    uint32_t flags = 0u;
    bool started_now = false;
    if ((detected || release_commanded) && (a->faults & APP_FAULT_PARAMS) == 0u) {
        const q31_t phi0_q28 = detected ? counts_to_q28(a, rest_position) : phi_meas_q28;
        started_now = start_shadow(a, phi0_q28);
        if (started_now && detected) {
            a->shadow_owed = release_lag_steps(a, position, rest_position, ticks_out);
        }
        a->release_lag = a->shadow_owed;
        flags |= started_now ? TLM_FLAG_RELEASE : 0u;
    }
    advance_shadow(a, started_now);

    const bool running = a->mode != SERVO_OFF;
    if (running && (position < a->cfg.limit_min_counts || position > a->cfg.limit_max_counts)) {
        a->faults |= APP_FAULT_LIMIT;
    }
    q31_t torque_q24 = 0;
    if (a->faults != 0u) {
        a->mode = SERVO_OFF;
        a->saturated = false;
    } else if (a->mode == SERVO_HOLD) {
        torque_q24 = hold_torque(a, accepted, phi_meas_q28);
    }
    if (a->mode == SERVO_OFF) {
        torque_q24 = 0;
        hal_servo_off_I();
    } else {
        hal_servo_set_I(servo_q_duty_I(torque_q24, a->cfg.duty_per_Nm));
    }

    flags |= shadow_caught_up(a) ? TLM_FLAG_SHADOW_ACTIVE : 0u;
    flags |= accepted ? 0u : TLM_FLAG_ENCODER_JUMP;
    flags |= a->saturated && a->mode != SERVO_OFF ? TLM_FLAG_SATURATED : 0u;
    flags |= shadow_caught_up(a) && (a->shadow.out.flags & (MODEL_FLAG_ENVELOPE_R | MODEL_FLAG_ENVELOPE_L)) != 0u
                 ? TLM_FLAG_ENVELOPE
                 : 0u;
    flags |= a->faults != 0u ? TLM_FLAG_FAULT : 0u;
    flags |= a->shadow_fault ? TLM_FLAG_SHADOW_FAULT : 0u;
    if (a->tick % a->decimation == 0u) {
        send_telemetry(a, position, phi_meas_q28, torque_q24, flags);
    }

    a->torque_prev_q24 = torque_q24;
    a->counters.enc_jumps = a->enc.jumps;
    a->tick++;
    a->counters.ticks = a->tick;
    tick_watch_cost_T(start_cycles, a->cfg.sysclk_hz / a->cfg.control_hz,
                      &a->counters.cycles_max, &a->counters.overruns);
}
