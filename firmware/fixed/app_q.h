/*
 * The control application of the FPU-less image (Cortex-M3, M0+): the
 * control tick in integer arithmetic only, beside the M4F's float
 * application (firmware/app.h) and built the same way, sharing its
 * chip-independent parts: the encoder unwrap (encoder.h), the release
 * detector (release.h), the tick ring (tick_ring.h), the mailbox
 * (mailbox.h), the command parser, loop and line buffer (fw_commands.h,
 * command_loop.h), the reply text (reply.h, text_out.h), the parameter
 * store (param_store.h) and the telemetry wire format (telemetry.h).
 *
 * One tick (app_q_control_tick, integer only; tests/test_fixed_m3.sh
 * proves no soft-float routine is reachable from the tick interrupt):
 *   main's request -> encoder -> release detection -> the estimate
 *   (estimator_q.h: the q31 model's acceleration in an alpha-beta filter,
 *   one evaluation per tick; at a detected release it starts on the
 *   motion) -> the mechanical limits -> servo law (servo_q.h: the
 *   profiles, or the hold law on the estimate) -> PWM duty -> the tick's
 *   record into the ring.
 * The main loop (app_q_background) takes the records in order: the shadow
 * (shadow_q.h, the q31 model from the release, RK4, its catch-up) and the
 * look-ahead (predictor_q.h) fill their fields, and the records the
 * decimation keeps are framed and sent; then commands. So the tick pays
 * one model evaluation, not RK4 steps or framing.
 *
 * Telemetry: the 72-byte record of telemetry.h, its floats made from the
 * Q values by q_to_f32 (integer only), the M4F's fields: phi_meas, rate,
 * x1, x2 the estimate's; phi_pred, xvb_r, xvb_l, cl, innovation the
 * shadow's (0 while idle); lookahead, lookahead_err the look-ahead's
 * (predictor_q.h: the tick captures the estimate and its history window
 * into the record, the main loop runs the RK4 steps). Angles are Q3.28, so
 * phi_meas saturates at +-8 rad where the encoder goes on to +-2 turns
 * (the limits are checked in counts, unsaturated).
 *
 * Faults latch until reset (torque zero, servo off, TLM_FLAG_FAULT): the
 * encoder fault (ENCODER_FAULT_RUN rejected readings), the parameter set
 * that would not convert, and, while the servo runs, the estimate's
 * evaluation saturated (a value beyond its Q format: what would be
 * non-finite), outside the set's X_vb envelope (when it has one), or the
 * angle beyond the mechanical limits (in counts): APP_FAULT_ENCODER,
 * _PARAMS, _ESTIMATE, _ENVELOPE and _LIMIT of app_defaults.h, as on the
 * M4F (not its STUCK and TORQUE latches, nor the slew limit).
 *
 * Sharing between main and the tick: as app_state.h (one writer per
 * variable; main posts one request at a time through the mailbox, the
 * tick acknowledges; the records through the ring).
 */
#ifndef FIRMWARE_FIXED_APP_Q_H
#define FIRMWARE_FIXED_APP_Q_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "app_defaults.h"
#include "encoder.h"
#include "estimator_q.h"
#include "fixed/model_q.h"
#include "fw_commands.h"
#include "mailbox.h"
#include "param_store_text.h"
#include "predictor_q.h"
#include "release.h"
#include "servo_q.h"
#include "shadow_q.h"
#include "tick_ring.h"
#include "tick_watch.h"
#include "tracker_q.h"

#ifndef APP_Q_CONTROL_HZ
#define APP_Q_CONTROL_HZ 1000u
#endif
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
    APP_Q_REQ_SERVO = 1,   /* start `servo` (mode off: stop) */
    APP_Q_REQ_RELEASE = 2, /* start the shadow now */
    APP_Q_REQ_RESET = 3,   /* clear faults, restart the estimate, servo off */
    APP_Q_REQ_PARAMS = 4,  /* switch to consts[slot], restart the estimate */
    APP_Q_REQ_DECIMATE = 5,
    APP_Q_REQ_RESYNC = 6,  /* main froze the tick (a flash erase): encoder and
                              estimate restart from the next reading, servo off */
    APP_Q_REQ_LOOKAHEAD = 7, /* horizon_steps, stride */
} app_q_request_kind;

typedef struct {
    app_q_request_kind kind;
    servo_q_command servo;
    uint32_t slot;
    uint32_t horizon_steps;
    uint32_t stride;
    uint32_t decimation;
} app_q_request;

/* The Q values a tick record carries besides tick_record (the float
 * image's): records[i] goes with ring.slot[i], filled and published with
 * it. */
typedef struct {
    q31_t u_prev_q24;   /* torque applied over the period the tick closes */
    q31_t phi0_q28;     /* RELEASE: the rest angle left */
    lookahead_q_input ahead;
} app_q_record;

/* Counters the tick keeps; main copies them in a critical section. */
typedef struct {
    uint32_t ticks;
    uint32_t tlm_dropped;    /* frames lost to a full tick ring (main behind) */
    uint32_t enc_jumps;
    uint32_t releases;
    uint32_t overruns;
    uint32_t cycles_max;
} app_q_counters;

/* The default look-ahead: the M4F's 50 ms at a stride of 5 ticks. */
#define APP_Q_HORIZON_S 0.05
#define APP_Q_STRIDE 5u

typedef struct {
    app_q_config cfg;
    model_q_consts consts[2]; /* main writes the inactive slot, no request pending */

    /* tick */
    uint32_t active_slot;
    encoder enc;
    release_detector release;
    estimator_q est;
    servo_q servo;
    q31_t torque_prev_q24;    /* applied over the period now ending */
    uint32_t horizon_steps;   /* the look-ahead's (0: off) */
    uint32_t stride;
    uint32_t tick;
    uint32_t tlm_seq;
    uint32_t decimation;
    tick_loss loss;           /* records the ring could not take */
    uint32_t faults;
    app_q_counters counters;

    /* the tick's records, on their way to main (tick_ring.h) */
    tick_ring ring;
    app_q_record records[TICK_RING_SIZE];

    /* main */
    app_q_request request;
    mailbox mail;             /* posted: main; acked: the tick */
    shadow_q shadow;
    predictor_q pred;
    uint32_t main_lookahead_matured;
    uint32_t main_tlm_sent;
    uint32_t main_tlm_uart_drops; /* frames the UART had no room for */
    uint32_t main_shadow_faults;
    bool main_uart_drop_pending;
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

/* The tick records queued since the last call, in order: the shadow
 * follows each, and each the decimation keeps is framed and sent; then
 * commands in, replies out. Returns quickly (at most a ring of records
 * and COMMAND_LOOP_BYTES command bytes a call). Context: main loop. */
void app_q_background(app_q *a);

/* Ticks are arriving on time (the watchdog's condition, as app_healthy).
 * Context: main loop. */
bool app_q_healthy(const app_q *a);

#endif
