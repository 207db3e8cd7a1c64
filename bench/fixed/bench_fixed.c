/*
 * Instructions per control step on an emulated Cortex-M3 without FPU:
 * the fixed-point model, and the float32 model in soft-float beside it.
 *
 * QEMU runs the image with -icount shift=0, so virtual time advances 1 ns
 * per guest instruction, and SysTick on the core clock (CLKSOURCE = 1)
 * counts virtual time: deterministic counts, whatever the host does. The
 * ticks per instruction are calibrated with a block of NOPs, so the
 * figures do not depend on the clock QEMU gives the core. Each step is
 * timed alone (a run of float32 steps would overflow the 24-bit counter);
 * the cost of an empty timed call is subtracted.
 */
#include <stddef.h>
#include <stdint.h>

#include "fixed/model_q.h"
#include "model.h"
#include "release_hash.h"
#include "semihost.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_COUNT_MASK 0x00FFFFFFu
#define SYST_ENABLE_CORE_CLOCK 0x5u /* ENABLE | CLKSOURCE, no interrupt */

#define NOPS 20000u
#define STEPS 3000u
#define DT_S 1e-3
#define STEP_LABEL ": instructions/step mean "

static model_q_state fixed_state;
static model_q_geometry geometry;
static model_state float_state;
static model_params float_params;

static uint32_t ticks_between(uint32_t start, uint32_t end)
{
    return (start - end) & SYST_COUNT_MASK; /* SysTick counts down */
}

__attribute__((noinline)) static void nop_block(void)
{
    __asm volatile(".rept 20000\n\tnop\n\t.endr");
}

__attribute__((noinline)) static void empty_call(void *state)
{
    __asm volatile("" : : "r"(state) : "memory");
}

typedef struct {
    uint64_t sum; /* ticks over all steps, timing overhead removed */
    uint32_t min, max;
} step_ticks;

/* Ticks of one timed empty call, to subtract from each timed step. */
static uint32_t timing_overhead(void)
{
    const uint32_t t0 = SYST_CVR;
    empty_call(&fixed_state);
    return ticks_between(t0, SYST_CVR);
}

static void record(step_ticks *t, uint32_t ticks, uint32_t overhead)
{
    const uint32_t net = ticks > overhead ? ticks - overhead : 0u;
    t->sum += net;
    t->min = net < t->min ? net : t->min;
    t->max = net > t->max ? net : t->max;
}

static step_ticks time_fixed_steps(void)
{
    const uint32_t overhead = timing_overhead();
    step_ticks t = {0u, UINT32_MAX, 0u};
    for (uint32_t i = 0u; i < STEPS; ++i) {
        const uint32_t t0 = SYST_CVR;
        model_q_step(&fixed_state, 0);
        record(&t, ticks_between(t0, SYST_CVR), overhead);
    }
    return t;
}

/* model_q_evaluate alone at every state of the release (the steps untimed). */
static step_ticks time_fixed_evaluations(void)
{
    const uint32_t overhead = timing_overhead();
    step_ticks t = {0u, UINT32_MAX, 0u};
    model_q_eval ev;
    for (uint32_t i = 0u; i < STEPS; ++i) {
        model_q_step(&fixed_state, 0);
        const model_q_x *x = &fixed_state.x;
        const uint32_t t0 = SYST_CVR;
        model_q_evaluate(&fixed_state.k, x->phi_q28, x->phidot_q24, x->x1_q34, &ev);
        record(&t, ticks_between(t0, SYST_CVR), overhead);
    }
    return t;
}

static step_ticks time_float_steps(void)
{
    const uint32_t overhead = timing_overhead();
    step_ticks t = {0u, UINT32_MAX, 0u};
    for (uint32_t i = 0u; i < STEPS; ++i) {
        const uint32_t t0 = SYST_CVR;
        model_step(&float_state, REAL_C(0.0));
        record(&t, ticks_between(t0, SYST_CVR), overhead);
    }
    return t;
}

/* ticks * NOPS / calibration, with one decimal. */
static void put_instructions(uint64_t ticks, uint32_t divisor, uint32_t calibration)
{
    const uint64_t tenths =
        (ticks * NOPS * 10u + (uint64_t)calibration * divisor / 2u) / ((uint64_t)calibration * divisor);
    semihost_write_uint((uint32_t)(tenths / 10u));
    semihost_write0(".");
    semihost_write_uint((uint32_t)(tenths % 10u));
}

static void report(const char *label, const char *preset, model_integrator integrator,
                   const char *what, step_ticks t, uint32_t calibration)
{
    semihost_write0(label);
    semihost_write0(" ");
    semihost_write0(preset);
    semihost_write0(integrator == MODEL_INTEGRATOR_RK4 ? " rk4" : " euler");
    semihost_write0(what);
    put_instructions(t.sum, STEPS, calibration);
    semihost_write0(" min ");
    put_instructions(t.min, 1u, calibration);
    semihost_write0(" max ");
    put_instructions(t.max, 1u, calibration);
    semihost_write0("\n");
}

int bench_main(void)
{
    SYST_RVR = SYST_COUNT_MASK;
    SYST_CVR = 0u;
    SYST_CSR = SYST_ENABLE_CORE_CLOCK;
    uint32_t t0 = SYST_CVR;
    nop_block();
    const uint32_t calibration = ticks_between(t0, SYST_CVR) - timing_overhead();
    semihost_write0("m3: calibration ");
    semihost_write_uint(NOPS);
    semihost_write0(" NOPs = ");
    semihost_write_uint(calibration);
    semihost_write0(" SysTick ticks\n");

    for (uint32_t i = 0u; model_preset_name(i) != NULL; ++i) {
        const char *preset = model_preset_name(i);
        for (int rk4 = 0; rk4 <= 1; ++rk4) {
            const model_integrator integrator = rk4 ? MODEL_INTEGRATOR_RK4 : MODEL_INTEGRATOR_EULER;
            model_params p;
            if (model_preset(preset, &p) != MODEL_OK ||
                model_q_init(&fixed_state, &p, DT_S, integrator, release_angle(preset)) != MODEL_OK ||
                model_q_geometry_make(&fixed_state.k, &geometry) != MODEL_OK) {
                semihost_write0("m3: model_q_init failed\n");
                return 1;
            }
            report("fixed-q31", preset, integrator, STEP_LABEL, time_fixed_steps(), calibration);
        }
    }
    /* the evaluation with the geometry table, then both without it */
    model_params p;
    if (model_preset("poly5_ic1", &p) != MODEL_OK ||
        model_q_init(&fixed_state, &p, DT_S, MODEL_INTEGRATOR_RK4, REAL_C(-1.12)) != MODEL_OK ||
        model_q_geometry_make(&fixed_state.k, &geometry) != MODEL_OK) {
        semihost_write0("m3: model_q_init failed\n");
        return 1;
    }
    report("fixed-q31", "poly5_ic1", MODEL_INTEGRATOR_RK4, ": evaluation alone, instructions mean ",
           time_fixed_evaluations(), calibration);
    for (int evaluation = 0; evaluation <= 1; ++evaluation) {
        if (model_q_init(&fixed_state, &p, DT_S, MODEL_INTEGRATOR_RK4, REAL_C(-1.12)) != MODEL_OK) {
            semihost_write0("m3: model_q_init failed\n");
            return 1;
        }
        report("fixed-q31-untabulated", "poly5_ic1", MODEL_INTEGRATOR_RK4,
               evaluation ? ": evaluation alone, instructions mean " : STEP_LABEL,
               evaluation ? time_fixed_evaluations() : time_fixed_steps(), calibration);
    }
    for (int rk4 = 0; rk4 <= 1; ++rk4) {
        const model_integrator integrator = rk4 ? MODEL_INTEGRATOR_RK4 : MODEL_INTEGRATOR_EULER;
        if (model_preset("poly5_ic1", &float_params) != MODEL_OK ||
            model_init(&float_state, &float_params, DT_S, integrator, REAL_C(-1.12)) != MODEL_OK) {
            semihost_write0("m3: model_init failed\n");
            return 1;
        }
        report("float32-softfp", "poly5_ic1", integrator, STEP_LABEL, time_float_steps(), calibration);
    }
    if (release_hashes_report(&fixed_state, &geometry, DT_S, STEPS, semihost_write0) != MODEL_OK) {
        return 1;
    }
    semihost_write0("m3: sizeof(model_q_state) ");
    semihost_write_uint((uint32_t)sizeof(model_q_state));
    semihost_write0(" bytes (MODEL_Q_DELAY_CAPACITY ");
    semihost_write_uint(MODEL_Q_DELAY_CAPACITY);
    semihost_write0(")\n");
    semihost_write0("m3: sizeof(model_q_geometry) ");
    semihost_write_uint((uint32_t)sizeof(model_q_geometry));
    semihost_write0(" bytes (caller-owned, one per parameter set)\n");
    return 0;
}
