/*
 * The NIRISS convolution form of the unsteady term (eqs. 19-20), the cost
 * the paper's state-space form removes: each step evaluates
 *   J_u(t) / a(t) = integral_{t-T}^{t} sin(c (t - tau)) p(tau) dtau
 * by the trapezoidal rule over the stored reduced-rate history, and uses it
 * where the state-space model uses x1. Forward Euler on phi and phidot,
 * float32, the same aerodynamic evaluation as the model.
 */
#ifndef BENCH_CONVOLUTION_H
#define BENCH_CONVOLUTION_H

#include <stdint.h>

typedef enum {
    CONV_KERNEL_TABLE = 0,     /* sin(c j dt) tabulated once: the strongest form */
    CONV_KERNEL_RM_SIN = 1,    /* sin per sample, the project's rm_sin (rmath.h) */
    CONV_KERNEL_LIBC_SINF = 2, /* sin per sample, the C library's sinf: the
                                  straightforward transcription of eq. (19) */
} conv_kernel;

/* Taps of the dot product per step at step dt_s for preset's T (n - 1 for
 * n = T / dt history samples: the end points have sin = 0), or 0 when the
 * preset or dt is invalid. */
uint32_t conv_taps(const char *preset, double dt_s);

/* As release_run() (release_run.h), zero servo torque. */
int conv_run(const char *preset, double phi0, double dt_s, conv_kernel kernel, uint32_t steps,
             double *phi_out);

#endif
