/*
 * Residual tracing (rollsim trace): fit the paper's model, look at what it
 * leaves, try every candidate effect, keep the one the evidence supports.
 * The analysis lives in trace.c, the outputs (report.md, SVG, summary.json)
 * in trace_report.c.
 */
#ifndef HOST_SIM_IDENT_TRACE_H
#define HOST_SIM_IDENT_TRACE_H

#include <stdbool.h>
#include <stddef.h>

#include "ident/candidates.h"
#include "ident/fit.h"
#include "ident/residual.h"

/* Error of a simulated angle against the measured one over a set of runs. */
typedef struct {
    double rms_rad;
    double max_rad;
    double fit_pct;   /* 100 (1 - |y - yhat| / |y - mean(y)|), means per run */
} trace_errors;

/* The errors of the residuals res[from..to-1] (measured - simulated, per
 * run) of runs[from..to-1]: RMS and max pooled over every sample, fit %
 * the mean of the runs' fits. A non-finite residual makes max infinite. */
trace_errors trace_set_errors(const ident_run *runs, size_t from, size_t to, double **res);

typedef struct {
    candidate_kind kind;
    bool fitted;          /* the refit ran */
    oe_result oe;
    double value[CANDIDATE_MAX_PARAMS]; /* reported size, SI */
    double se[CANDIDATE_MAX_PARAMS];
    double explained;     /* share of the baseline residual energy its signature explains */
    trace_errors fit, hold;
    double delta_bic;     /* BIC(candidate) - BIC(baseline), effective sample count */
    bool at_bound;        /* the fit wanted the unphysical sign */
    bool accepted;
    const char *why;      /* verdict in words */
} trace_candidate;

typedef struct {
    size_t n_fit, n_hold;          /* runs[0 .. n_fit-1] fit, then held-out */
    const ident_run *runs;
    ident_fit_result *base;        /* the baseline identification */
    double quantum;                /* encoder count, rad */
    double noise_floor_rad;        /* quantization RMS q / sqrt(12) */
    double stiction_band_radps;    /* given to the Coulomb candidate */
    double **resid_before;         /* [run][i] measured - simulated, baseline */
    double **resid_after;
    double **sim_before, **sim_after;
    double **cl_resid;             /* equation-error C_l residual, baseline, [run][i] */
    double cl_resid_rms;
    resid_whiteness white;         /* of the baseline residual, all runs */
    resid_spectrum spectrum;
    double n_eff;                  /* effective sample count of the fit residual */
    trace_candidate cand[CANDIDATE_COUNT];
    size_t n_cand;
    int chosen;                    /* index into cand, or -1 */
    const char *effect;            /* summary "effect" */
    bool at_floor;
    double peak_hz;                /* NAN unless unexplained with a peak */
    model_params before, after;
    trace_errors fit_before, fit_after, hold_before, hold_after;
} trace_result;

/* Thresholds of the selection rule (trace.c explains them). */
#define TRACE_DBIC_MAX (-10.0)
#define TRACE_HOLD_GAIN_MIN 0.2
#define TRACE_FLOOR_FACTOR 2.0

/* Write report.md, summary.json, params files and the SVG plots into dir
 * (which exists). Returns 0 or -1 (message printed). */
int trace_write_outputs(const char *dir, const trace_result *t);

#endif
