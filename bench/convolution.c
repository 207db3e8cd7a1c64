#include "convolution.h"

#include <math.h>
#include <stdlib.h>

#include "model.h"
#include "rmath.h"

#define CONV_ENOMEM (-100)

typedef struct {
    real_t *history; /* p at steps k, k-1, ..., ring of n samples */
    real_t *kernel;  /* sin(c j dt), j = 0 .. n-1 */
    uint32_t n;
    uint32_t newest;
} conv_memory;

/* One loop per kernel, each the plain transcription: no test of the kernel
 * inside the loop of taps. */

/* sum_{j=1}^{n-1} sin(c j dt) p(t - j dt) with the kernel tabulated. */
static real_t dot_tabulated(const conv_memory *m)
{
    real_t sum = REAL_C(0.0);
    uint32_t at = m->newest;
    for (uint32_t j = 1u; j < m->n; ++j) {
        at = at == 0u ? m->n - 1u : at - 1u;
        sum += m->kernel[j] * m->history[at];
    }
    return sum;
}

/* The same sum with the kernel's sine evaluated per sample. */
static real_t dot_per_sample(const conv_memory *m, real_t c, real_t dt, float (*sine)(float))
{
    real_t sum = REAL_C(0.0);
    uint32_t at = m->newest;
    for (uint32_t j = 1u; j < m->n; ++j) {
        at = at == 0u ? m->n - 1u : at - 1u;
        sum += sine(c * (real_t)j * dt) * m->history[at];
    }
    return sum;
}

/* dt times the sum: the trapezoidal rule, whose end points have sin = 0. */
static real_t unsteady_integral(const conv_memory *m, real_t c, real_t dt, conv_kernel kernel)
{
    switch (kernel) {
    case CONV_KERNEL_TABLE: return dot_tabulated(m) * dt;
    case CONV_KERNEL_RM_SIN: return dot_per_sample(m, c, dt, rm_sin) * dt;
    default: return dot_per_sample(m, c, dt, sinf) * dt;
    }
}

/* The model's derived constants for preset at dt_s (model_init validates). */
static int derived_constants(const char *preset, double phi0, double dt_s, model_params *p,
                             model_consts *k)
{
    int err = model_preset(preset, p);
    if (err != MODEL_OK) {
        return err;
    }
    model_state *s = malloc(sizeof *s); /* holds the delay line: not on the stack */
    if (s == NULL) {
        return CONV_ENOMEM;
    }
    err = model_init(s, p, dt_s, MODEL_INTEGRATOR_EULER, (real_t)phi0);
    if (err == MODEL_OK) {
        *k = s->k;
    }
    free(s);
    return err;
}

uint32_t conv_taps(const char *preset, double dt_s)
{
    model_params p;
    model_consts k;
    return derived_constants(preset, 0.0, dt_s, &p, &k) == MODEL_OK ? k.delay_steps - 1u : 0u;
}

int conv_run(const char *preset, double phi0, double dt_s, conv_kernel kernel, uint32_t steps,
             double *phi_out)
{
    model_params p;
    model_consts k;
    const int err = derived_constants(preset, phi0, dt_s, &p, &k);
    if (err != MODEL_OK) {
        return err;
    }
    conv_memory m = {calloc(k.delay_steps, sizeof(real_t)), malloc(k.delay_steps * sizeof(real_t)),
                     k.delay_steps, 0u};
    if (m.history == NULL || m.kernel == NULL) {
        free(m.history);
        free(m.kernel);
        return CONV_ENOMEM;
    }
    for (uint32_t j = 0u; j < m.n; ++j) {
        m.kernel[j] = rm_sin(k.c * (real_t)j * k.dt);
    }
    real_t phi = (real_t)phi0;
    real_t phidot = REAL_C(0.0);
    phi_out[0] = phi0;
    for (uint32_t step = 1u; step <= steps; ++step) {
        const real_t x1 = unsteady_integral(&m, k.c, k.dt, kernel);
        model_eval ev;
        model_evaluate_prepared(&p, &k.aero, phi, phidot, x1, &ev);
        const real_t phiddot = k.Q * ev.cl - k.b * phidot;
        phi += k.dt * phidot;
        phidot += k.dt * phiddot;
        m.newest = (m.newest + 1u) % m.n;
        m.history[m.newest] = p.rig.l_ref_s * phidot;
        phi_out[step] = (double)phi;
    }
    free(m.history);
    free(m.kernel);
    return MODEL_OK;
}
