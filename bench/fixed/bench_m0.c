/*
 * The fixed-point model alone on an emulated Cortex-M0 (QEMU microbit,
 * nRF51822: no hardware divide, no 32x32->64 multiply, so every long
 * product is a libgcc routine). Two jobs, chosen by the command line:
 * - "hash": every preset's 3 s release, both integrators, folded into the
 *   release hashes of bench/fixed/release_hash.c, to compare bit for bit
 *   with the host (tests/test_fixed_m3.sh);
 * - "count": 20 RK4 and Euler steps and evaluations of poly5_ic1 from its
 *   release, each between two marker calls, for bench/fixed/count-m0.sh
 *   to count exactly from QEMU's instruction log (the nRF51 has no
 *   SysTick to time them with).
 */
#include <stddef.h>
#include <string.h>

#include "fixed/model_q.h"
#include "release_hash.h"
#include "semihost.h"

#define DT_S 1e-3
#define HASH_STEPS 3000u
#define COUNTED_STEPS 20u

static model_q_state state;
static model_q_geometry geometry;

/* The markers the counting script looks for: one call before and one
 * after each counted piece of work, never inlined. */
__attribute__((noinline)) void count_begin(void)
{
    __asm volatile("" ::: "memory");
}

__attribute__((noinline)) void count_end(void)
{
    __asm volatile("" ::: "memory");
}

static int hashes(void)
{
    return release_hashes_report(&state, &geometry, DT_S, HASH_STEPS, semihost_write0) == MODEL_OK ? 0 : 1;
}

static int count_steps(model_integrator integrator)
{
    model_params p;
    if (model_preset("poly5_ic1", &p) != MODEL_OK ||
        model_q_init(&state, &p, DT_S, integrator, release_angle("poly5_ic1")) != MODEL_OK ||
        model_q_geometry_make(&state.k, &geometry) != MODEL_OK) {
        return 1;
    }
    semihost_write0(integrator == MODEL_INTEGRATOR_RK4 ? "count rk4\n" : "count euler\n");
    for (uint32_t i = 0u; i < COUNTED_STEPS; ++i) {
        count_begin();
        model_q_step(&state, 0);
        count_end();
    }
    semihost_write0("count evaluation\n");
    model_q_eval ev;
    for (uint32_t i = 0u; i < COUNTED_STEPS; ++i) {
        model_q_step(&state, 0);
        const model_q_x *x = &state.x;
        count_begin();
        model_q_evaluate(&state.k, x->phi_q28, x->phidot_q24, x->x1_q34, &ev);
        count_end();
    }
    return 0;
}

int bench_main(void)
{
    char cmdline[32];
    if (semihost_cmdline(cmdline, sizeof cmdline) != 0) {
        return 2;
    }
    const char *job = strrchr(cmdline, ' ') != NULL ? strrchr(cmdline, ' ') + 1 : cmdline;
    if (strcmp(job, "hash") == 0) {
        return hashes();
    }
    if (strcmp(job, "count") == 0) {
        count_begin(); /* the empty window: the markers' own cost */
        count_end();
        return count_steps(MODEL_INTEGRATOR_EULER) || count_steps(MODEL_INTEGRATOR_RK4);
    }
    semihost_write0("bench_m0: give hash or count\n");
    return 2;
}
