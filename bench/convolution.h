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
    CONV_KERNEL_TABLE = 0,  /* sin(c j dt) tabulated once */
    CONV_KERNEL_SINE = 1,   /* sin evaluated per sample, as printed */
} conv_kernel;

/* As release_run() (release_run.h), zero servo torque. */
int conv_run(const char *preset, double phi0, double dt_s, conv_kernel kernel, uint32_t steps,
             double *phi_out);

#endif
