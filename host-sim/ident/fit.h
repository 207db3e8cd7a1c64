/*
 * The whole identification of the paper's model from a set of runs, shared
 * by `rollsim identify` and `rollsim trace`: derivative window, T sweep
 * and equation-error e_i (with their spread across runs and the C_l bound of
 * eq. 49), the integrator step check, then the output-error refinement.
 */
#ifndef HOST_SIM_IDENT_FIT_H
#define HOST_SIM_IDENT_FIT_H

#include <stdbool.h>
#include <stddef.h>

#include "ident/eqerr.h"
#include "ident/outerr.h"
#include "ident/run.h"
#include "model.h"

#define IDENT_MAX_SWEEP 512u
#define IDENT_MAX_RUNS 32u
#define IDENT_ERR_LEN 256
/* Stiction band given to a Coulomb friction candidate unless told, rad/s. */
#define IDENT_STICTION_BAND_RADPS 0.05

typedef struct {
    model_cl_form form;
    uint32_t order;
    double t_min, t_step, t_max; /* T grid, s; multiples of the sample step */
    size_t sg_half;              /* 0: the smallest window that meets IDENT_PHIDDOT_NOISE */
    double cl_window_s;          /* averaging window of eq. (40) in the fit */
    bool refine;                 /* output-error refinement */
    bool spread;                 /* fit each run alone too (the paper's error bounds) */
    int max_iterations;
} ident_options;

/* The noise on phi'' that chooses the derivative window, rad/s^2: C_l noise
 * of 1.8e-4, a ninth of the paper's bound Delta = 0.001645 (eq. 49). */
#define IDENT_PHIDDOT_NOISE 5.0

void ident_options_default(ident_options *o);

typedef struct {
    size_t sg_half;
    double phiddot_noise;   /* quantization noise on phi'' with that window, rad/s^2 */
    size_t cl_window;       /* samples */
    size_t n_sweep;
    eqerr_sweep_point sweep[IDENT_MAX_SWEEP];
    model_params eq;        /* equation-error model, with the X_vb envelope */
    ls_result eqfit;
    size_t eqfit_rows;      /* rows of the equation-error system */
    bool has_spread;        /* two runs or more, each fitted alone */
    double T_spread;        /* max |T_run - T|, s */
    double e_spread[MODEL_MAX_COEFFS]; /* max |e_run - e| */
    double cl_bound;        /* max |C_l - C_l fitted|, pointwise eq. (40): eq. (49)'s Delta */
    double cl_rms;
    unsigned substeps;      /* RK4 steps per sample for simulation */
    double step_error_counts; /* max change of the simulated angle when halving it, counts */
    bool refined;
    oe_result oe;
    model_params final;     /* refined (or equation-error) model */
} ident_fit_result;

/*
 * Identify from runs (all at the same sample step) for rig. Returns 0, or
 * -1 with err saying why.
 */
int ident_fit(const ident_run *runs, size_t n_runs, const model_rig *rig, const ident_options *o,
              ident_fit_result *res, char err[IDENT_ERR_LEN]);

/*
 * RK4 steps per sample of run for simulating p: doubled from 1 until
 * doubling again changes the simulated angle by less than half an encoder
 * count (quantum, rad), at most 16. *step_error_counts gets that change
 * (INFINITY when p cannot be simulated on run).
 */
unsigned ident_substeps(const model_params *p, const ident_run *run, double quantum,
                        double *step_error_counts);

/* Output-error setup that starts at model `start` with the scales of the
 * equation-error fit of res, without candidates (oe_add_candidate adds them). */
void ident_oe_setup(const ident_fit_result *res, const model_params *start, oe_setup *setup);

/* Parse "linear", "polyN", "staticN" into o; 0 or -1. */
int ident_parse_structure(const char *text, ident_options *o);

/* Parse "MIN:STEP:MAX" into o; 0 or -1. */
int ident_parse_grid(const char *text, ident_options *o);

#endif
