/*
 * Output-error refinement: Levenberg-Marquardt on the simulated roll angle
 * (measured minus simulated, every sample of every run), from the
 * equation-error fit. The parameters are the e_i and, optionally, one
 * candidate effect; T, the structure and the rig stay as given. The
 * Jacobian is by forward differences, each column one simulation per run.
 */
#ifndef HOST_SIM_IDENT_OUTERR_H
#define HOST_SIM_IDENT_OUTERR_H

#include <stddef.h>

#include "ident/candidates.h"
#include "ident/linalg.h"
#include "ident/run.h"
#include "model.h"

typedef struct {
    model_params start;     /* structure, rig, T, e to start from, effects held fixed */
    double e_scale[MODEL_MAX_COEFFS]; /* typical size of each e (scaling, steps), > 0 */
    candidate_kind candidate;         /* CANDIDATE_NONE: the e only */
    double candidate_start[CANDIDATE_MAX_PARAMS];
    double stiction_band_radps;
    unsigned substeps;      /* RK4 steps per sample */
    int max_iterations;
} oe_setup;

typedef struct {
    size_t n_theta;                    /* e count + candidate params */
    double theta[LS_MAX_P];
    double cov[LS_MAX_P * LS_MAX_P];
    double se[LS_MAX_P];
    double sse;                        /* sum of squared angle errors, rad^2 */
    size_t n_samples;
    int iterations;
    int simulations;
    model_params params;               /* the fitted model */
} oe_result;

/* The model of theta under setup. */
void oe_params(const oe_setup *setup, const double *theta, model_params *p);

/*
 * Simulate run from its measured release angle (less the encoder offset of
 * p) into sim[run->n]. Returns 0 or the error of ident_simulate().
 */
int oe_simulate(const model_params *p, const ident_run *run, unsigned substeps, double *sim);

/* Fit. Returns 0, or a negative error (model, simulation, or enum ls_error)
 * when even the start cannot be simulated or the Jacobian is rank deficient. */
int oe_fit(const oe_setup *setup, const ident_run *runs, size_t n_runs, oe_result *out);

#endif
