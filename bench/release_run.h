/*
 * One release of a preset, run in the model's precision and reported in
 * double. release_run.c is compiled twice: as the float32 model
 * (release_run) and as the float64 model (release_run_f64, the Makefile's
 * _F64_SRCS renaming), so one program can compare the two precisions.
 */
#ifndef BENCH_RELEASE_RUN_H
#define BENCH_RELEASE_RUN_H

#include <stdint.h>

/* The paper's release angle for a preset: -1.12 rad for *_ic1, -0.89 for *_ic2. */
double release_angle(const char *preset);
double release_angle_f64(const char *preset);

/*
 * Release preset from phi0 at rest, zero servo torque, integrator 0 (Euler)
 * or 1 (RK4) at step dt_s; phi_out[k] = phi after k steps, k = 0 .. steps.
 * Returns 0, a negative enum model_error, or -100 when out of memory.
 */
int release_run(const char *preset, double phi0, double dt_s, int integrator, uint32_t steps,
                double *phi_out);
int release_run_f64(const char *preset, double phi0, double dt_s, int integrator, uint32_t steps,
                    double *phi_out);

/* model_evaluate() of a preset at one state, every output in double. */
typedef struct {
    double alpha_rad, d_rad, xs_r, xs_l, xvb_r, xvb_l, cl;
} release_eval;
int release_evaluate(const char *preset, double phi, double phidot, double x1, release_eval *out);
int release_evaluate_f64(const char *preset, double phi, double phidot, double x1,
                         release_eval *out);

#endif
