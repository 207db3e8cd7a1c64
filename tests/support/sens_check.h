/*
 * The forward sensitivities of ident_simulate_sens() against central
 * differences of the simulation itself. sens_check.c is compiled twice: as
 * the float32 model (sens_check) and as the float64 model (sens_check_f64,
 * the Makefile's _F64_SRCS), so that the derivative's own error can be
 * told apart from the float32 simulation's rounding. Doubles only in the
 * interface.
 */
#ifndef TESTS_SENS_CHECK_H
#define TESTS_SENS_CHECK_H

#include <stddef.h>

#define SENS_CHECK_MAX 16u

typedef struct {
    const char *preset;   /* model_preset name: the rig, structure, T, e */
    double phi0;          /* release angle, rad */
    size_t n;             /* samples at 1 ms */
    unsigned substeps;    /* RK4 steps per sample */
    double servo_Nm;      /* amplitude of servo torque pulses (0: a free release) */
    /* Effects: torques, the imbalance as -(A sin phi + B cos phi), the encoder. */
    double coulomb_Nm, band_radps, quad_Nms2, imbalance_sin_Nm, imbalance_cos_Nm;
    double offset_rad, delay_s;
    double rel_step;      /* difference step of e_j and of the effects, relative to their size */
    double breakaway_Nm;  /* stick-slip (0: none); the friction is then the running coulomb_Nm */
} sens_case;

typedef struct {
    size_t count;                        /* parameters checked: every e_j, T, the effects, the release angle */
    const char *name[SENS_CHECK_MAX];
    double error[SENS_CHECK_MAX];        /* max_i |sens - difference| / max_i |difference| */
    double size[SENS_CHECK_MAX];         /* max_i |difference|, rad per unit */
    int same_samples;                    /* ident_simulate_sens's samples are ident_simulate's, bit for bit */
} sens_report;

/* 0, or a negative error of the simulation. */
int sens_check(const sens_case *c, sens_report *out);
int sens_check_f64(const sens_case *c, sens_report *out);

#endif
