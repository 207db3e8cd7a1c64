/*
 * The library of candidate effects that residual tracing tries: each a
 * physical term of model_effects (model/model.h, model/measurement.h) with
 * the sign physics allows. An effect's fit parameters map onto the model's
 * fields; sizes are reported in SI units under the names of summary.json.
 *
 * The library is one const table of rows (candidates.c): a row holds the
 * effect's names, scales and plausible sizes and the hooks every user
 * calls, so a new candidate is one row plus its functions:
 *   apply       theta -> the model's effect fields (the fitted model),
 *   project     theta onto what physics allows (NULL: no constraint),
 *   unit_torque the equation-error regressors of a torque effect (NULL for
 *               a measurement effect): the effect at unit size of one
 *               regressor, whose torque enters eq. (40) linearly,
 *   from_regressors theta from the regressors' coefficients (NULL: equal),
 *   view        a measurement effect undone on a measured run (NULL for a
 *               torque effect): the angle the wing had, given theta,
 *   values      the reported quantities and standard errors (NULL: theta).
 * A parameter the simulated angle has no useful derivative for (the
 * breakaway torque: sticking is an event) is `held` in the output-error fit,
 * started from n_trials values (`trial`) or from an overlapping candidate
 * (`overlap_start`), and scanned by simulation (trace.c).
 */
#ifndef HOST_SIM_IDENT_CANDIDATES_H
#define HOST_SIM_IDENT_CANDIDATES_H

#include <stdbool.h>
#include <stddef.h>

#include "ident/run.h"
#include "model.h"

typedef enum {
    CANDIDATE_COULOMB = 0,   /* -T_c sign(phidot), stiction band fixed */
    CANDIDATE_QUADRATIC,     /* -c_2 phidot |phidot| */
    CANDIDATE_IMBALANCE,     /* -m g d sin(phi + phi_0) */
    CANDIDATE_OFFSET,        /* measured = phi + delta */
    CANDIDATE_DELAY,         /* measured = phi(t - tau) */
    CANDIDATE_STICK_SLIP,    /* -T_c sign(phidot) moving; sticks within T_B at a reversal */
    CANDIDATE_COUNT,
    CANDIDATE_NONE = CANDIDATE_COUNT,
} candidate_kind;

#define CANDIDATE_MAX_PARAMS 2u

/* What bounds a plausible size of a candidate on this rig. */
typedef enum {
    /* The effect's largest torque over the runs, as a share of the largest
     * aerodynamic roll torque q s_w b_w |C_l| the runs show. */
    PLAUSIBLE_TORQUE_SHARE,
    PLAUSIBLE_ABS_VALUE,     /* |value[0]| at most `plausible` in its unit */
} candidate_plausibility;

typedef struct {
    const char *name;        /* the summary.json "effect" value */
    const char *what;        /* one line for the report */
    size_t n_params;         /* fit parameters */
    double scale[CANDIDATE_MAX_PARAMS]; /* a typical size: fit scaling, difference steps */
    const char *value_name[CANDIDATE_MAX_PARAMS]; /* reported quantities (SI unit in the name) */
    candidate_plausibility plausibility;
    double plausible;        /* the bound of `plausibility` (candidates.c says why) */
    /* Measurement effects: the start's grid over theta[0] (lo, step, hi). */
    double grid_lo, grid_step, grid_hi;
    size_t n_regressors;     /* unit_torque regressors, <= n_params */
    void (*apply)(const double *theta, double stiction_band, model_effects *fx);
    void (*project)(double *theta);
    void (*unit_torque)(size_t j, double stiction_band, model_effects *unit);
    void (*from_regressors)(const double *coef, double *theta);
    /* Fill out (a view of in; phi_buf[in->n] may carry its angle) as in
     * would be without the effect; out->n may be shorter. */
    void (*view)(const double *theta, const ident_run *in, double *phi_buf, ident_run *out);
    void (*values)(const double *theta, const double *cov, double *value, double *se);
    bool held[CANDIDATE_MAX_PARAMS];
    size_t n_trials;
    void (*trial)(size_t k, double *theta);  /* the held parameters of trial k */
    /* When a candidate of the same step that sets the same model field was
     * fitted (smooth Coulomb for stick-slip), the start instead: each
     * parameter this multiple of that one's value, then scanned from half
     * to twice it (0: always the trials). */
    double overlap_start[CANDIDATE_MAX_PARAMS];
} candidate_info;

const candidate_info *candidate_get(candidate_kind kind);

/* The kind called name, or CANDIDATE_NONE. */
candidate_kind candidate_by_name(const char *name);

/*
 * Put the effect with fit parameters theta into fx (the other fields are
 * left alone), projected onto what physics allows (T_c, c_2, tau >= 0);
 * stiction_band is the band given to Coulomb friction.
 */
void candidate_apply(candidate_kind kind, const double *theta, double stiction_band,
                     model_effects *fx);

/* The projection of candidate_apply, on theta itself. */
void candidate_project(candidate_kind kind, double *theta);

/* True when theta sits on a physical bound (the data asked for the wrong sign). */
bool candidate_at_bound(candidate_kind kind, const double *theta);

/* Reported quantities: their number, names (SI units in the name). */
size_t candidate_value_count(candidate_kind kind);
const char *candidate_value_name(candidate_kind kind, size_t i);

/*
 * The reported quantities and their standard errors from theta and its
 * covariance (row-major n_params x n_params), by the delta method.
 */
void candidate_values(candidate_kind kind, const double *theta, const double *cov, double *value,
                      double *se);

/* True when a and b set a field of model_effects in common (smooth Coulomb
 * and stick-slip friction: one model cannot hold both). */
bool candidate_overlaps(candidate_kind a, candidate_kind b);

#endif
