/*
 * rollsim trace: fit the paper's model on the --log runs, simulate every
 * run, analyse the residual, then forward stepwise selection: at each step
 * every candidate not yet kept is added to the current model and all of it
 * (the e_i, T and every kept effect with the new one) is refitted by output
 * error; the rule of trace_select.c decides whether the best one is a
 * discovery; selection stops when none is, or when the model is at the
 * noise floor, or when OE_MAX_CANDIDATES effects are kept.
 *
 * Outcome: `effect` names the first kept effect; with none kept it is
 * `none` when the baseline residual (fit and held-out) is within
 * TRACE_FLOOR_FACTOR quantization floors q / sqrt(12), `unexplained`
 * otherwise. The result is `partly explained` when effects were kept but
 * the model's residual stays above TRACE_PARTLY_FACTOR floors. For
 * `unexplained` and `partly explained` the residual is first projected off
 * the span of the model's parameter sensitivities (what re-tuning the e_i,
 * T and the kept effects could produce), and the strongest peaks of what
 * is left are reported with their share of the residual energy; the
 * model's own oscillation frequency is never one of them.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "commands.h"
#include "ident/cli.h"
#include "ident/logs.h"
#include "ident/sim.h"
#include "ident/trace.h"
#include "ident/trace_select.h"

#define CMD "rollsim trace"
#define CANDIDATE_ITERATIONS 12
/* The model of a step refitted from its candidate's fit, T free: at most
 * this many fits of as many iterations, until a fit gains less than
 * POLISH_GAIN_MIN of the SSE (polish() says why). */
#define POLISH_ROUNDS 3
#define POLISH_ITERATIONS 30
#define POLISH_GAIN_MIN 1e-3
/* Iterations of the fit of each trial of a held parameter (T held). */
#define TRIAL_ITERATIONS 3
/* The scan of a held parameter (scan_held): points (odd: the middle one is
 * the value scanned around), and the relative SSE difference within which
 * two points tie (the lower value kept). */
#define SCAN_POINTS 49u
#define SCAN_TIE 1e-9
/* Step of the signature (sensitivity) of a candidate, relative to its scale. */
#define SIGNATURE_STEP 0.01
/* Step of the e_i sensitivities of the peak projection, relative to their scale. */
#define SENSITIVITY_STEP 1e-3
/* Welch segment, samples, and the lowest frequency a peak may have, Hz. */
#define SPECTRUM_SEGMENT 1024u
#define SPECTRUM_MIN_HZ 0.5
/* A residual peak where the model's own simulated angle has at least this
 * share of its peak spectral density is at a frequency the model produces
 * (its roll oscillation, which drifts with the amplitude, and its band),
 * never one "nothing in the model produces". */
#define MODEL_BAND_SHARE 0.01
/* A peak holding less of the residual energy than this is not worth naming. */
#define PEAK_SHARE_MIN 0.01

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rollsim trace --log FILE [--log FILE ...] --holdout FILE [--holdout FILE ...]\n"
            "         --out DIR [--structure linear|polyN|staticN] [--t-grid MIN:STEP:MAX]\n"
            "         [--candidates NAME,NAME,...] [--stiction-band RADPS]\n"
            "Fits on the --log runs, judges on the --holdout runs and by leaving each run out\n"
            "in turn; adds candidate effects one at a time (up to 3). Candidates (default\n"
            "all): coulomb_friction, quadratic_damping, gravity_imbalance, encoder_offset,\n"
            "measurement_delay, stick_slip_friction. Writes DIR/report.md, DIR/summary.json,\n"
            "the SVG plots and DIR/params_before.txt, DIR/params_after.txt.\n");
}

double **trace_rows(const ident_run *runs, size_t n)
{
    double **rows = calloc(n, sizeof *rows);
    if (rows == NULL) {
        return NULL;
    }
    for (size_t r = 0; r < n; ++r) {
        rows[r] = calloc(runs[r].n, sizeof **rows);
        if (rows[r] == NULL) {
            trace_rows_free(rows, r);
            return NULL;
        }
    }
    return rows;
}

void trace_rows_free(double **rows, size_t n)
{
    if (rows == NULL) {
        return;
    }
    for (size_t r = 0; r < n; ++r) {
        free(rows[r]);
    }
    free(rows);
}

int trace_simulate_set(const model_params *p, const ident_run *runs, size_t from, size_t to,
                       unsigned substeps, double **sim, double **res)
{
    int status = 0;
    for (size_t r = from; r < to; ++r) {
        const int err = oe_simulate_released(p, &runs[r], substeps, sim[r]);
        for (size_t i = 0; i < runs[r].n; ++i) {
            if (err != 0) {
                sim[r][i] = NAN;
            }
            res[r][i] = runs[r].phi[i] - sim[r][i];
        }
        status = err != 0 ? err : status;
    }
    return status;
}

trace_errors trace_set_errors(const ident_run *runs, size_t from, size_t to, double **res)
{
    trace_errors e = {0.0, 0.0, 0.0};
    double sse = 0.0, fit_sum = 0.0;
    size_t count = 0;
    for (size_t r = from; r < to; ++r) {
        double mean = 0.0, run_sse = 0.0, run_spread = 0.0;
        for (size_t i = 0; i < runs[r].n; ++i) {
            mean += runs[r].phi[i] / (double)runs[r].n;
        }
        for (size_t i = 0; i < runs[r].n; ++i) {
            const double d = res[r][i];
            run_sse += d * d;
            run_spread += (runs[r].phi[i] - mean) * (runs[r].phi[i] - mean);
            e.max_rad = fmax(e.max_rad, isfinite(d) ? fabs(d) : HUGE_VAL);
        }
        sse += run_sse;
        fit_sum += 100.0 * (1.0 - sqrt(run_sse) / sqrt(run_spread));
        count += runs[r].n;
    }
    e.rms_rad = count > 0u ? sqrt(sse / (double)count) : (double)NAN;
    e.fit_pct = to > from ? fit_sum / (double)(to - from) : (double)NAN;
    return e;
}

/* Lag-1 autocorrelation of the residuals of runs[from..to-1], pooled. */
static double lag1(double **res, const ident_run *runs, size_t from, size_t to)
{
    double c0 = 0.0, c1 = 0.0;
    for (size_t r = from; r < to; ++r) {
        double mean = 0.0;
        for (size_t i = 0; i < runs[r].n; ++i) {
            mean += res[r][i] / (double)runs[r].n;
        }
        for (size_t i = 0; i < runs[r].n; ++i) {
            const double d = res[r][i] - mean;
            c0 += d * d;
            if (i > 0u) {
                c1 += d * (res[r][i - 1u] - mean);
            }
        }
    }
    return c0 > 0.0 ? c1 / c0 : 0.0;
}

static double sum_squares(double **res, const ident_run *runs, size_t from, size_t to)
{
    double s = 0.0;
    for (size_t r = from; r < to; ++r) {
        for (size_t i = 0; i < runs[r].n; ++i) {
            s += res[r][i] * res[r][i];
        }
    }
    return s;
}

static size_t total_samples(const trace_result *t)
{
    size_t total = 0;
    for (size_t r = 0; r < t->n_fit + t->n_hold; ++r) {
        total += t->runs[r].n;
    }
    return total;
}

/* Column j of a sensitivity matrix over every run: (sim(p) - base) / h. */
static int sensitivity_column(const trace_result *t, const model_params *p, double **base,
                              double h, double *col)
{
    size_t at = 0;
    for (size_t r = 0; r < t->n_fit + t->n_hold; ++r) {
        if (oe_simulate_released(p, &t->runs[r], t->base->substeps, col + at) != 0) {
            return -1;
        }
        for (size_t i = 0; i < t->runs[r].n; ++i) {
            col[at + i] = (col[at + i] - base[r][i]) / h;
        }
        at += t->runs[r].n;
    }
    return 0;
}

static double *stack_rows(const trace_result *t, double **rows)
{
    double *all = malloc(total_samples(t) * sizeof *all);
    size_t at = 0;
    for (size_t r = 0; all != NULL && r < t->n_fit + t->n_hold; ++r) {
        memcpy(all + at, rows[r], t->runs[r].n * sizeof *all);
        at += t->runs[r].n;
    }
    return all;
}

/* Share of the model's residual (all runs) that the candidate's
 * sensitivity columns explain. */
static double signature_share(const trace_result *t, const trace_model *m, candidate_kind kind)
{
    const candidate_info *info = candidate_get(kind);
    const size_t total = total_samples(t);
    double *sig[CANDIDATE_MAX_PARAMS] = {NULL, NULL};
    double *resid = stack_rows(t, m->res);
    bool ok = resid != NULL;
    size_t k = 0;
    for (size_t j = 0; ok && j < info->n_params; ++j) {
        if (info->held[j]) {
            continue;
        }
        double theta[CANDIDATE_MAX_PARAMS] = {0.0, 0.0};
        const double h = SIGNATURE_STEP * info->scale[j];
        theta[j] = h;
        model_params p = m->params;
        candidate_apply(kind, theta, t->stiction_band_radps, &p.effects);
        sig[k] = malloc(total * sizeof *sig[k]);
        ok = sig[k] != NULL && sensitivity_column(t, &p, m->sim, h, sig[k]) == 0;
        ++k;
    }
    const double share =
        ok ? resid_explained(resid, (const double *const *)sig, k, total) : (double)NAN;
    for (size_t j = 0; j < CANDIDATE_MAX_PARAMS; ++j) {
        free(sig[j]);
    }
    free(resid);
    return share;
}

/* The candidate's parameters, their standard errors, its bound. */
static void candidate_result(trace_candidate *c)
{
    trace_fitted_effects(&c->oe, &c->fx);
    trace_effect_values(&c->oe, &c->fx, c->step, c->value, c->se);
    c->at_bound = candidate_at_bound(c->kind, c->fx.theta[c->step]);
}

/* BIC(with) - BIC(without) with the effective sample count of the fit
 * residual: shown for comparison with the rule it replaced, not used. */
static double delta_bic(const trace_result *t, const trace_model *m, double **res, size_t k)
{
    size_t n = 0;
    for (size_t r = 0; r < t->n_fit; ++r) {
        n += t->runs[r].n;
    }
    const double r1 = lag1(res, t->runs, 0, t->n_fit);
    double n_eff = (double)n * (1.0 - r1) / (1.0 + r1);
    n_eff = fmin(fmax(n_eff, (double)k + 2.0), (double)n);
    const double sse0 = sum_squares(m->res, t->runs, 0, t->n_fit);
    const double sse1 = sum_squares(res, t->runs, 0, t->n_fit);
    return n_eff * log(sse1 / sse0) + (double)k * log(n_eff);
}

/* SSE over the fit runs of p simulated (release angles fitted), or HUGE_VAL. */
static double simulated_sse(const trace_result *t, const model_params *p, double **sim,
                            double **res)
{
    if (trace_simulate_set(p, t->runs, 0, t->n_fit, t->base->substeps, sim, res) != 0) {
        return HUGE_VAL;
    }
    return sum_squares(res, t->runs, 0, t->n_fit);
}

/*
 * Held parameter j of an effect at theta, in the model p (its e_i and T
 * fitted), scanned by simulation alone from half to twice its value in
 * SCAN_POINTS geometric steps, to the least value of least SSE. The cost of
 * a breakaway is a staircase, not a slope: its value decides at which rate
 * reversal each run sticks, so the cost is constant between those
 * thresholds and jumps at them (the truth suite's stick_high: every fit run
 * sticks where it should only for a breakaway in 0.058 .. 0.066 N m, true
 * 0.06; the trials' ratios 1.5 and 2 to the running torque, 0.038 and 0.051
 * N m, both miss it, and no derivative leads there). Within the least step
 * the data cannot tell the values apart, and a breakaway above the running
 * torque is claimed only as far as they demand: the middle of a wide step
 * (0.056 N m for a true 0.03 = T_c in stick_delay) is not a finding.
 */
static void scan_held(const trace_result *t, const model_params *p, candidate_kind kind,
                      double *theta, size_t j, double **sim, double **res)
{
    double best = HUGE_VAL, best_value = theta[j];
    for (size_t i = 0; i < SCAN_POINTS; ++i) {
        double trial[CANDIDATE_MAX_PARAMS];
        memcpy(trial, theta, sizeof trial);
        trial[j] *= 0.5 * pow(4.0, (double)i / (double)(SCAN_POINTS - 1u));
        candidate_project(kind, trial);
        model_params q = *p;
        candidate_apply(kind, trial, t->stiction_band_radps, &q.effects);
        const double sse = simulated_sse(t, &q, sim, res);
        if (sse < best * (1.0 - SCAN_TIE)) {
            best = sse;
            best_value = trial[j];
        }
    }
    theta[j] = best_value;
    candidate_project(kind, theta);
}

/* The held parameters of the last effect of fx scanned in the model p fitted
 * with them (scan_held), the last first and again at the end (the
 * breakaway's staircase moves with the running torque). Returns true when
 * one moved; -1 out of memory. */
static int scan_all_held(const trace_result *t, const model_params *p, trace_effects *fx)
{
    const size_t k = fx->n - 1u;
    const candidate_info *info = candidate_get(fx->kind[k]);
    double **sim = trace_rows(t->runs, t->n_fit), **res = trace_rows(t->runs, t->n_fit);
    double theta[CANDIDATE_MAX_PARAMS];
    memcpy(theta, fx->theta[k], sizeof theta);
    for (size_t pass = 0; sim != NULL && res != NULL && pass <= info->n_params; ++pass) {
        const size_t j = info->n_params - 1u - (pass < info->n_params ? pass : 0u);
        if (info->held[j]) {
            scan_held(t, p, fx->kind[k], theta, j, sim, res);
        }
    }
    const int status = sim == NULL || res == NULL ? -1
                       : memcmp(theta, fx->theta[k], sizeof theta) != 0 ? 1
                                                                         : 0;
    memcpy(fx->theta[k], theta, sizeof theta);
    trace_rows_free(sim, t->n_fit);
    trace_rows_free(res, t->n_fit);
    return status;
}

/* The held parameters of the last effect of fx: the trial whose model,
 * its e_i refitted in a few steps, fits the fit runs best (they have
 * no useful derivative; the e_i of the start still hold what the effect
 * should explain, so a trial is judged after they adapt). */
static int choose_trial(const trace_result *t, const model_params *start, trace_effects *fx)
{
    const size_t k = fx->n - 1u;
    const candidate_info *info = candidate_get(fx->kind[k]);
    oe_result *fit = malloc(sizeof *fit);
    double best = INFINITY, best_theta[CANDIDATE_MAX_PARAMS];
    memcpy(best_theta, fx->theta[k], sizeof best_theta);
    const trace_effects from = *fx;
    for (size_t i = 0; fit != NULL && i < info->n_trials; ++i) {
        trace_effects trial = from;
        info->trial(i, trial.theta[k]);
        candidate_project(trial.kind[k], trial.theta[k]);
        model_params p = *start;
        candidate_apply(trial.kind[k], trial.theta[k], t->stiction_band_radps, &p.effects);
        oe_setup setup;
        trace_oe_setup(t, &p, &trial, TRIAL_ITERATIONS, &setup);
        setup.fit_T = false;
        if (oe_fit(&setup, t->runs, t->n_fit, fit) == 0 && fit->sse < best) {
            best = fit->sse;
            memcpy(best_theta, trial.theta[k], sizeof best_theta);
        }
    }
    memcpy(fx->theta[k], best_theta, sizeof best_theta);
    const int status = fit == NULL ? -1 : 0;
    free(fit);
    return status;
}

/*
 * A candidate of the same step as c, fitted by output error without held
 * parameters, that sets the same model field as c, or NULL: the start of
 * a candidate with held parameters. Stick-slip from the equation-error start
 * is poor: the pure-sign regressor of eq. (40) sees the stuck intervals as
 * friction at rest and comes out low, the more the longer the wing sticks
 * (0.0025 N m for a true running torque of 0.025 N m with a breakaway of
 * 0.06 N m, stick_high of the truth suite: beyond the reach of its trials),
 * and the e_i and T of that start lock in once sticking events depend on
 * them. The smooth Coulomb torque of the same step, fitted with a
 * derivative, meets the same running torque while the wing slides (0.0254
 * N m there), its e_i and T fitted with it.
 */
static const trace_candidate *overlapping(const trace_result *t, const trace_candidate *c)
{
    for (size_t e = 0; e < t->n_eval; ++e) {
        const trace_candidate *o = &t->eval[e];
        if (o != c && o->step == c->step && o->fitted && !o->at_bound &&
            candidate_get(o->kind)->n_trials == 0u && candidate_overlaps(o->kind, c->kind)) {
            return o;
        }
    }
    return NULL;
}

/* Fit m with candidate c added, from the equation-error start. */
static int fit_candidate(trace_result *t, const trace_model *m, trace_candidate *c)
{
    const trace_start_ctx ctx = {t->base, t->runs, t->n_fit, t->stiction_band_radps};
    model_params start;
    trace_effects fx = m->effects;
    if (trace_start(&ctx, &m->params, &m->effects, c->kind, &start, fx.theta[fx.n]) != 0) {
        c->why = "the equation-error start failed";
        return -1;
    }
    fx.kind[fx.n++] = c->kind;
    const candidate_info *info = candidate_get(c->kind);
    const trace_candidate *o = info->overlap_start[0] > 0.0 ? overlapping(t, c) : NULL;
    if (o != NULL) {
        /* Its parameters from o's value, scanned in o's fitted model. */
        start = o->oe.params;
        for (size_t j = 0; j < info->n_params; ++j) {
            fx.theta[fx.n - 1u][j] = info->overlap_start[j] * o->value[0];
        }
        if (scan_all_held(t, &start, &fx) < 0) {
            c->why = "out of memory";
            return -1;
        }
    } else if (info->n_trials > 0u && choose_trial(t, &start, &fx) != 0) {
        c->why = "out of memory";
        return -1;
    }
    candidate_apply(c->kind, fx.theta[fx.n - 1u], t->stiction_band_radps, &start.effects);
    oe_setup setup;
    trace_oe_setup(t, &start, &fx, CANDIDATE_ITERATIONS, &setup);
    int err = oe_fit(&setup, t->runs, t->n_fit, &c->oe);
    if (err == 0) {
        trace_fitted_effects(&c->oe, &fx);
    }
    double unscanned[CANDIDATE_MAX_PARAMS];
    memcpy(unscanned, fx.theta[fx.n - 1u], sizeof unscanned);
    const int scanned = err == 0 && info->n_trials > 0u ? scan_all_held(t, &c->oe.params, &fx) : 0;
    if (scanned < 0) {
        c->why = "out of memory";
        return -1;
    }
    if (scanned > 0) {
        /* Refitted at the scanned values, kept when better. */
        oe_result *again = malloc(sizeof *again);
        model_params p = c->oe.params;
        candidate_apply(c->kind, fx.theta[fx.n - 1u], t->stiction_band_radps, &p.effects);
        trace_oe_setup(t, &p, &fx, CANDIDATE_ITERATIONS, &setup);
        if (again != NULL && oe_fit(&setup, t->runs, t->n_fit, again) == 0 && again->sse < c->oe.sse) {
            c->oe = *again;
        } else {
            memcpy(fx.theta[fx.n - 1u], unscanned, sizeof unscanned);
        }
        free(again);
    }
    if (err == 0 && c->oe.sse > m->oe->sse) {
        /* The model with the candidate contains m (size zero); a refit that
         * ended worse than m is replaced by it. */
        memset(fx.theta[fx.n - 1u], 0, sizeof fx.theta[0]);
        trace_oe_setup(t, &m->params, &fx, 0, &setup);
        err = oe_fit(&setup, t->runs, t->n_fit, &c->oe);
    }
    c->fx = fx;
    if (err != 0) {
        c->why = "the refit failed";
    }
    return err;
}

static void judge_fitted(const trace_result *t, const trace_model *m, trace_candidate *c,
                         double **sim, double **res);

/* Add candidate c to m, refit, judge it on every run (not yet cross-validated). */
static void evaluate_candidate(trace_result *t, trace_model *m, trace_candidate *c, double **sim,
                               double **res)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    c->explained = signature_share(t, m, c->kind);
    c->fitted = fit_candidate(t, m, c) == 0 &&
                trace_simulate_set(&c->oe.params, t->runs, 0, n_runs, t->base->substeps, sim,
                                   res) == 0;
    if (!c->fitted) {
        c->why = c->why != NULL ? c->why : "the refitted model cannot simulate every run";
        return;
    }
    judge_fitted(t, m, c, sim, res);
}

/* c's numbers from its fit (the model simulated on every run into sim, res). */
static void judge_fitted(const trace_result *t, const trace_model *m, trace_candidate *c,
                         double **sim, double **res)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    candidate_result(c);
    c->fit = trace_set_errors(t->runs, 0, t->n_fit, res);
    c->hold = trace_set_errors(t->runs, t->n_fit, n_runs, res);
    c->hold_gain = 1.0 - c->hold.rms_rad / m->hold.rms_rad;
    c->delta_bic = delta_bic(t, m, res, candidate_get(c->kind)->n_params);
    select_size(t, c);
    if (select_angle_changes(t, m, c, sim) != 0) {
        c->fitted = false;
        c->why = "the re-tuned model cannot simulate every run";
    }
}

static bool model_at_floor(const trace_result *t, const trace_model *m)
{
    const double floor = TRACE_FLOOR_FACTOR * t->noise_floor_rad;
    return m->fit.rms_rad <= floor && m->hold.rms_rad <= floor;
}

/* Simulate m on every run, its errors; the cross-validation of the new
 * step has yet to run. */
static int settle_model(const trace_result *t, trace_model *m)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    const int err = trace_simulate_set(&m->params, t->runs, 0, n_runs, t->base->substeps, m->sim,
                                       m->res);
    m->fit = trace_set_errors(t->runs, 0, t->n_fit, m->res);
    m->hold = trace_set_errors(t->runs, t->n_fit, n_runs, m->res);
    m->cv_ready = false;
    return err;
}

/*
 * The model params with effects fx, fitted by fit, refitted until it stops
 * improving, T free: fit, params and fx's free parameters replaced when a
 * refit lowers the cost. Returns 1 when one did, 0 when not, -1 out of
 * memory. A candidate's fit stops after
 * CANDIDATE_ITERATIONS from the equation-error start, which is enough to
 * judge it but not to place T: with the e_i still moving, the profile of T
 * is taken on a cost that is not yet minimized over them, and lands where
 * they happened to stop (chirp_delay of the truth suite: 0.090 s for a true
 * 0.112 s, while a refit from there goes to 0.1125 s at a lower cost; the
 * cost refitted at each T is least at 0.112 s), and a stick-slip whose held
 * breakaway was just scanned to its value still has the e_i and T of the
 * breakaway before.
 */
static int refit_converged(const trace_result *t, model_params *params, trace_effects *fx,
                           oe_result *fit)
{
    oe_result *trial = malloc(sizeof *trial);
    if (trial == NULL) {
        return -1;
    }
    int improved = 0;
    for (int round = 0; round < POLISH_ROUNDS; ++round) {
        oe_setup setup;
        trace_oe_setup(t, params, fx, POLISH_ITERATIONS, &setup);
        const double sse = fit->sse;
        if (oe_fit(&setup, t->runs, t->n_fit, trial) != 0 || !(trial->sse < sse)) {
            break;
        }
        *fit = *trial;
        *params = fit->params;
        trace_fitted_effects(fit, fx);
        improved = 1;
        if (sse - fit->sse < POLISH_GAIN_MIN * sse) {
            break;
        }
    }
    free(trial);
    return improved;
}

/* m polished into t->polished[its effect count]; 0 or -1. */
static int polish(trace_result *t, trace_model *m)
{
    oe_result *fit = &t->polished[m->effects.n];
    if (fit != m->oe) {
        *fit = *m->oe;
    }
    const int improved = refit_converged(t, &m->params, &m->effects, fit);
    m->oe = improved > 0 ? fit : m->oe;
    return improved < 0 ? -1 : 0;
}

/* c becomes part of m: every effect at its value in c's fit, polished. */
static int keep(trace_result *t, trace_model *m, size_t eval)
{
    const trace_candidate *c = &t->eval[eval];
    t->kept_eval[m->effects.n] = eval;
    m->effects = c->fx;
    m->params = c->oe.params;
    m->oe = &c->oe;
    return polish(t, m) != 0 ? -1 : settle_model(t, m);
}

/* kind, or one that sets the same model field, is kept already. */
static bool is_kept(const trace_model *m, candidate_kind kind)
{
    for (size_t k = 0; k < m->effects.n; ++k) {
        if (candidate_overlaps(m->effects.kind[k], kind)) {
            return true;
        }
    }
    return false;
}

/* One step: try every candidate not kept, refit the screened ones to
 * convergence, cross-validate them in order of held-out gain until one
 * passes. Returns its eval index, -1 when none does, -2 out of memory. */
static int step(trace_result *t, trace_model *m, double **sim, double **res)
{
    const size_t first = t->n_eval;
    bool screened[TRACE_MAX_EVALS] = {false};
    for (size_t k = 0; k < t->n_allowed; ++k) {
        if (is_kept(m, t->allowed[k])) {
            continue;
        }
        trace_candidate *c = &t->eval[t->n_eval];
        c->kind = t->allowed[k];
        c->step = m->effects.n;
        evaluate_candidate(t, m, c, sim, res);
        screened[t->n_eval++] = select_screen(t, c);
    }
    /* The screened ones ranked and cross-validated at their converged fit. */
    for (size_t e = first; e < t->n_eval; ++e) {
        trace_candidate *c = &t->eval[e];
        const int improved = screened[e] ? refit_converged(t, &c->oe.params, &c->fx, &c->oe) : 0;
        if (improved < 0) {
            return -2;
        }
        if (improved > 0) {
            c->fitted = trace_simulate_set(&c->oe.params, t->runs, 0, t->n_fit + t->n_hold,
                                           t->base->substeps, sim, res) == 0;
            if (c->fitted) {
                judge_fitted(t, m, c, sim, res);
            }
            screened[e] = select_screen(t, c);
        }
    }
    select_ambiguity(t, t->eval + first, t->n_eval - first, screened + first);
    for (;;) {
        int best = -1;
        for (size_t e = first; e < t->n_eval; ++e) {
            if (screened[e] && (best < 0 || t->eval[e].hold_gain > t->eval[best].hold_gain)) {
                best = (int)e;
            }
        }
        if (best < 0) {
            return -1;
        }
        screened[best] = false;
        trace_candidate *c = &t->eval[best];
        if (select_cross_validate(t, m, c) != 0) {
            c->cv.done = false;
        }
        select_judge(c);
        if (c->accepted) {
            return best;
        }
    }
}

/* Forward stepwise selection from the baseline. */
static int select_effects(trace_result *t, trace_model *m)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    double **sim = trace_rows(t->runs, n_runs), **res = trace_rows(t->runs, n_runs);
    int status = sim == NULL || res == NULL ? -1 : 0;
    while (status == 0 && !t->at_floor && m->effects.n < OE_MAX_CANDIDATES &&
           !model_at_floor(t, m)) {
        const int chosen = step(t, m, sim, res);
        if (chosen < 0) {
            status = chosen == -2 ? -1 : 0;
            break;
        }
        status = keep(t, m, (size_t)chosen);
    }
    trace_rows_free(sim, n_runs);
    trace_rows_free(res, n_runs);
    return status;
}

/* The columns of the model's parameter sensitivities over every run: the
 * e_i, T, and every parameter of every kept effect. Returns their count, or
 * 0 when a simulation failed. */
static size_t sensitivities(const trace_result *t, const trace_model *m, double **cols)
{
    const size_t total = total_samples(t);
    oe_setup setup;
    trace_oe_setup(t, &m->params, &m->effects, 0, &setup);
    const size_t ne = eqerr_coeff_count(m->params.form, m->params.order);
    size_t k = 0;
    bool ok = true;
    for (size_t j = 0; ok && j < ne; ++j) {
        model_params p = m->params;
        const double h = SENSITIVITY_STEP * setup.e_scale[j];
        p.e[j] = (real_t)((double)p.e[j] + h);
        cols[k] = malloc(total * sizeof **cols);
        ok = cols[k] != NULL && sensitivity_column(t, &p, m->sim, h, cols[k]) == 0;
        k += cols[k] != NULL;
    }
    if (ok) {
        /* T by one sample step, towards the inside of its grid. */
        model_params p = m->params;
        const double dt = t->runs[0].dt;
        const double h = p.T_s + dt <= setup.T_max_s ? dt : -dt;
        p.T_s += h;
        cols[k] = malloc(total * sizeof **cols);
        ok = cols[k] != NULL && sensitivity_column(t, &p, m->sim, h, cols[k]) == 0;
        k += cols[k] != NULL;
    }
    for (size_t e = 0; ok && e < m->effects.n; ++e) {
        const candidate_info *info = candidate_get(m->effects.kind[e]);
        for (size_t j = 0; ok && j < info->n_params; ++j) {
            if (info->held[j]) {
                continue;
            }
            model_params p = m->params;
            double theta[CANDIDATE_MAX_PARAMS];
            memcpy(theta, m->effects.theta[e], sizeof theta);
            const double h = SIGNATURE_STEP * info->scale[j];
            theta[j] += h;
            candidate_apply(m->effects.kind[e], theta, t->stiction_band_radps, &p.effects);
            cols[k] = malloc(total * sizeof **cols);
            ok = cols[k] != NULL && sensitivity_column(t, &p, m->sim, h, cols[k]) == 0;
            k += cols[k] != NULL;
        }
    }
    if (!ok) {
        for (size_t j = 0; j < k; ++j) {
            free(cols[j]);
        }
        return 0;
    }
    return k;
}

/* The spectrum of the model's own simulated angle (every run). 0 or -1. */
static int model_spectrum(const trace_result *t, const trace_model *m, resid_spectrum *s)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    size_t lens[IDENT_MAX_RUNS];
    for (size_t r = 0; r < n_runs; ++r) {
        lens[r] = t->runs[r].n;
    }
    return resid_spectrum_of((const double *const *)m->sim, lens, n_runs, t->runs[0].dt,
                             SPECTRUM_SEGMENT, SPECTRUM_MIN_HZ, s);
}

/* True when the model's own angle has at least MODEL_BAND_SHARE of its
 * peak spectral density at hz: a frequency the model produces. */
static bool model_produces(const resid_spectrum *model, double hz)
{
    double peak = 0.0;
    for (size_t k = 0; k < model->n_freq; ++k) {
        peak = fmax(peak, model->psd[k]);
    }
    const size_t bin = (size_t)floor(hz / model->df_hz + 0.5);
    return bin < model->n_freq && model->psd[bin] >= MODEL_BAND_SHARE * peak;
}

/* Peaks of the residual that re-tuning the model cannot produce. */
static int unexplained_peaks(trace_result *t, const trace_model *m)
{
    const size_t n_runs = t->n_fit + t->n_hold, total = total_samples(t);
    double *cols[LS_MAX_P] = {NULL};
    const size_t k = sensitivities(t, m, cols);
    double *resid = stack_rows(t, m->res), *left = stack_rows(t, m->res);
    int status = k == 0u || resid == NULL || left == NULL
                     ? -1
                     : resid_project_off(left, (const double *const *)cols, k, total);
    const double *rows_all[IDENT_MAX_RUNS], *rows_left[IDENT_MAX_RUNS];
    size_t lens[IDENT_MAX_RUNS], at = 0;
    double e_all = 0.0, e_left = 0.0;
    for (size_t r = 0; status == 0 && r < n_runs; ++r) {
        rows_all[r] = resid + at;
        rows_left[r] = left + at;
        lens[r] = t->runs[r].n;
        at += t->runs[r].n;
    }
    for (size_t i = 0; status == 0 && i < total; ++i) {
        e_all += resid[i] * resid[i];
        e_left += left[i] * left[i];
    }
    resid_spectrum s_all, s_left;
    memset(&s_all, 0, sizeof s_all);
    memset(&s_left, 0, sizeof s_left);
    if (status == 0) {
        status = resid_spectrum_of(rows_all, lens, n_runs, t->runs[0].dt, SPECTRUM_SEGMENT,
                                   SPECTRUM_MIN_HZ, &s_all) |
                 resid_spectrum_of(rows_left, lens, n_runs, t->runs[0].dt, SPECTRUM_SEGMENT,
                                   SPECTRUM_MIN_HZ, &s_left);
    }
    resid_spectrum s_model;
    memset(&s_model, 0, sizeof s_model);
    if (status == 0) {
        status = model_spectrum(t, m, &s_model);
    }
    t->model_hz = status == 0 && s_model.n_peaks > 0u ? s_model.peak_hz[0] : (double)NAN;
    t->projected_share = e_all > 0.0 ? e_left / e_all : 0.0;
    t->n_peaks = 0;
    const double energy = status == 0 ? resid_spectrum_energy(&s_all) : 0.0;
    for (size_t p = 0; status == 0 && energy > 0.0 && p < s_left.n_peaks; ++p) {
        const double hz = s_left.peak_hz[p];
        if (model_produces(&s_model, hz)) {
            continue;
        }
        const double share = resid_peak_energy(&s_left, hz) / energy;
        if (share < PEAK_SHARE_MIN) {
            continue;
        }
        size_t at_peak = t->n_peaks++;
        while (at_peak > 0u && t->peak_share[at_peak - 1u] < share) {
            t->peak_hz[at_peak] = t->peak_hz[at_peak - 1u];
            t->peak_share[at_peak] = t->peak_share[at_peak - 1u];
            --at_peak;
        }
        t->peak_hz[at_peak] = hz;
        t->peak_share[at_peak] = share;
    }
    resid_spectrum_free(&s_all);
    resid_spectrum_free(&s_left);
    resid_spectrum_free(&s_model);
    for (size_t j = 0; j < k; ++j) {
        free(cols[j]);
    }
    free(resid);
    free(left);
    return status;
}

/* Whiteness and spectrum of a residual over all runs. 0 or -1. */
static int analyse_residual(const trace_result *t, double **rows, resid_whiteness *white,
                            resid_spectrum *spectrum)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    double *all = stack_rows(t, rows);
    size_t lens[IDENT_MAX_RUNS];
    for (size_t r = 0; r < n_runs; ++r) {
        lens[r] = t->runs[r].n;
    }
    int status = all == NULL ? -1 : 0;
    if (status == 0) {
        resid_whiteness_of(all, total_samples(t), RESID_MAX_LAG, 20u, white);
        status = resid_spectrum_of((const double *const *)rows, lens, n_runs, t->runs[0].dt,
                                   SPECTRUM_SEGMENT, SPECTRUM_MIN_HZ, spectrum);
    }
    free(all);
    return status;
}

/* Baseline residual: whiteness and spectrum over all runs; C_l residual,
 * smoothed angle and rate, and the torque scale of the runs. */
static int analyse_baseline(trace_result *t)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    int status = analyse_residual(t, t->resid_before, &t->white, &t->spectrum);
    const model_rig *rig = &t->before.rig;
    const double qsb = 0.5 * (double)rig->rho_kgpm3 * (double)rig->u_inf_mps *
                       (double)rig->u_inf_mps * (double)rig->s_w_m2 * (double)rig->b_w_m;
    double sum = 0.0;
    size_t count = 0;
    t->torque_scale_Nm = 0.0;
    for (size_t r = 0; status == 0 && r < n_runs; ++r) {
        eqerr_signals sig;
        if (eqerr_prepare(&t->runs[r], t->base->sg_half, 0u, rig, &sig) != 0) {
            status = -1;
            break;
        }
        eqerr_residual(&sig, &t->before, t->cl_resid[r]);
        for (size_t i = 0; i < t->runs[r].n; ++i) {
            sum += t->cl_resid[r][i] * t->cl_resid[r][i];
            t->phi_s[r][i] = sig.phi[i];
            t->phidot_s[r][i] = sig.phidot[i];
            t->torque_scale_Nm = fmax(t->torque_scale_Nm, fabs(qsb * sig.cl[i]));
        }
        count += t->runs[r].n;
        eqerr_signals_free(&sig);
    }
    t->cl_resid_rms = count > 0u ? sqrt(sum / (double)count) : (double)NAN;
    return status;
}

static int parse_candidates(const char *text, trace_result *t)
{
    t->n_allowed = 0;
    const char *p = text;
    while (*p != '\0') {
        const char *comma = strchr(p, ',');
        const size_t len = comma != NULL ? (size_t)(comma - p) : strlen(p);
        char name[64];
        if (len == 0u || len >= sizeof name) {
            return -1;
        }
        memcpy(name, p, len);
        name[len] = '\0';
        const candidate_kind kind = candidate_by_name(name);
        if (kind == CANDIDATE_NONE || t->n_allowed == CANDIDATE_COUNT) {
            return -1;
        }
        for (size_t k = 0; k < t->n_allowed; ++k) {
            if (t->allowed[k] == kind) {
                return -1;
            }
        }
        t->allowed[t->n_allowed++] = kind;
        p += len + (comma != NULL);
    }
    return t->n_allowed > 0u ? 0 : -1;
}

typedef struct {
    const char *logs[IDENT_MAX_RUNS];
    size_t n_fit, n_hold;
    const char *out;
} trace_args;

static int parse_args(int argc, char **argv, trace_args *a, ident_options *o, trace_result *t)
{
    for (int i = 1; i < argc; ++i) {
        const char *opt = argv[i];
        if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
            usage(stdout);
            exit(0);
        }
        const char *v = cli_value(CMD, "--log, --holdout, --out, --structure, --t-grid, --candidates, "
                                       "--stiction-band", argc, argv, &i);
        if (v == NULL) {
            return -1;
        }
        if (strcmp(opt, "--log") == 0 || strcmp(opt, "--holdout") == 0) {
            if (a->n_fit + a->n_hold == IDENT_MAX_RUNS) {
                fprintf(stderr, CMD ": at most %u logs in all\n", IDENT_MAX_RUNS);
                return -1;
            }
            a->logs[a->n_fit + a->n_hold] = v;
            if (opt[2] == 'l') {
                if (a->n_hold > 0u) {
                    fprintf(stderr, CMD ": give every --log before the first --holdout\n");
                    return -1;
                }
                a->n_fit++;
            } else {
                a->n_hold++;
            }
        } else if (strcmp(opt, "--out") == 0) {
            a->out = v;
        } else if (strcmp(opt, "--structure") == 0) {
            if (ident_parse_structure(v, o) != 0) {
                fprintf(stderr, CMD ": unknown structure '%s' (linear, poly1..poly%u, static1..static%u)\n",
                        v, MODEL_MAX_ORDER, MODEL_MAX_ORDER);
                return -1;
            }
        } else if (strcmp(opt, "--t-grid") == 0) {
            if (ident_parse_grid(v, o) != 0) {
                fprintf(stderr, CMD ": --t-grid wants MIN:STEP:MAX in s, not '%s'\n", v);
                return -1;
            }
        } else if (strcmp(opt, "--candidates") == 0) {
            if (parse_candidates(v, t) != 0) {
                fprintf(stderr, CMD ": --candidates wants distinct names of the library ");
                cli_list_candidates(stderr);
                fprintf(stderr, ", not '%s'\n", v);
                return -1;
            }
        } else if (cli_number(CMD, opt, v, &t->stiction_band_radps) != 0 ||
                   !(t->stiction_band_radps >= 0.0)) { /* --stiction-band */
            return -1;
        }
    }
    if (a->n_fit == 0u || a->n_hold == 0u || a->out == NULL) {
        fprintf(stderr, CMD ": --log, --holdout and --out are required\n");
        return -1;
    }
    if (strcmp(a->out, "-") == 0) {
        fprintf(stderr, CMD ": --out names a directory; '-' (standard output) cannot hold one\n");
        return -1;
    }
    return 0;
}

static void free_result(trace_result *t, size_t n_runs)
{
    trace_rows_free(t->resid_before, n_runs);
    trace_rows_free(t->resid_after, n_runs);
    trace_rows_free(t->sim_before, n_runs);
    trace_rows_free(t->sim_after, n_runs);
    trace_rows_free(t->cl_resid, n_runs);
    trace_rows_free(t->phi_s, n_runs);
    trace_rows_free(t->phidot_s, n_runs);
    resid_spectrum_free(&t->spectrum);
    resid_spectrum_free(&t->spectrum_after);
    free(t->base);
}

/* The outcome from the final model m. */
static void decide(trace_result *t, trace_model *m)
{
    t->kept = m->effects;
    t->model_oe = m->oe;
    t->after = m->params;
    t->effect = m->effects.n > 0u ? candidate_get(m->effects.kind[0])->name
                : t->at_floor     ? "none"
                                  : "unexplained";
    const double partly = TRACE_PARTLY_FACTOR * t->noise_floor_rad;
    t->partly_explained =
        m->effects.n > 0u && (m->fit.rms_rad > partly || m->hold.rms_rad > partly);
    t->n_peaks = 0;
    t->model_hz = NAN;
    if (!t->at_floor && (m->effects.n == 0u || t->partly_explained) &&
        unexplained_peaks(t, m) != 0) {
        t->n_peaks = 0;
        fprintf(stderr, CMD ": warning: the residual could not be projected off the model's "
                        "sensitivities; no unexplained peak reported\n");
    }
}

static int run_trace(trace_result *t, const ident_options *o)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    const ident_run *runs = t->runs;
    char err[IDENT_ERR_LEN];
    if (ident_fit(runs, t->n_fit, &t->before.rig, o, t->base, err) != 0) {
        fprintf(stderr, CMD ": %s\n", err);
        return -1;
    }
    for (size_t r = t->n_fit; r < n_runs; ++r) {
        if (fabs(runs[r].dt - runs[0].dt) > 1e-9 * runs[0].dt) {
            fprintf(stderr, CMD ": %s: sample step differs from the fit runs\n", runs[r].name);
            return -1;
        }
    }
    t->before = t->base->final;
    t->quantum = 0.0;
    for (size_t r = 0; r < n_runs; ++r) {
        t->quantum = fmax(t->quantum, runs[r].quantum);
    }
    t->quantum = t->quantum > 0.0 ? t->quantum : 2.0 * 3.14159265358979323846 / 16384.0;
    t->noise_floor_rad = t->quantum / sqrt(12.0);
    if (trace_simulate_set(&t->before, runs, 0, n_runs, t->base->substeps, t->sim_before,
                           t->resid_before) != 0) {
        fprintf(stderr, CMD ": the fitted baseline cannot simulate every run\n");
        return -1;
    }
    t->fit_before = trace_set_errors(runs, 0, t->n_fit, t->resid_before);
    t->hold_before = trace_set_errors(runs, t->n_fit, n_runs, t->resid_before);
    const double floor = TRACE_FLOOR_FACTOR * t->noise_floor_rad;
    t->at_floor = t->fit_before.rms_rad <= floor && t->hold_before.rms_rad <= floor;
    trace_model m;
    memset(&m, 0, sizeof m);
    m.params = t->before;
    m.oe = &t->base->oe;
    m.sim = trace_rows(runs, n_runs);
    m.res = trace_rows(runs, n_runs);
    int status = m.sim == NULL || m.res == NULL ? -1 : 0;
    if (status == 0 && !t->at_floor) {
        /* The baseline polished too: every candidate is judged against it,
         * and a gain the baseline's own e_i could have made is not the
         * candidate's. */
        status = polish(t, &m) != 0 ||
                         trace_simulate_set(&m.params, runs, 0, n_runs, t->base->substeps,
                                            t->sim_before, t->resid_before) != 0
                     ? -1
                     : 0;
        t->before = m.params;
        t->fit_before = trace_set_errors(runs, 0, t->n_fit, t->resid_before);
        t->hold_before = trace_set_errors(runs, t->n_fit, n_runs, t->resid_before);
    }
    if (status == 0 && analyse_baseline(t) != 0) {
        fprintf(stderr, CMD ": out of memory in the residual analysis\n");
        status = -1;
    } else if (status == 0) {
        status = settle_model(t, &m) != 0 || select_effects(t, &m) != 0 ? -1 : 0;
    }
    if (status == 0) {
        decide(t, &m);
        /* The outputs show the final model's simulation. */
        trace_simulate_set(&t->after, runs, 0, n_runs, t->base->substeps, t->sim_after,
                           t->resid_after);
        t->fit_after = trace_set_errors(runs, 0, t->n_fit, t->resid_after);
        t->hold_after = trace_set_errors(runs, t->n_fit, n_runs, t->resid_after);
        /* for the plots of the residual before and after */
        status = analyse_residual(t, t->resid_after, &t->white_after, &t->spectrum_after);
    } else {
        fprintf(stderr, CMD ": a refitted model could not be simulated (or out of memory)\n");
    }
    trace_rows_free(m.sim, n_runs);
    trace_rows_free(m.res, n_runs);
    trace_rows_free(m.cv_res, n_runs);
    return status;
}

int cmd_trace(int argc, char **argv)
{
    trace_args a;
    memset(&a, 0, sizeof a);
    ident_options o;
    ident_options_default(&o);
    o.spread = false;
    trace_result *t = calloc(1, sizeof *t);
    if (t == NULL) {
        fprintf(stderr, CMD ": out of memory\n");
        return 1;
    }
    t->stiction_band_radps = IDENT_STICTION_BAND_RADPS;
    t->n_allowed = CANDIDATE_COUNT;
    for (size_t k = 0; k < CANDIDATE_COUNT; ++k) {
        t->allowed[k] = (candidate_kind)k;
    }
    if (parse_args(argc, argv, &a, &o, t) != 0) {
        free(t);
        return 2;
    }
    const size_t n_runs = a.n_fit + a.n_hold;
    riglog logs[IDENT_MAX_RUNS];
    ident_run runs[IDENT_MAX_RUNS];
    if (atomic_check_inputs_distinct("trace", a.logs, n_runs) != 0) {
        free(t);
        return 2;
    }
    if (ident_load_runs("trace", a.logs, n_runs, logs, runs) != 0) {
        free(t);
        return 1;
    }
    t->runs = runs;
    t->n_fit = a.n_fit;
    t->n_hold = a.n_hold;
    model_rig_default(&t->before.rig);
    t->base = malloc(sizeof *t->base);
    t->resid_before = trace_rows(runs, n_runs);
    t->resid_after = trace_rows(runs, n_runs);
    t->sim_before = trace_rows(runs, n_runs);
    t->sim_after = trace_rows(runs, n_runs);
    t->cl_resid = trace_rows(runs, n_runs);
    t->phi_s = trace_rows(runs, n_runs);
    t->phidot_s = trace_rows(runs, n_runs);
    int status = 0;
    if (t->base == NULL || t->resid_before == NULL || t->resid_after == NULL ||
        t->sim_before == NULL || t->sim_after == NULL || t->cl_resid == NULL ||
        t->phi_s == NULL || t->phidot_s == NULL) {
        fprintf(stderr, CMD ": out of memory\n");
        status = 1;
    }
    if (status == 0 && run_trace(t, &o) != 0) {
        status = 1;
    }
    if (status == 0) {
        /* The whole set or none: a failure leaves the old outputs as they were. */
        atomic_set set;
        const char *set_dir = atomic_set_begin(&set, a.out);
        errno = 0;
        if (set_dir == NULL || trace_write_outputs(set_dir, t) != 0 || atomic_set_commit(&set) != 0) {
            fprintf(stderr, CMD ": %s: %s: nothing there changed\n", a.out,
                    errno != 0 ? strerror(errno) : "the outputs could not be written");
            if (set_dir != NULL) {
                atomic_set_abort(&set);
            }
            status = 1;
        }
    }
    if (status == 0) {
        const ident_sim_tally steps = ident_sim_steps();
        printf("%s: effect %s%s; held-out RMS %.3g -> %.3g rad, fit runs %.3g -> %.3g rad; "
               "%llu model steps simulated, %llu with sensitivities\n",
               a.out, t->effect, t->partly_explained ? " (partly explained)" : "",
               t->hold_before.rms_rad, t->hold_after.rms_rad, t->fit_before.rms_rad,
               t->fit_after.rms_rad, steps.plain + steps.sens, steps.sens);
    }
    free_result(t, n_runs);
    free(t);
    ident_free_runs(logs, n_runs);
    return status;
}
