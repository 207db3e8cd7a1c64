/*
 * The model at a coarse step against the same parameters at a fine step
 * that divides T (the plain delay line, no interpolation), for the tests of
 * a delay between samples. Built twice like trajectory.c: delay_run_error
 * (the float32 model) and delay_run_error_f64 (the float64 model, the
 * Makefile's _F64_SRCS).
 */
#ifndef TESTS_DELAY_RUN_H
#define TESTS_DELAY_RUN_H

#include <stddef.h>

/*
 * Release poly5_ic1 with delay T_s from -1.12 rad, RK4, no torque, at
 * coarse_dt and at coarse_dt / ratio; err[k] = phi(coarse) - phi(fine),
 * rad, after coarse step k + 1, k < n; *fraction = the coarse step's
 * delay_fraction. Returns 0, or -1 when either model refuses its step or T
 * is not whole at the fine one.
 */
int delay_run_error(double T_s, double coarse_dt, unsigned ratio, size_t n, double *err,
                    double *fraction);
int delay_run_error_f64(double T_s, double coarse_dt, unsigned ratio, size_t n, double *err,
                        double *fraction);

#endif
