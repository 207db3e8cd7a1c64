/*
 * Residual tracing (rollsim trace): fit the paper's model, look at what it
 * leaves, add candidate effects one at a time (forward stepwise, every kept
 * effect refitted with each new one), keep those the held-out runs support.
 * The flow lives in trace.c, the equation-error starts in trace_start.c,
 * the selection rule in trace_select.c, the outputs (report.md, SVG,
 * summary.json) in trace_report.c.
 */
#ifndef HOST_SIM_IDENT_TRACE_H
#define HOST_SIM_IDENT_TRACE_H

#include <stdbool.h>
#include <stddef.h>

#include "ident/candidates.h"
#include "ident/fit.h"
#include "ident/residual.h"
#include "ident/trace_start.h"

/* Error of a simulated angle against the measured one over a set of runs. */
typedef struct {
    double rms_rad;
    double max_rad;
    double fit_pct;   /* 100 (1 - |y - yhat| / |y - mean(y)|), means per run */
} trace_errors;

/* Leave-one-run-out cross-validation of one candidate against the model
 * without it: every run predicted by both models fitted on the others. */
typedef struct {
    bool done;
    size_t n_runs;
    size_t runs_better;   /* runs whose left-out squared error fell */
    double gain;          /* 1 - sqrt(sum SSE with / sum SSE without), left-out runs */
    double boot_lo;       /* lower 5 % bound of the mean left-out loss difference, rad^2 */
    double block_s;       /* bootstrap block length */
} trace_cv;

/* One candidate tried at one step of the selection. */
typedef struct {
    candidate_kind kind;
    size_t step;          /* 0: added to the baseline; k: to the k effects kept before */
    bool fitted;          /* the refit ran */
    oe_result oe;         /* the model with the effects kept before and this one */
    trace_effects fx;     /* its effects, every parameter fitted (or held) */
    double value[CANDIDATE_MAX_PARAMS]; /* reported size, SI */
    double se[CANDIDATE_MAX_PARAMS];
    double explained;     /* share of the step's residual energy its signature explains */
    trace_errors fit, hold;
    double hold_gain;     /* 1 - held-out RMS / the step's held-out RMS */
    double delta_bic;     /* BIC(with) - BIC(without), effective sample count: shown only */
    double size_share;    /* torque share or |value| / its plausible bound (candidates.h) */
    double e_shift;       /* how far the re-tuned e_i alone move the angle (trace_select.c) */
    double own_rad;       /* RMS change of the angle the effect itself makes, fit runs */
    bool at_bound;        /* the fit wanted the unphysical sign */
    trace_cv cv;
    bool accepted;
    const char *why;      /* verdict in words */
} trace_candidate;

#define TRACE_MAX_EVALS (OE_MAX_CANDIDATES * CANDIDATE_COUNT)
#define TRACE_MAX_PEAKS RESID_MAX_PEAKS

typedef struct {
    size_t n_fit, n_hold;          /* runs[0 .. n_fit-1] fit, then held-out */
    const ident_run *runs;
    ident_fit_result *base;        /* the baseline identification */
    double quantum;                /* encoder count, rad */
    double noise_floor_rad;        /* quantization RMS q / sqrt(12) */
    double stiction_band_radps;    /* given to the Coulomb candidate */
    double torque_scale_Nm;        /* largest |I phi'' + f_c phi' - u| of the runs */
    double **phi_s, **phidot_s;    /* smoothed angle and rate, [run][i] */
    double **resid_before;         /* [run][i] measured - simulated, baseline */
    double **resid_after;
    double **sim_before, **sim_after;
    double **cl_resid;             /* equation-error C_l residual, baseline, [run][i] */
    double cl_resid_rms;
    resid_whiteness white;         /* of the baseline residual, all runs */
    resid_spectrum spectrum;
    resid_whiteness white_after;   /* of the final model's residual (the plots) */
    resid_spectrum spectrum_after;
    candidate_kind allowed[CANDIDATE_COUNT]; /* the candidates to try */
    size_t n_allowed;
    trace_candidate eval[TRACE_MAX_EVALS]; /* every candidate tried, in order */
    size_t n_eval;
    trace_effects kept;            /* the final model's effects, in the order kept */
    size_t kept_eval[OE_MAX_CANDIDATES]; /* eval index that kept each */
    const oe_result *model_oe;     /* the final model's fit */
    oe_result polished[OE_MAX_CANDIDATES + 1u]; /* each step's model refitted (trace.c) */
    const char *effect;            /* summary "effect": the first kept, none, unexplained */
    bool at_floor;                 /* the baseline is within TRACE_FLOOR_FACTOR floors */
    bool partly_explained;
    size_t n_peaks;                /* unexplained peaks, strongest first */
    double peak_hz[TRACE_MAX_PEAKS], peak_share[TRACE_MAX_PEAKS];
    double model_hz;               /* the model's own oscillation, never a peak */
    double projected_share;        /* residual energy left off the sensitivity span */
    model_params before, after;
    trace_errors fit_before, fit_after, hold_before, hold_after;
} trace_result;

/* Thresholds of the selection rule (trace_select.c explains them). */
#define TRACE_HOLD_GAIN_MIN 0.2
#define TRACE_FLOOR_FACTOR 2.0
#define TRACE_PARTLY_FACTOR 5.0
#define TRACE_E_SHIFT_MAX 0.5
#define TRACE_OWN_FLOORS_MIN 1.0

/* Rows [run][i] of zeros for runs[0..n-1], or NULL; freed by trace_rows_free. */
double **trace_rows(const ident_run *runs, size_t n);
void trace_rows_free(double **rows, size_t n);

/* Simulate runs[from .. to-1] with p into sim[], residuals into res[]
 * (NAN after a divergence). Returns 0 or the last simulation error. */
int trace_simulate_set(const model_params *p, const ident_run *runs, size_t from, size_t to,
                       unsigned substeps, double **sim, double **res);

/* fx's parameters from its fit oe: the free ones fitted, the held ones
 * (candidate_info.held) as they were. */
void trace_fitted_effects(const oe_result *oe, trace_effects *fx);

/* Effect k of fx fitted by oe: its reported values and standard errors
 * (NAN for a held parameter). */
void trace_effect_values(const oe_result *oe, const trace_effects *fx, size_t k, double *value,
                         double *se);

/* The errors of res over runs[from .. to-1]. */
trace_errors trace_set_errors(const ident_run *runs, size_t from, size_t to, double **res);

/* Write report.md, summary.json, params files and the SVG plots into dir
 * (which exists). Returns 0 or -1 (message printed). */
int trace_write_outputs(const char *dir, const trace_result *t);

#endif
