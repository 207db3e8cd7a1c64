/*
 * Trajectories of the model library, recorded for the cross-checks.
 * trajectory.c is compiled twice: as the float32 model (trajectory_run)
 * and as the float64 model (trajectory_run_f64, the Makefile's _F64_SRCS),
 * so one test can hold both. The interface uses double only, which means
 * the same in either build.
 */
#ifndef TESTS_TRAJECTORY_H
#define TESTS_TRAJECTORY_H

#include <stddef.h>

typedef struct {
    size_t n;       /* rows: t = 0, dt, ..., (n - 1) dt */
    double dt;
    double T;       /* the preset's delay, s */
    double c;       /* pi / T */
    double *phi;
    double *phidot;
    double *p;      /* reduced rate l_ref phidot */
    double *x1;
    double *xvb_r;
    double *xvb_l;
    double *cl;
    double *a;      /* 1.65 / tan(alpha), the gain of J_u = a x1 */
    unsigned flags; /* OR of the evaluation flags over the run */
} trajectory;

/* Arrays for n rows; 0 or -1. */
int trajectory_alloc(trajectory *tr, size_t n);
void trajectory_free(trajectory *tr);

/*
 * Release preset from rest at phi0 and record tr->n rows at step dt with
 * integrator 0 (Euler) or 1 (RK4) and zero torque. Returns 0 or the
 * model's negative error code.
 */
int trajectory_run(const char *preset, double phi0, double dt, int integrator, trajectory *tr);
int trajectory_run_f64(const char *preset, double phi0, double dt, int integrator,
                       trajectory *tr);

#endif
