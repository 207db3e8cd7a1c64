/*
 * Instructions per control tick of the FPU-less image's application on an
 * emulated Cortex-M3 (QEMU netduino2, STM32F205; counting as
 * bench/board/counter.h): app_q_control_tick() - request, encoder read,
 * release detection, tracker, the shadow model's RK4 step(s), servo law
 * and output, telemetry with its integer Q -> binary32 conversions, the
 * frame's CRC and COBS - over a release of the default preset, like
 * bench/board/bench_fw.c does for the M4F's float tick. The encoder is fed
 * from a second fixed-point model run outside the timing; the HAL is
 * bench/board/fw_hal_bench.c with the board's UART driver.
 */
#include <stdint.h>

#include "counter.h"
#include "fixed/app_q.h"
#include "fw_hal_bench.h"
#include "semihost.h"

#define REST_TICKS 500u
#define RELEASE_TICKS 3000u
#define PHI0_RAD (-1.12f)
/* 16384 / (2 pi) in Q20: the plant's angle (Q3.28) to counts. A constant
 * expression, folded by the compiler. */
#define COUNTS_PER_RAD_Q20 ((int64_t)(16384.0 / 6.28318530717958647692 * 1048576.0 + 0.5))

static app_q the_app;
static model_q_state plant;
static model_params plant_params;

static uint16_t encoder_raw(q31_t phi_q28)
{
    const int64_t counts = ((int64_t)phi_q28 * COUNTS_PER_RAD_Q20 + (1LL << 47)) >> 48;
    return (uint16_t)(int32_t)counts;
}

int bench_main(void)
{
    counter_start();
    const uint32_t calib = counter_calibrate();
    app_q_config cfg;
    if (model_preset(APP_DEFAULT_PRESET, &plant_params) != MODEL_OK ||
        model_q_init(&plant, &plant_params, 0.001, MODEL_INTEGRATOR_RK4, PHI0_RAD) != MODEL_OK ||
        app_q_config_default(&cfg) != 0 || app_q_init(&the_app, &cfg) != 0) {
        semihost_write0("m3 tick: init failed\n");
        return 1;
    }
    uint32_t rest_total = 0u, roll_total = 0u, roll_worst = 0u;
    for (uint32_t tick = 0u; tick < REST_TICKS + RELEASE_TICKS; ++tick) {
        bench_encoder_raw = encoder_raw(plant.x.phi_q28);
        __asm volatile("cpsid i" ::: "memory");
        const uint32_t t0 = ticks_now();
        app_q_control_tick(&the_app);
        const uint32_t t = ticks_since(t0);
        __asm volatile("cpsie i" ::: "memory");
        bench_uart_drain();
        if (tick < REST_TICKS) {
            rest_total += t;
            continue;
        }
        roll_total += t;
        roll_worst = t > roll_worst ? t : roll_worst;
        model_q_step(&plant, 0);
    }
    counter_write_figure("m3: fixed-point control tick at rest, mean insns ", rest_total, REST_TICKS, calib);
    counter_write_figure("m3: fixed-point control tick during the release, mean insns ", roll_total,
                 RELEASE_TICKS, calib);
    counter_write_figure("m3: fixed-point control tick during the release, max insns ", roll_worst, 1u,
                 calib);
    semihost_write0("m3: releases detected ");
    semihost_write_uint(the_app.counters.releases);
    semihost_write0(", dated back ");
    semihost_write_uint(the_app.release_lag);
    semihost_write0(" ticks, frames sent ");
    semihost_write_uint(the_app.counters.tlm_sent);
    semihost_write0(", faults 0x");
    semihost_write_hex32(the_app.faults);
    semihost_write0("\n");
    return the_app.counters.releases == 1u && the_app.faults == 0u ? 0 : 1;
}
