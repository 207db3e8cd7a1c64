/*
 * Where a trace refit starts: the equation-error fit (eq. 40) of the model
 * with its kept effects held at their sizes and one candidate added, T swept
 * again, so that the output-error fit does not first have to unlearn what
 * the e_i absorbed of the new effect.
 */
#ifndef HOST_SIM_IDENT_TRACE_START_H
#define HOST_SIM_IDENT_TRACE_START_H

#include <stddef.h>

#include "ident/candidates.h"
#include "ident/fit.h"

/* A set of candidate effects with their fit parameters (trace's model). */
typedef struct {
    size_t n;
    candidate_kind kind[OE_MAX_CANDIDATES];
    double theta[OE_MAX_CANDIDATES][CANDIDATE_MAX_PARAMS];
} trace_effects;

/* What the start needs of the identification: its runs, derivative window,
 * averaging window and T grid. */
typedef struct {
    const ident_fit_result *base;
    const ident_run *runs;
    size_t n_fit;
    double stiction_band_radps;
} trace_start_ctx;

/*
 * Start for the model `current` (its kept effects `kept`) with candidate
 * `add`: the e_i and T of the equation-error fit into *start (the kept
 * effects and the added one applied), the added candidate's parameters into
 * theta_add. Torque effects enter eq. (40) as regressors (candidate_info's
 * unit_torque); a measurement effect is found by its grid over theta[0],
 * each point the runs seen through its view. Returns 0 or -1 (out of memory,
 * or a run too short for the derivative window).
 */
int trace_start(const trace_start_ctx *ctx, const model_params *current, const trace_effects *kept,
                candidate_kind add, model_params *start, double theta_add[CANDIDATE_MAX_PARAMS]);

#endif
