/*
 * The control application of the FPU-less image (Cortex-M3, M0+): the
 * control tick in integer arithmetic only, beside the M4F's float
 * application (firmware/app.h), sharing its chip-independent parts: the
 * encoder unwrap (encoder.h), the release detector (release.h), the
 * command parser and line buffer (fw_commands.h), the reply text
 * (text_out.h) and the telemetry wire format (telemetry.h).
 *
 * One tick (app_q_control_tick, integer only; tests/test_fixed_m3.sh
 * proves no soft-float routine is reachable from the tick interrupt):
 *   main's request -> encoder -> release detection -> angle, rate tracker
 *   (tracker_q.h) -> shadow model after a release (model_q_step, RK4) ->
 *   safety latches -> servo law (servo_q.h: while holding, on the hold
 *   model's corrected state, one more model step) -> PWM duty ->
 *   telemetry.
 *
 * The shadow model (the prediction). From a release, detected or
 * commanded, the fixed-point model runs beside the wing from the rest
 * angle. RK4 rather than Euler: at the 1 ms step fixed-point RK4 stays
 * within 2 counts of float64 RK4, and RK4 at 1 ms is ~1e-6 rad from the
 * converged solution, while Euler at 1 ms is tenths of a radian away from it
 * (test_fixed_tick_q prints both); RK4 costs ~12k instructions a step
 * against ~3k, 10 % of a 1 ms period at 120 MHz. A detected release is
 * dated as the M4F's predictor does, to whole ticks: released from rest
 * the wing leaves phi0 as a0 t^2 / 2 (a0 from the model at phi0), so the
 * angle moved dates the start; when a0 does not point the way the wing
 * went, the detector's ticks out of the band. The shadow then owes those
 * steps and catches up by one extra step per tick (at most two model steps
 * in any tick, a bounded tick), at most APP_Q_MAX_CATCH_UP.
 *
 * Telemetry: the 72-byte record of telemetry.h, its floats made from the
 * Q values by q_to_f32 (integer only); angles are Q3.28, so phi_meas
 * saturates at +-8 rad where the encoder goes on to +-2 turns (the limits
 * are checked in counts, unsaturated). Fields: phi_meas, rate = the
 * tracker's; x1, x2, phi_pred, xvb_r, xvb_l, cl = the shadow's (0 while
 * idle); innovation = phi_meas - phi_pred; lookahead, lookahead_err = 0
 * (no look-ahead on the M3: TLM_FLAG_LOOKAHEAD_ERR never set).
 *
 * Faults latch until reset (torque zero, servo off, TLM_FLAG_FAULT): the
 * encoder fault (ENCODER_FAULT_RUN rejected readings), the parameter set
 * that would not convert, and, while the servo runs, the angle beyond
 * the mechanical limits (in counts): APP_FAULT_ENCODER, _PARAMS and _LIMIT
 * of app_defaults.h, as on the M4F.
 *
 * Sharing between main and the tick: as app_state.h (one writer per
 * variable; main posts one request at a time through the mailbox,
 * mailbox.h, the tick acknowledges).
 */
#ifndef FIRMWARE_FIXED_APP_Q_H
#define FIRMWARE_FIXED_APP_Q_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "app_defaults.h"
#include "encoder.h"
#include "fixed/model_q.h"
#include "fw_commands.h"
#include "mailbox.h"
#include "param_store_text.h"
#include "release.h"
#include "tick_watch.h"
#include "servo_q.h"
#include "tracker_q.h"

#ifndef APP_Q_CONTROL_HZ
#define APP_Q_CONTROL_HZ 1000u
#endif
#define APP_Q_INTEGRATOR MODEL_INTEGRATOR_RK4
/* Steps a detected release may owe the shadow (the M4F's bound). */
#define APP_Q_MAX_CATCH_UP 50u


typedef struct {
    uint32_t control_hz;
    double dt_s;              /* main side only */
    uint32_t counts_per_rev;
    double torque_limit_Nm;   /* main side: the hold law's limit */
    q_scale rad_per_count;    /* counts (Q0) -> angle Q3.28 */
    q_scale duty_per_Nm;      /* torque Q7.24 -> duty */
    int32_t limit_min_counts; /* mechanical limits while the servo runs */
    int32_t limit_max_counts;
    uint16_t max_step_counts;
    uint16_t period_us;
    uint32_t sysclk_hz;
    release_config release;
    tracker_q_gains tracker;
} app_q_config;

typedef enum {
    APP_Q_REQ_SERVO = 1,   /* mode (off or hold with `hold`) */
    APP_Q_REQ_RELEASE = 2, /* start the shadow now */
    APP_Q_REQ_RESET = 3,   /* clear faults, restart, servo off */
    APP_Q_REQ_PARAMS = 4,  /* switch to consts[slot], restart */
    APP_Q_REQ_DECIMATE = 5,
    APP_Q_REQ_RESYNC = 6,  /* main froze the tick (a flash erase): encoder and
                              tracker restart from the next reading, servo off */
} app_q_request_kind;

typedef struct {
    app_q_request_kind kind;
    servo_mode mode;
    servo_q_hold hold;
    uint32_t slot;
    uint32_t decimation;
} app_q_request;

typedef struct {
    uint32_t ticks;
    uint32_t tlm_sent;
    uint32_t tlm_dropped;
    uint32_t enc_jumps;
    uint32_t releases;
    uint32_t shadow_faults;
    uint32_t overruns;
    uint32_t cycles_max;
} app_q_counters;

typedef struct {
    app_q_config cfg;
    model_q_consts consts[2]; /* main writes the inactive slot, no request pending */

    /* tick */
    uint32_t active_slot;
    encoder enc;
    release_detector release;
    tracker_q track;
    model_q_state shadow;
    bool shadow_active;
    bool shadow_fault;        /* the shadow saturated and stopped */
    uint32_t shadow_owed;     /* steps the shadow is behind the wing */
    uint32_t release_lag;     /* steps the last release was dated back */
    servo_mode mode;
    servo_q_hold hold;
    model_q_state hold_model; /* the model beside the held wing: its x1 for C_l */
    q31_t hold_integral_q28;  /* the hold law's int e dt */
    bool saturated;
    q31_t torque_prev_q24;    /* applied over the period now ending */
    uint32_t tick;
    uint32_t tlm_seq;
    uint32_t decimation;
    bool tlm_drop_pending;
    uint32_t faults;
    app_q_counters counters;

    /* main */
    app_q_request request;
    mailbox mail;             /* posted: main; acked: the tick */
    line_buffer rx;
    model_params params[2];   /* the sets consts[] were made from (what save writes) */
    model_params staging;
    param_store store;        /* the flash sectors' states */
    param_store_origin boot;  /* where app_q_init took the set */
    servo_command armed;
    uint16_t reply_seq;
    uint32_t main_cmd_ok;
    uint32_t main_cmd_errors;
    uint32_t main_reply_drops;
    tick_watch main_tick_watch;
} app_q;

/* The defaults (1 kHz, 16384 counts/rev, +-1.4 rad limits, 5 N m) and
 * their Q scales and gains, and the PLL's clock (a board passes the clock
 * that runs). Uses floating point: main. Returns 0, or MODEL_Q_ERANGE when
 * a scale would not fit its format. */
int app_q_config_default(app_q_config *c);

/* Under the configuration *c (copied: nothing writes the app's copy
 * afterwards), the newest set saved in flash (param_store.h), else the
 * default preset, converted into both slots, servo off. Uses floating
 * point (the conversions, once): main, before the tick starts. Returns 0
 * or the conversion's negative code (then APP_FAULT_PARAMS is latched). */
int app_q_init(app_q *a, const app_q_config *c);

/* One control period. Integer only, never blocks. Context: control-timer
 * interrupt. */
void app_q_control_tick(app_q *a);

/* Commands in, replies out; returns quickly. Context: main loop. */
void app_q_background(app_q *a);

/* Ticks are arriving on time (the watchdog's condition, as app_healthy).
 * Context: main loop. */
bool app_q_healthy(const app_q *a);

#endif
