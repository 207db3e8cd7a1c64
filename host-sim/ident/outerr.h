/*
 * Output-error refinement: Levenberg-Marquardt on the simulated roll angle
 * (measured minus simulated, every sample of every run), from the
 * equation-error fit. The parameters are the e_i and the parameters of up
 * to OE_MAX_CANDIDATES candidate effects fitted together, and each run's
 * release angle (outerr.c); the structure and the rig stay as given, T too
 * unless fit_T, when T is fitted by its profile on the simulation step's
 * grid with the interval where the cost stays within its noise
 * (docs/identification.md). The Jacobian is by forward sensitivities
 * (ident_simulate_sens).
 */
#ifndef HOST_SIM_IDENT_OUTERR_H
#define HOST_SIM_IDENT_OUTERR_H

#include <stdbool.h>
#include <stddef.h>

#include "ident/candidates.h"
#include "ident/linalg.h"
#include "ident/run.h"
#include "model.h"

/* Candidate effects one fit can hold. */
#define OE_MAX_CANDIDATES 3u

typedef struct {
    model_params start;     /* structure, rig, T, e to start from, effects held fixed */
    double e_scale[MODEL_MAX_COEFFS]; /* typical size of each e (scaling, steps), > 0 */
    size_t n_candidates;              /* 0: the e only */
    candidate_kind candidates[OE_MAX_CANDIDATES]; /* distinct kinds */
    double candidate_start[OE_MAX_CANDIDATES][CANDIDATE_MAX_PARAMS];
    /* Held at its start, out of theta and cov (a parameter without a useful
     * sensitivity, which the caller grids by simulation). */
    bool candidate_held[OE_MAX_CANDIDATES][CANDIDATE_MAX_PARAMS];
    bool fit_T;             /* T free in [T_min_s, T_max_s]; false: start.T_s held */
    double T_min_s, T_max_s;
    double stiction_band_radps;
    unsigned substeps;      /* RK4 steps per sample */
    int max_iterations;     /* 0: the start only evaluated (T too, even with fit_T) */
} oe_setup;

typedef struct {
    size_t n_theta;                    /* e count + every candidate's free params (T is apart) */
    size_t candidate_at[OE_MAX_CANDIDATES]; /* theta index of candidate k's first free param */
    double theta[LS_MAX_P];
    double cov[LS_MAX_P * LS_MAX_P];
    double se[LS_MAX_P];
    double sse;                        /* sum of squared angle errors, rad^2 */
    size_t n_samples;
    int iterations;
    int simulations;
    double T_s;                        /* T of the fit (start.T_s unless fit_T) */
    double T_lo_s, T_hi_s;             /* interval of T within the cost's noise (outerr.c) */
    const char *T_warning;             /* NULL, or why T is not to be trusted (static text) */
    model_params params;               /* the fitted model */
} oe_result;

/* Append candidate kind with start parameters theta0 (CANDIDATE_MAX_PARAMS
 * values, those past its count ignored), none held. Returns 0, or LS_ESHAPE
 * when the list is full or kind is already in it or not a candidate. */
int oe_add_candidate(oe_setup *setup, candidate_kind kind, const double *theta0);

/* The model of theta under setup. */
void oe_params(const oe_setup *setup, const double *theta, model_params *p);

/*
 * Simulate run from its measured release angle (less the encoder offset of
 * p) into sim[run->n]. Returns 0 or the error of ident_simulate().
 */
int oe_simulate(const model_params *p, const ident_run *run, unsigned substeps, double *sim);

/*
 * oe_simulate with the release angle fitted to the run (Gauss-Newton on
 * it alone, from the measured one), as oe_fit fits it: the log gives it only
 * to an encoder count. The prediction of a run, fitted or held out, for
 * residuals consistent with oe_fit's. Returns 0 or the error of
 * ident_simulate().
 */
int oe_simulate_released(const model_params *p, const ident_run *run, unsigned substeps,
                         double *sim);

/* Fit. Returns 0, or a negative error (model, simulation, or enum ls_error)
 * when even the start cannot be simulated or the Jacobian is rank deficient. */
int oe_fit(const oe_setup *setup, const ident_run *runs, size_t n_runs, oe_result *out);

#endif
