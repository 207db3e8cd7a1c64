/*
 * Instructions per model step on the emulated Cortex-M4F (counter.h).
 * Each count is the loop total minus the same loop around an empty call,
 * divided by the number of steps.
 */
#include <stdint.h>
#include <string.h>

#include "counter.h"
#include "model.h"
#include "semihost.h"

#define STEPS 3000u
#define DT_S 0.001
#define STACK_PAINT 0xA5A5A5A5u

extern uint32_t _stack_limit;

__attribute__((noinline)) static void empty_step(model_state *s, real_t u)
{
    __asm volatile("" : : "r"(s), "r"(u) : "memory");
}

static model_state state;
static model_params params;

typedef void (*step_fn)(model_state *, real_t);

static uint32_t run_steps(step_fn step, uint32_t n)
{
    const uint32_t t0 = ticks_now();
    for (uint32_t i = 0u; i < n; ++i) {
        step(&state, REAL_C(0.0));
    }
    return ticks_since(t0);
}

static uintptr_t stack_pointer(void)
{
    uintptr_t sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

/* Paint the free stack below the caller's frame; return the painted top. */
__attribute__((noinline)) static uintptr_t paint_stack(void)
{
    uint32_t *top = (uint32_t *)(stack_pointer() - 64u);
    for (uint32_t *w = &_stack_limit; w < top; ++w) {
        *w = STACK_PAINT;
    }
    return (uintptr_t)top;
}

static uintptr_t lowest_touched(void)
{
    const uint32_t *w = &_stack_limit;
    while (*w == STACK_PAINT) {
        ++w;
    }
    return (uintptr_t)w;
}

static int measure(const char *preset, model_integrator integrator, uint32_t calib,
                   uint32_t *stack_bytes)
{
    if (model_preset(preset, &params) != MODEL_OK) {
        return -1;
    }
    /* Release angles of the paper's two initial conditions. */
    const real_t phi0 = preset[strlen(preset) - 1u] == '1' ? REAL_C(-1.12) : REAL_C(-0.89);
    if (model_init(&state, &params, DT_S, integrator, phi0) != MODEL_OK) {
        return -1;
    }
    const uint32_t empty = run_steps(empty_step, STEPS);
    paint_stack();
    const uintptr_t sp_at_call = stack_pointer();
    uint32_t worst = 0u;
    for (uint32_t i = 0u; i < STEPS; ++i) {
        const uint32_t t0 = ticks_now();
        model_step(&state, REAL_C(0.0));
        const uint32_t t = ticks_since(t0);
        worst = t > worst ? t : worst;
    }
    const uintptr_t low = lowest_touched();
    *stack_bytes = (uint32_t)(sp_at_call - low);
    if (model_init(&state, &params, DT_S, integrator, phi0) != MODEL_OK) {
        return -1;
    }
    const uint32_t loop = run_steps(model_step, STEPS);
    /* The evaluation alone, at the states of the same release: each call
     * timed, less the mean cost of an empty timed pair. */
    if (model_init(&state, &params, DT_S, integrator, phi0) != MODEL_OK) {
        return -1;
    }
    uint32_t pair = 0u;
    uint32_t eval = 0u;
    model_eval scratch;
    for (uint32_t i = 0u; i < STEPS; ++i) {
        uint32_t t0 = ticks_now();
        pair += ticks_since(t0);
        t0 = ticks_now();
        model_evaluate_prepared(&params, &state.k.aero, state.x.phi, state.x.phidot, state.x.x1,
                                &scratch);
        eval += ticks_since(t0);
        model_step(&state, REAL_C(0.0));
    }
    semihost_write("board: ");
    semihost_write(preset);
    semihost_write(integrator == MODEL_INTEGRATOR_EULER ? " euler" : " rk4");
    semihost_write(" insns/step mean ");
    counter_write_insns(loop - empty, STEPS, calib);
    semihost_write(" (evaluation alone ");
    counter_write_insns(eval - pair, STEPS, calib);
    semihost_write(") max ");
    counter_write_insns(worst, 1u, calib);
    semihost_write(" stack ");
    semihost_write_u32(*stack_bytes);
    semihost_write("\n");
    return 0;
}

int bench_main(void)
{
    counter_start();
    const uint32_t calib = counter_calibrate();
    uint32_t worst_stack = 0u;
    for (uint32_t i = 0u; model_preset_name(i) != NULL; ++i) {
        for (uint32_t k = 0u; k < 2u; ++k) {
            uint32_t stack = 0u;
            const model_integrator integ = k == 0u ? MODEL_INTEGRATOR_EULER : MODEL_INTEGRATOR_RK4;
            if (measure(model_preset_name(i), integ, calib, &stack) != 0) {
                semihost_write("board: model_init failed\n");
                return 1;
            }
            worst_stack = stack > worst_stack ? stack : worst_stack;
        }
    }
    semihost_write("board: sizeof(model_state) ");
    semihost_write_u32((uint32_t)sizeof(model_state));
    semihost_write(" bytes, delay line ");
    semihost_write_u32((uint32_t)sizeof(model_delay_line));
    semihost_write(" bytes (MODEL_DELAY_CAPACITY ");
    semihost_write_u32(MODEL_DELAY_CAPACITY);
    semihost_write(")\nboard: measured stack of model_step ");
    semihost_write_u32(worst_stack);
    semihost_write(" bytes (painted high-water mark)\n");
    return 0;
}
