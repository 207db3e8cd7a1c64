/*
 * Instructions per control tick of the firmware application on the
 * emulated Cortex-M4F (counter.h): app_control_tick() (encoder read,
 * estimate, model, prediction with its look-ahead, servo law and output,
 * telemetry enqueue) over a release of the default preset, the encoder fed
 * from a plant model run outside the timing, and model_lookahead() alone
 * on the tick's own estimate; then the same release with the look-ahead
 * off, which counts the tick without it directly (mean and longest).
 * The main loop's pass after each tick (app_background: the shadow step
 * and the telemetry framing the tick hands it) is counted apart.
 * The HAL is fw_hal_bench.c.
 */
#include <stdbool.h>
#include <stdint.h>

#include "app.h"
#include "counter.h"
#include "fw_hal_bench.h"
#include "lookahead.h"
#include "model.h"
#include "semihost.h"

#define REST_TICKS 500u    /* at rest before the release: the detector arms */
#define RELEASE_TICKS 3000u /* 3 s of roll after it */
#define LOOKAHEAD_EVERY 10u
#define PHI0_RAD (-1.12f)
#define COUNTS_PER_RAD (16384.0f / 6.2831853071795865f)

static app the_app;
static model_state plant;
static model_params plant_params;

static uint16_t encoder_raw(float phi)
{
    const float counts = phi * COUNTS_PER_RAD;
    return (uint16_t)(int32_t)(counts >= 0.0f ? counts + 0.5f : counts - 0.5f);
}

/* SysTick ticks of one release pass (REST_TICKS at rest, then RELEASE_TICKS
 * of roll). */
typedef struct {
    uint32_t rest_total;
    uint32_t roll_total, roll_worst;   /* the control tick */
    uint32_t main_total, main_worst;   /* app_background after it */
    uint32_t ahead_total, ahead_count; /* model_lookahead alone, every LOOKAHEAD_EVERY */
    uint32_t releases, faults;
} pass_figures;

/* One release of the default preset from PHI0_RAD, the plant outside the
 * timing; with_lookahead false runs it as a `lookahead 0` command leaves
 * the app (horizon 0), so that the tick without it is counted directly.
 * Returns false if the plant would not start. */
static bool release_pass(bool with_lookahead, pass_figures *f)
{
    if (model_init(&plant, &plant_params, 0.001, MODEL_INTEGRATOR_RK4, PHI0_RAD) != MODEL_OK) {
        return false;
    }
    const app_config cfg = app_config_default();
    app_init(&the_app, &cfg);
    if (!with_lookahead) {
        predictor_flush_T(&the_app.pred, 0u);
    }
    *f = (pass_figures){0};
    for (uint32_t tick = 0u; tick < REST_TICKS + RELEASE_TICKS; ++tick) {
        bench_encoder_raw = encoder_raw(plant.x.phi);
        /* The tick runs in the highest-priority interrupt on the board. */
        __asm volatile("cpsid i" ::: "memory");
        const uint32_t t0 = ticks_now();
        app_control_tick(&the_app);
        const uint32_t t = ticks_since(t0);
        __asm volatile("cpsie i" ::: "memory");
        const uint32_t m0 = ticks_now();
        app_background(&the_app);
        const uint32_t m = ticks_since(m0);
        bench_uart_drain();
        if (tick < REST_TICKS) {
            f->rest_total += t;
            continue;
        }
        f->roll_total += t;
        f->roll_worst = t > f->roll_worst ? t : f->roll_worst;
        f->main_total += m;
        f->main_worst = m > f->main_worst ? m : f->main_worst;
        model_step(&plant, REAL_C(0.0));
        if (with_lookahead && tick % LOOKAHEAD_EVERY == 0u) {
            const model_state *est = &the_app.est.main;
            model_x end;
            const uint32_t a0 = ticks_now();
            model_lookahead(est, &est->x, REAL_C(0.0), the_app.pred.horizon_steps,
                            the_app.pred.stride, &end);
            f->ahead_total += ticks_since(a0);
            f->ahead_count++;
        }
    }
    f->releases = the_app.counters.releases;
    f->faults = the_app.faults;
    return true;
}

int bench_main(void)
{
    counter_start();
    const uint32_t calib = counter_calibrate();
    pass_figures on;
    pass_figures off;
    if (model_preset(APP_DEFAULT_PRESET, &plant_params) != MODEL_OK || !release_pass(true, &on)) {
        semihost_write0("bench_fw: plant model_init failed\n");
        return 1;
    }
    const uint32_t horizon_steps = the_app.pred.horizon_steps;
    const uint32_t stride = the_app.pred.stride;
    const uint32_t matured = the_app.counters.lookahead_matured;
    if (!release_pass(false, &off)) {
        semihost_write0("bench_fw: plant model_init failed\n");
        return 1;
    }
    const uint32_t roll_mean_ticks = on.roll_total / RELEASE_TICKS;
    const uint32_t ahead_mean_ticks = on.ahead_total / on.ahead_count;
    counter_write_figure("fw: control tick at rest, mean insns ", on.rest_total, REST_TICKS, calib);
    counter_write_figure("fw: control tick during the release, mean insns ", on.roll_total,
                         RELEASE_TICKS, calib);
    counter_write_figure("fw: control tick during the release, max insns ", on.roll_worst, 1u,
                         calib);
    semihost_write0("fw: look-ahead ");
    semihost_write_uint(horizon_steps);
    semihost_write0(" steps, stride ");
    semihost_write_uint(stride);
    counter_write_figure(", model_lookahead alone, mean insns ", on.ahead_total, on.ahead_count,
                         calib);
    counter_write_figure("fw: control tick less the mean look-ahead, mean insns ",
                         roll_mean_ticks > ahead_mean_ticks ? roll_mean_ticks - ahead_mean_ticks : 0u,
                         1u, calib);
    counter_write_figure("fw: main loop after each tick during the release (shadow, framing), "
                         "mean insns ",
                         on.main_total, RELEASE_TICKS, calib);
    counter_write_figure("fw: main loop after each tick during the release, max insns ",
                         on.main_worst, 1u, calib);
    counter_write_figure("fw: control tick with the look-ahead off, mean insns ", off.roll_total,
                         RELEASE_TICKS, calib);
    counter_write_figure("fw: control tick with the look-ahead off, max insns ", off.roll_worst, 1u,
                         calib);
    semihost_write0("fw: releases detected ");
    semihost_write_uint(on.releases);
    semihost_write0(" and ");
    semihost_write_uint(off.releases);
    semihost_write0(", look-ahead predictions matured ");
    semihost_write_uint(matured);
    semihost_write0(", faults 0x");
    semihost_write_uint(on.faults | off.faults);
    semihost_write0("\n");
    return 0;
}
