/*
 * The control application's state: one struct, owned by main.c (a static
 * on the board, a local in host tests), nothing else global.
 *
 * Who writes what (the developers' guide: one writer per variable):
 *   cfg, params[slot != active]      main, only while no request is pending
 *   request, mail.posted, main_*     main loop (app_background)
 *   everything under "tick"          control tick (app_control_tick)
 *   mail.acked                       control tick
 *   ring                             its head and the slots from head on:
 *                                    the tick; its tail and the slots from
 *                                    tail to head: main (tick_ring.h)
 *   shadow, main_shadow_rate_radps   main loop (from the ring's records)
 * Main posts a request through the mailbox (mailbox.h: release/acquire,
 * shared with the Q image); the tick takes it at its start and
 * acknowledges it. Main reads
 * tick-owned values only through app_snapshot (critical section), or a
 * single aligned word read once into a local; the tick reads
 * main_shadow_rate_radps, a single aligned word, once per tick.
 */
#ifndef FIRMWARE_APP_STATE_H
#define FIRMWARE_APP_STATE_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "encoder.h"
#include "estimator.h"
#include "app_defaults.h"
#include "fw_commands.h"
#include "hal_reset.h"
#include "mailbox.h"
#include "model.h"
#include "param_store_text.h"
#include "predictor.h"
#include "release.h"
#include "safety.h"
#include "servo.h"
#include "shadow.h"
#include "tick_ring.h"
#include "tick_watch.h"

/* Control rate; the board may build with another (-DAPP_CONTROL_HZ=...). */
#ifndef APP_CONTROL_HZ
#define APP_CONTROL_HZ 1000u
#endif

typedef struct {
    uint32_t control_hz;        /* the board starts hal_tick at this rate */
    double dt_s;                /* 1 / control_hz */
    uint32_t counts_per_rev;    /* after x4 decoding */
    float max_rate_radps;       /* fastest roll the rig can make: jump limit */
    float rate_bandwidth_radps; /* estimator.h */
    float torque_limit_Nm;      /* servo saturation */
    float full_scale_Nm;        /* torque at full PWM duty */
    uint32_t sysclk_hz;         /* for the health check's tick timeout */
    release_config release;
} app_config;

typedef enum {
    APP_REQ_SERVO = 1,     /* start `servo` (mode off: stop) */
    APP_REQ_RELEASE = 2,   /* start the shadow now */
    APP_REQ_RESET = 3,     /* clear faults, restart estimate, servo off */
    APP_REQ_PARAMS = 4,    /* switch to params[slot], restart estimate */
    APP_REQ_LOOKAHEAD = 5, /* horizon_steps, stride */
    APP_REQ_DECIMATE = 6,  /* decimation */
    APP_REQ_RESYNC = 7,    /* main froze the tick (a flash erase): encoder and
                              estimate restart from the next reading */
} app_request_kind;

typedef struct {
    app_request_kind kind;
    servo_command servo;
    uint32_t slot;
    uint32_t horizon_steps;
    uint32_t stride;
    uint32_t decimation;
} app_request;

/* Counters the tick keeps; main copies them in a critical section. */
typedef struct {
    uint32_t ticks;
    uint32_t tlm_dropped;    /* frames lost to a full tick ring (main behind) */
    uint32_t enc_jumps;
    uint32_t releases;
    uint32_t lookahead_matured;
    uint32_t overruns;       /* ticks longer than the control period */
    uint32_t cycles_max;     /* longest tick, core cycles */
} app_counters;

/* A consistent copy of what main may report. */
typedef struct {
    app_counters counters;
    uint32_t faults;
    servo_mode mode;
    uint32_t active_slot;
    uint32_t horizon_steps;
    uint32_t stride;
    uint32_t decimation;
    float phi_rad;
    float rate_radps;
} app_snapshot;

typedef struct app {
    /* The tick's small fields first, then the arrays: on the M4 a field
     * within the first KiB (floats) or 4 KiB (words) is one load. */
    app_config cfg;

    /* tick */
    uint32_t active_slot;
    float rad_per_count;
    float torque_prev_Nm;   /* applied over the period now ending */
    uint32_t tick;
    uint32_t tlm_seq;
    uint32_t decimation;
    uint16_t period_us;     /* the telemetry's control period field */
    bool model_ready;       /* the active set passed estimator_prepare */
    tick_loss loss;         /* records the ring could not take */
    uint32_t faults;
    app_counters counters;
    encoder enc;
    release_detector release;
    servo servo;
    safety safety;

    /* main, read by the tick */
    float main_shadow_rate_radps; /* the shadow's rate at the last record, 0 idle */
    mailbox mail;
    app_request request;

    /* tick */
    estimator est;
    predictor pred;

    /* the tick's records, on their way to main (shared, see above) */
    tick_ring ring;

    model_params params[2];
    /* Written by main before it posts the slot, read by the tick: each
     * slot's constants, validated in main (the tick only starts from them),
     * and estimator_prepare's status (a set that failed is never started). */
    model_consts prepared[2];
    int prepared_status[2];

    /* main */
    shadow shadow;
    uint32_t main_tlm_sent;
    uint32_t main_tlm_uart_drops; /* frames the UART had no room for */
    uint32_t main_shadow_faults;
    bool main_uart_drop_pending;
    line_buffer rx;
    model_params staging;
    servo_command armed;
    uint16_t reply_seq;
    uint32_t main_cmd_ok;
    uint32_t main_cmd_errors;
    uint32_t main_reply_drops;
    tick_watch main_tick_watch;
    int param_block_status;     /* app_load_param_block's result, 0 if none */
    param_store store;          /* the flash sectors' states */
    param_store_origin boot;    /* where app_init took the set */
    hal_reset_info reset;       /* why the board restarted (app_init) */
} app;

/* Copy the tick-owned values main reports. Context: main loop. */
void app_snapshot_take(const app *a, app_snapshot *s);

#endif
