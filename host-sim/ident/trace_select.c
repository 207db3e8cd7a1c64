/*
 * The selection rule of rollsim trace.
 *
 * The residual of an output-error fit is smooth: its samples are nowhere
 * near independent (lag-1 autocorrelation near 1), so no count of samples,
 * raw or "effective", makes a likelihood test of it trustworthy: with the
 * raw count everything is significant, with N (1 - r1)/(1 + r1) nothing
 * that leaves a residual is. The rule therefore asks the user's question
 * directly, on runs the fit never saw, and judges the answer against its own
 * variability. A candidate added to the current model (the baseline, or the
 * effects kept so far, every one refitted with it and with T) is a
 * discovery when
 *  1. screen, on the user's --holdout runs:
 *     - its size is not on its physical bound (T_c, c_2, tau >= 0),
 *     - it matters: the effect itself (c's model with and without it)
 *       moves the simulated angle by at least TRACE_OWN_FLOORS_MIN
 *       quantization floors RMS; otherwise a gain is the refit of the e_i
 *       from a new start, not the effect,
 *     - its size is plausible for this rig (candidates.c gives the bounds),
 *     - it is not cancelled by a large shift of the e_i: the e_i and T
 *       re-tuned with it, alone (the effects of the step before), move the
 *       simulated angle by at most TRACE_E_SHIFT_MAX of the motion's RMS.
 *       An effect nearly collinear with the model's own parameters, e.g.
 *       the odd part of an imbalance against the stiffness e1, can grow
 *       large while a shift of the e_i undoes most of it; a real effect
 *       only gives back to the e_i what the step before had made them
 *       absorb, a small change of the motion,
 *     - the held-out RMS falls by at least TRACE_HOLD_GAIN_MIN;
 *  2. leave-one-run-out cross-validation over every run (fit and held-out):
 *     each run predicted by both models fitted on the other runs,
 *     - the pooled left-out RMS falls by at least TRACE_HOLD_GAIN_MIN,
 *     - it falls on every run (stable across runs, not carried by one),
 *     - the mean left-out loss difference (squared error without minus
 *       with, per sample) has its lower 5 % bound above zero, by a circular
 *       block bootstrap within each run whose blocks are twice the
 *       difference's correlation time (the first lag from which its
 *       autocorrelation stays below 1/e), so that the bound reflects the
 *       residual's real correlation rather than a sample count.
 * A screened candidate whose held-out gain is below that of a candidate
 * rejected only for an implausible size or e_i shift is not kept either:
 * the residual then looks most like an effect the library has at a size the
 * rig cannot have, and naming the runner-up would be a guess (a true
 * imbalance under chirp excitation, whose fit ran along the e1 valley to
 * 35 N m, was otherwise named a 1.3 mrad encoder offset).
 * The cross-validation runs only for the screened candidate with the
 * largest held-out gain (then the next, until one passes), so a step costs
 * one fit per candidate plus 2 fits per run for the one confirmed.
 */
#include "ident/trace_select.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Iterations of a cross-validation fit: it starts from the fit on the
 * --log runs, a few steps away. */
#define CV_ITERATIONS 8

void trace_oe_setup(const trace_result *t, const model_params *params, const trace_effects *fx,
                    int max_iterations, oe_setup *setup)
{
    ident_oe_setup(t->base, params, setup);
    for (size_t k = 0; k < fx->n; ++k) {
        oe_add_candidate(setup, fx->kind[k], fx->theta[k]);
        memcpy(setup->candidate_held[k], candidate_get(fx->kind[k])->held,
               sizeof setup->candidate_held[k]);
    }
    setup->stiction_band_radps = t->stiction_band_radps;
    setup->max_iterations = max_iterations;
}

void trace_fitted_effects(const oe_result *oe, trace_effects *fx)
{
    for (size_t k = 0; k < fx->n; ++k) {
        const candidate_info *info = candidate_get(fx->kind[k]);
        size_t at = oe->candidate_at[k];
        for (size_t j = 0; j < info->n_params; ++j) {
            fx->theta[k][j] = info->held[j] ? fx->theta[k][j] : oe->theta[at++];
        }
    }
}

void trace_effect_values(const oe_result *oe, const trace_effects *fx, size_t k, double *value,
                         double *se)
{
    const candidate_info *info = candidate_get(fx->kind[k]);
    const size_t np = info->n_params;
    size_t index[CANDIDATE_MAX_PARAMS], at = oe->candidate_at[k];
    for (size_t j = 0; j < np; ++j) {
        index[j] = info->held[j] ? SIZE_MAX : at++;
    }
    double cov[CANDIDATE_MAX_PARAMS * CANDIDATE_MAX_PARAMS];
    for (size_t i = 0; i < np; ++i) {
        for (size_t j = 0; j < np; ++j) {
            cov[i * np + j] = index[i] == SIZE_MAX || index[j] == SIZE_MAX
                                  ? 0.0
                                  : oe->cov[index[i] * oe->n_theta + index[j]];
        }
    }
    candidate_values(fx->kind[k], fx->theta[k], cov, value, se);
    for (size_t j = 0; j < np; ++j) {
        se[j] = info->held[j] ? (double)NAN : se[j];
    }
}

void select_size(const trace_result *t, trace_candidate *c)
{
    const candidate_info *info = candidate_get(c->kind);
    if (info->plausibility == PLAUSIBLE_ABS_VALUE) {
        c->size_share = fabs(c->value[0]) / info->plausible;
        return;
    }
    model_effects fx;
    memset(&fx, 0, sizeof fx);
    candidate_apply(c->kind, c->fx.theta[c->step], t->stiction_band_radps, &fx);
    /* A breakaway is a torque the bearing holds at rest: it counts too. */
    double worst = (double)fx.breakaway_Nm;
    for (size_t r = 0; r < t->n_fit + t->n_hold; ++r) {
        for (size_t i = 0; i < t->runs[r].n; ++i) {
            worst = fmax(worst, fabs((double)model_effect_torque(&fx, (real_t)t->phi_s[r][i],
                                                                (real_t)t->phidot_s[r][i])));
        }
    }
    c->size_share = worst / (info->plausible * t->torque_scale_Nm);
}

/* RMS over the fit runs of p's simulation less sim_ref; *motion the RMS
 * of the measured motion. 0 or -1. */
static int angle_change(const trace_result *t, const model_params *p, double **sim_ref,
                        double *rms, double *motion)
{
    double change = 0.0, spread = 0.0;
    size_t count = 0;
    for (size_t r = 0; r < t->n_fit; ++r) {
        const size_t n = t->runs[r].n;
        double *sim = malloc(n * sizeof *sim);
        if (sim == NULL || oe_simulate_released(p, &t->runs[r], t->base->substeps, sim) != 0) {
            free(sim);
            return -1;
        }
        double mean = 0.0;
        for (size_t i = 0; i < n; ++i) {
            mean += t->runs[r].phi[i] / (double)n;
        }
        for (size_t i = 0; i < n; ++i) {
            const double d = sim[i] - sim_ref[r][i], y = t->runs[r].phi[i] - mean;
            change += d * d;
            spread += y * y;
        }
        count += n;
        free(sim);
    }
    *rms = count > 0u ? sqrt(change / (double)count) : 0.0;
    *motion = count > 0u ? sqrt(spread / (double)count) : 0.0;
    return 0;
}

int select_angle_changes(const trace_result *t, const trace_model *m, trace_candidate *c,
                         double **sim_with)
{
    /* c's e_i and T with m's effects: what the re-tuned aerodynamics alone do. */
    model_params retuned = m->params;
    memcpy(retuned.e, c->oe.params.e, sizeof retuned.e);
    retuned.T_s = c->oe.params.T_s;
    /* c's model less c: what the effect itself does. */
    model_params without = c->oe.params;
    const double zero[CANDIDATE_MAX_PARAMS] = {0.0, 0.0};
    candidate_apply(c->kind, zero, t->stiction_band_radps, &without.effects);
    double shift, motion;
    if (angle_change(t, &retuned, m->sim, &shift, &motion) != 0 ||
        angle_change(t, &without, sim_with, &c->own_rad, &motion) != 0) {
        return -1;
    }
    c->e_shift = motion > 0.0 ? shift / motion : 0.0;
    return 0;
}

/* Fit setup with m's effects and, when c is given, c's, all started from
 * the fit on the --log runs (c's when given). */
static void cv_setup(const trace_result *t, const trace_model *m, const trace_candidate *c,
                     oe_setup *setup)
{
    trace_oe_setup(t, c != NULL ? &c->oe.params : &m->params, c != NULL ? &c->fx : &m->effects,
                   CV_ITERATIONS, setup);
    /* T stays where the fit on the --log runs put it: the folds judge the
     * effect, and T's profile would cost a refit per point in each. */
    setup->fit_T = false;
}

/* Fit setup on every run but `out`, predict run `out` into res[out]. */
static int predict_left_out(const trace_result *t, const oe_setup *setup, size_t out, double **sim,
                            double **res)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    ident_run others[IDENT_MAX_RUNS];
    size_t n = 0;
    for (size_t r = 0; r < n_runs; ++r) {
        if (r != out) {
            others[n++] = t->runs[r];
        }
    }
    oe_result *fit = malloc(sizeof *fit);
    int err = fit == NULL ? -1 : oe_fit(setup, others, n, fit);
    if (err == 0) {
        /* A prediction that diverges is worth no more than the wing at rest
         * at zero: its error from there on is the measured angle. */
        trace_simulate_set(&fit->params, t->runs, out, out + 1u, t->base->substeps, sim, res);
        for (size_t i = 0; i < t->runs[out].n; ++i) {
            res[out][i] = isfinite(res[out][i]) ? res[out][i] : t->runs[out].phi[i];
        }
    }
    free(fit);
    return err != 0 ? -1 : 0;
}

/* The left-out loss differences of c's fold predictions against m's. */
static void cv_statistics(const trace_result *t, const trace_model *m, double **res_with,
                          double **d, trace_candidate *c)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    size_t lens[IDENT_MAX_RUNS], block = 1u;
    double sse0 = 0.0, sse1 = 0.0;
    c->cv.runs_better = 0;
    for (size_t r = 0; r < n_runs; ++r) {
        double run0 = 0.0, run1 = 0.0;
        lens[r] = t->runs[r].n;
        for (size_t i = 0; i < lens[r]; ++i) {
            const double e0 = m->cv_res[r][i], e1 = res_with[r][i];
            d[r][i] = e0 * e0 - e1 * e1;
            run0 += e0 * e0;
            run1 += e1 * e1;
        }
        c->cv.runs_better += run1 < run0;
        sse0 += run0;
        sse1 += run1;
        const size_t tau = resid_correlation_time(d[r], lens[r]);
        block = 2u * tau > block ? 2u * tau : block;
    }
    c->cv.n_runs = n_runs;
    c->cv.gain = sse0 > 0.0 ? 1.0 - sqrt(sse1 / sse0) : 0.0;
    c->cv.block_s = (double)block * t->runs[0].dt;
    c->cv.boot_lo = resid_bootstrap_mean_lo(d, lens, n_runs, block);
    c->cv.done = true;
}

int select_cross_validate(const trace_result *t, trace_model *m, trace_candidate *c)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    double **sim = trace_rows(t->runs, n_runs), **res = trace_rows(t->runs, n_runs);
    double **d = trace_rows(t->runs, n_runs);
    if (m->cv_res == NULL) {
        m->cv_res = trace_rows(t->runs, n_runs);
    }
    int status = sim == NULL || res == NULL || d == NULL || m->cv_res == NULL ? -1 : 0;
    oe_setup setup;
    if (status == 0 && !m->cv_ready) {
        cv_setup(t, m, NULL, &setup);
        for (size_t r = 0; status == 0 && r < n_runs; ++r) {
            status = predict_left_out(t, &setup, r, sim, m->cv_res);
        }
        m->cv_ready = status == 0;
    }
    if (status == 0) {
        cv_setup(t, m, c, &setup);
        for (size_t r = 0; status == 0 && r < n_runs; ++r) {
            status = predict_left_out(t, &setup, r, sim, res);
        }
    }
    if (status == 0) {
        cv_statistics(t, m, res, d, c);
    }
    trace_rows_free(sim, n_runs);
    trace_rows_free(res, n_runs);
    trace_rows_free(d, n_runs);
    return status;
}

bool select_screen(const trace_result *t, trace_candidate *c)
{
    if (!c->fitted) {
        return false;
    }
    c->why = c->at_bound ? "rejected: the fit wants the unphysical sign (ends at zero)"
             : c->own_rad < TRACE_OWN_FLOORS_MIN * t->noise_floor_rad
                 ? "rejected: too small to matter (moves the angle less than the noise floor)"
             : c->size_share > 1.0
                 ? "rejected: a size implausible for this rig"
             : c->e_shift > TRACE_E_SHIFT_MAX
                 ? "rejected: cancelled by a large shift of the e_i (near-collinear with them)"
             : c->hold_gain < TRACE_HOLD_GAIN_MIN
                 ? "rejected: held-out error falls by less than 20 %"
                 : "screened in: physical, plausible, predicts the held-out runs";
    return !c->at_bound && c->own_rad >= TRACE_OWN_FLOORS_MIN * t->noise_floor_rad &&
           c->size_share <= 1.0 && c->e_shift <= TRACE_E_SHIFT_MAX &&
           c->hold_gain >= TRACE_HOLD_GAIN_MIN;
}

/* Screened out only for its size or for its shift of the e_i: a fit that
 * the data liked, at a size physics does not allow. */
static bool implausible(const trace_candidate *c, const trace_result *t)
{
    return c->fitted && !c->at_bound && c->own_rad >= TRACE_OWN_FLOORS_MIN * t->noise_floor_rad &&
           (c->size_share > 1.0 || c->e_shift > TRACE_E_SHIFT_MAX);
}

void select_ambiguity(const trace_result *t, trace_candidate *c, size_t n, bool *screened)
{
    double rival = -HUGE_VAL;
    for (size_t k = 0; k < n; ++k) {
        rival = implausible(&c[k], t) ? fmax(rival, c[k].hold_gain) : rival;
    }
    for (size_t k = 0; k < n; ++k) {
        if (screened[k] && c[k].hold_gain <= rival) {
            screened[k] = false;
            c[k].why = "rejected: an implausible fit of another candidate predicts the held-out "
                       "runs better (ambiguous)";
        }
    }
}

void select_judge(trace_candidate *c)
{
    const trace_cv *v = &c->cv;
    c->accepted = v->done && v->gain >= TRACE_HOLD_GAIN_MIN && v->runs_better == v->n_runs &&
                  v->boot_lo > 0.0;
    c->why = !v->done ? "rejected: the cross-validation fits failed"
             : v->gain < TRACE_HOLD_GAIN_MIN
                 ? "rejected: left-out error (every run in turn) falls by less than 20 %"
             : v->runs_better < v->n_runs ? "rejected: not better on every left-out run"
             : !(v->boot_lo > 0.0)
                 ? "rejected: left-out gain within its own variability (block bootstrap)"
                 : "kept: physical, plausible, predicts every run it was not fitted to";
}
