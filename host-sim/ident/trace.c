/*
 * rollsim trace: fit the paper's model on the --log runs, simulate every
 * run, analyse the residual, refit with each candidate effect, and keep the
 * one the evidence supports.
 *
 * Selection rule. Each candidate model contains the baseline (effect size
 * zero), but the candidates are not nested in one another and differ in
 * parameter count (imbalance has two), so they are compared by an
 * information criterion, BIC = N_eff ln(SSE / N_eff) + k ln(N_eff), rather
 * than by pairwise F-tests. The residual of an output-error fit is strongly
 * autocorrelated, so N is replaced by the effective sample count
 * N (1 - r1) / (1 + r1) of the candidate's own fit residual (r1 its lag-1
 * autocorrelation); with raw N every candidate would look significant. A
 * candidate is kept when
 *   - its fit did not end on the physical bound (T_c, c_2, tau >= 0),
 *   - BIC falls by more than 10 (very strong evidence on the usual scale),
 *   - and the held-out RMS error falls by at least 20 %: the effect must
 *     predict runs it was not fitted to, not only absorb fit residual.
 * Of the kept candidates the one with the lowest BIC wins. When the
 * baseline residual RMS (fit and held-out) is within 2 quantization floors
 * q / sqrt(12), nothing is kept and the verdict is `none`: what is left is
 * quantization and the fit error of the 1 ms integrator, which a candidate
 * can mimic (a tiny quadratic damping lowers BIC there, but barely helps
 * the held-out runs). Otherwise, with none kept, the verdict is
 * `unexplained`, naming the strongest peak of the residual spectrum.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "commands.h"
#include "ident/cli.h"
#include "ident/logs.h"
#include "ident/trace.h"

#define CMD "trace"
#define CANDIDATE_ITERATIONS 12
/* Step of the signature (sensitivity) of a candidate, relative to its scale. */
#define SIGNATURE_STEP 0.01
/* Welch segment, samples, and the lowest frequency a peak may have, Hz. */
#define SPECTRUM_SEGMENT 1024u
#define SPECTRUM_MIN_HZ 0.5

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rollsim trace --log FILE [--log FILE ...] --holdout FILE [--holdout FILE ...]\n"
            "         --out DIR [--structure linear|polyN|staticN] [--t-grid MIN:STEP:MAX]\n"
            "         [--candidates NAME,NAME,...] [--stiction-band RADPS]\n"
            "Fits on the --log runs, judges on the --holdout runs. Candidates (default all):\n"
            "coulomb_friction, quadratic_damping, gravity_imbalance, encoder_offset,\n"
            "measurement_delay. Writes DIR/report.md, DIR/summary.json, the SVG plots and\n"
            "DIR/params_before.txt, DIR/params_after.txt.\n");
}

static double **alloc_rows(const ident_run *runs, size_t n)
{
    double **rows = calloc(n, sizeof *rows);
    if (rows == NULL) {
        return NULL;
    }
    for (size_t r = 0; r < n; ++r) {
        rows[r] = calloc(runs[r].n, sizeof **rows);
        if (rows[r] == NULL) {
            for (size_t k = 0; k < r; ++k) {
                free(rows[k]);
            }
            free(rows);
            return NULL;
        }
    }
    return rows;
}

static void free_rows(double **rows, size_t n)
{
    if (rows == NULL) {
        return;
    }
    for (size_t r = 0; r < n; ++r) {
        free(rows[r]);
    }
    free(rows);
}

/* Simulate runs[from .. to-1] with p into sim[], residuals into res[]. */
static int simulate_set(const model_params *p, const ident_run *runs, size_t from, size_t to,
                        unsigned substeps, double **sim, double **res)
{
    int status = 0;
    for (size_t r = from; r < to; ++r) {
        const int err = oe_simulate(p, &runs[r], substeps, sim[r]);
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

/* Share of the baseline residual (all runs) that the candidate's
 * sensitivity columns explain. */
static double signature_share(const trace_result *t, candidate_kind kind)
{
    const candidate_info *info = candidate_get(kind);
    const size_t n_runs = t->n_fit + t->n_hold;
    size_t total = 0;
    for (size_t r = 0; r < n_runs; ++r) {
        total += t->runs[r].n;
    }
    double *sig[CANDIDATE_MAX_PARAMS] = {NULL, NULL};
    double *resid = malloc(total * sizeof *resid);
    double *sim = malloc(total * sizeof *sim);
    double share = NAN;
    bool ok = resid != NULL && sim != NULL;
    for (size_t j = 0; ok && j < info->n_params; ++j) {
        sig[j] = malloc(total * sizeof *sig[j]);
        ok = sig[j] != NULL;
    }
    for (size_t j = 0; ok && j < info->n_params; ++j) {
        double theta[CANDIDATE_MAX_PARAMS] = {0.0, 0.0};
        const double h = SIGNATURE_STEP * info->scale[j];
        theta[j] = h;
        model_params p = t->before;
        candidate_apply(kind, theta, t->stiction_band_radps, &p.effects);
        size_t at = 0;
        for (size_t r = 0; r < n_runs && ok; ++r) {
            ok = oe_simulate(&p, &t->runs[r], t->base->substeps, sim + at) == 0;
            for (size_t i = 0; ok && i < t->runs[r].n; ++i) {
                sig[j][at + i] = (sim[at + i] - t->sim_before[r][i]) / h;
                resid[at + i] = t->resid_before[r][i];
            }
            at += t->runs[r].n;
        }
    }
    if (ok) {
        share = resid_explained(resid, (const double *const *)sig, info->n_params, total);
    }
    for (size_t j = 0; j < CANDIDATE_MAX_PARAMS; ++j) {
        free(sig[j]);
    }
    free(resid);
    free(sim);
    return share;
}

/* Grids of the equation-error start for the measurement candidates. */
#define OFFSET_GRID_RAD 0.05
#define OFFSET_GRID_STEP_RAD 0.0025
#define DELAY_GRID_SAMPLES 25u
/* Coarse step of the candidate's T sweep, in steps of the baseline grid. */
#define COARSE 5.0

static double qsb_of(const model_rig *r)
{
    return 0.5 * (double)r->rho_kgpm3 * (double)r->u_inf_mps * (double)r->u_inf_mps *
           (double)r->s_w_m2 * (double)r->b_w_m;
}

/* Equation-error SSE of the fit runs at the baseline T, or INFINITY. */
static double mse_at(const eqerr_signals *sig, size_t n_runs, model_params *shape)
{
    double x[LS_MAX_P] = {0}, sse;
    if (eqerr_sse(sig, n_runs, shape, x, &sse) != LS_OK) {
        return INFINITY;
    }
    return sse;
}

/*
 * Start of a candidate's output-error refit: the equation-error fit with the
 * effect included and T swept again, so that the e_i need not first unlearn
 * what they absorbed of the effect. Torque effects are linear in eq. (40):
 * one regressor per parameter (the model's own effect torque at unit size).
 * The measurement effects change the angle itself: a grid over the offset,
 * or over whole-sample delays, at the baseline T, then the sweep.
 * Returns 0 (start and theta filled) or -1.
 */
static int candidate_start(const trace_result *t, candidate_kind kind, model_params *start,
                           double *theta)
{
    const ident_fit_result *b = t->base;
    const size_t n = t->n_fit;
    eqerr_signals sig[IDENT_MAX_RUNS];
    ident_run shifted[IDENT_MAX_RUNS];
    double *extra[IDENT_MAX_RUNS][EQERR_MAX_EXTRA];
    double *phi_copy[IDENT_MAX_RUNS];
    memset(extra, 0, sizeof extra);
    memset(phi_copy, 0, sizeof phi_copy);
    size_t prepared = 0, shift = 0;
    int status = 0;
    const double qsb = qsb_of(&t->before.rig);
    *start = t->before;
    memset(theta, 0, CANDIDATE_MAX_PARAMS * sizeof *theta);

    if (kind == CANDIDATE_DELAY) {
        /* Whole-sample shifts: the true angle at i is the measured one at i + k. */
        double best = INFINITY;
        for (size_t k = 0; k <= DELAY_GRID_SAMPLES && status == 0; ++k) {
            for (size_t r = 0; r < n; ++r) {
                shifted[r] = t->runs[r];
                shifted[r].phi += k;
                shifted[r].u += k;
                shifted[r].n -= k;
            }
            for (prepared = 0; prepared < n; ++prepared) {
                if (eqerr_prepare(&shifted[prepared], b->sg_half, b->cl_window, &start->rig,
                                  &sig[prepared]) != 0) {
                    status = -1;
                    break;
                }
            }
            const double mse = status == 0 ? mse_at(sig, n, start) : HUGE_VAL;
            if (mse < best) {
                best = mse;
                shift = k;
            }
            for (size_t r = 0; r < prepared; ++r) {
                eqerr_signals_free(&sig[r]);
            }
            prepared = 0;
        }
        theta[0] = (double)shift * t->runs[0].dt;
    }
    for (size_t r = 0; r < n; ++r) {
        shifted[r] = t->runs[r];
        shifted[r].phi += shift;
        shifted[r].u += shift;
        shifted[r].n -= shift;
    }
    for (prepared = 0; status == 0 && prepared < n; ++prepared) {
        if (eqerr_prepare(&shifted[prepared], b->sg_half, b->cl_window, &start->rig,
                          &sig[prepared]) != 0) {
            status = -1;
            break;
        }
    }
    const size_t n_extra = kind == CANDIDATE_IMBALANCE ? 2u
                           : (kind == CANDIDATE_COULOMB || kind == CANDIDATE_QUADRATIC) ? 1u : 0u;
    for (size_t r = 0; status == 0 && r < n; ++r) {
        for (size_t j = 0; j < n_extra && status == 0; ++j) {
            extra[r][j] = malloc(sig[r].run->n * sizeof(double));
            if (extra[r][j] == NULL) {
                status = -1;
                break;
            }
            model_effects unit;
            memset(&unit, 0, sizeof unit);
            if (kind == CANDIDATE_COULOMB) {
                unit.coulomb_Nm = 1.0f;
                unit.stiction_band_radps = (real_t)t->stiction_band_radps;
            } else if (kind == CANDIDATE_QUADRATIC) {
                unit.quad_damping_Nms2 = 1.0f;
            } else {
                /* -sin(phi) and -cos(phi): theta = (A, B) of candidates.c */
                unit.imbalance_Nm = 1.0f;
                unit.imbalance_phase_rad = j == 0u ? 0.0f : 1.5707963f;
            }
            for (size_t i = 0; i < sig[r].run->n; ++i) {
                extra[r][j][i] = (double)model_effect_torque(&unit, (real_t)sig[r].phi[i],
                                                             (real_t)sig[r].phidot[i]) / qsb;
            }
            sig[r].extra[j] = extra[r][j];
        }
        sig[r].n_extra = n_extra;
    }
    if (status == 0 && kind == CANDIDATE_OFFSET) {
        /* measured = phi + delta: the regressors see phi = measured - delta. */
        for (size_t r = 0; r < n && status == 0; ++r) {
            phi_copy[r] = malloc(sig[r].run->n * sizeof(double));
            status = phi_copy[r] == NULL ? -1 : 0;
        }
        double best = INFINITY, best_delta = 0.0;
        const int steps = (int)floor(OFFSET_GRID_RAD / OFFSET_GRID_STEP_RAD + 0.5);
        for (int k = -steps; k <= steps && status == 0; ++k) {
            const double delta = (double)k * OFFSET_GRID_STEP_RAD;
            eqerr_signals moved[IDENT_MAX_RUNS];
            for (size_t r = 0; r < n; ++r) {
                moved[r] = sig[r];
                for (size_t i = 0; i < sig[r].run->n; ++i) {
                    phi_copy[r][i] = sig[r].phi[i] - delta;
                }
                moved[r].phi = phi_copy[r];
            }
            /* The T-independent X_vb follows the shifted angle (the cache is
             * shared with sig and refreshed again for the best offset below). */
            for (size_t r = 0; r < n; ++r) {
                eqerr_refresh(&moved[r], &start->rig);
            }
            const double mse = mse_at(moved, n, start);
            if (mse < best) {
                best = mse;
                best_delta = delta;
            }
        }
        for (size_t r = 0; r < n && status == 0; ++r) {
            for (size_t i = 0; i < sig[r].run->n; ++i) {
                sig[r].phi[i] -= best_delta;
            }
            eqerr_refresh(&sig[r], &start->rig);
        }
        theta[0] = best_delta;
    }
    if (status == 0) {
        /* T again, coarse to fine: steps of COARSE grid steps over the whole
         * grid, then single steps around the best. */
        const ident_fit_result *res = b;
        const double lo = res->sweep[0].T_s, hi = res->sweep[res->n_sweep - 1u].T_s;
        const double step = res->n_sweep > 1u ? res->sweep[1].T_s - res->sweep[0].T_s
                                              : t->runs[0].dt;
        eqerr_sweep_point *sweep = malloc(IDENT_MAX_SWEEP * sizeof *sweep);
        ls_result fit;
        size_t np;
        status = sweep == NULL ||
                         eqerr_sweep(sig, n, lo, COARSE * step, hi, start, &fit, sweep,
                                     IDENT_MAX_SWEEP, &np) != LS_OK
                     ? -1
                     : 0;
        if (status == 0) {
            const double fine_lo = fmax(lo, start->T_s - COARSE * step);
            const double fine_hi = fmin(hi, start->T_s + COARSE * step);
            status = eqerr_sweep(sig, n, fine_lo, step, fine_hi, start, &fit, sweep,
                                 IDENT_MAX_SWEEP, &np) != LS_OK
                         ? -1
                         : 0;
        }
        const size_t ne = eqerr_coeff_count(start->form, start->order);
        for (size_t j = 0; status == 0 && j < n_extra; ++j) {
            theta[j] = fit.x[ne + j];
        }
        free(sweep);
    }
    candidate_project(kind, theta);
    for (size_t r = 0; r < prepared; ++r) {
        eqerr_signals_free(&sig[r]);
    }
    for (size_t r = 0; r < n; ++r) {
        free(phi_copy[r]);
        for (size_t j = 0; j < EQERR_MAX_EXTRA; ++j) {
            free(extra[r][j]);
        }
    }
    return status;
}

/* Refit with candidate kind added and judge it on every run. */
static void evaluate_candidate(trace_result *t, trace_candidate *c, double **sim, double **res)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    const candidate_info *info = candidate_get(c->kind);
    c->explained = signature_share(t, c->kind);
    oe_setup setup;
    model_params start;
    double theta[CANDIDATE_MAX_PARAMS];
    if (candidate_start(t, c->kind, &start, theta) != 0) {
        c->fitted = false;
        c->why = "the equation-error start failed";
        return;
    }
    ident_oe_setup(t->base, &start, c->kind, &setup);
    memcpy(setup.candidate_start, theta, sizeof theta);
    setup.stiction_band_radps = t->stiction_band_radps;
    setup.max_iterations = CANDIDATE_ITERATIONS;
    int err = oe_fit(&setup, t->runs, t->n_fit, &c->oe);
    if (err == 0 && c->oe.sse > t->base->oe.sse) {
        /* The candidate model contains the baseline (size zero); a refit that
         * ended worse than that is replaced by it. */
        setup.start = t->before;
        memset(setup.candidate_start, 0, sizeof setup.candidate_start);
        setup.max_iterations = 0;
        err = oe_fit(&setup, t->runs, t->n_fit, &c->oe);
    }
    if (err != 0 ||
        simulate_set(&c->oe.params, t->runs, 0, n_runs, t->base->substeps, sim, res) != 0) {
        c->fitted = false;
        c->why = "the refit failed";
        return;
    }
    c->fitted = true;
    const size_t ne = c->oe.n_theta - info->n_params;
    double cov[CANDIDATE_MAX_PARAMS * CANDIDATE_MAX_PARAMS];
    for (size_t i = 0; i < info->n_params; ++i) {
        for (size_t j = 0; j < info->n_params; ++j) {
            cov[i * info->n_params + j] = c->oe.cov[(ne + i) * c->oe.n_theta + ne + j];
        }
    }
    candidate_values(c->kind, c->oe.theta + ne, cov, c->value, c->se);
    c->at_bound = candidate_at_bound(c->kind, c->oe.theta + ne);
    c->fit = trace_set_errors(t->runs, 0, t->n_fit, res);
    c->hold = trace_set_errors(t->runs, t->n_fit, n_runs, res);

    size_t n = 0;
    for (size_t r = 0; r < t->n_fit; ++r) {
        n += t->runs[r].n;
    }
    const double r1 = lag1(res, t->runs, 0, t->n_fit);
    double n_eff = (double)n * (1.0 - r1) / (1.0 + r1);
    n_eff = fmin(fmax(n_eff, (double)info->n_params + 2.0), (double)n);
    const double sse0 = sum_squares(t->resid_before, t->runs, 0, t->n_fit);
    const double sse1 = sum_squares(res, t->runs, 0, t->n_fit);
    c->delta_bic = n_eff * log(sse1 / sse0) + (double)info->n_params * log(n_eff);

    const bool significant = c->delta_bic < TRACE_DBIC_MAX;
    const bool predicts = c->hold.rms_rad < (1.0 - TRACE_HOLD_GAIN_MIN) * t->hold_before.rms_rad;
    c->accepted = !t->at_floor && !c->at_bound && significant && predicts;
    c->why = c->at_bound       ? "rejected: the fit wants the unphysical sign (ends at zero)"
             : !significant    ? "rejected: not significant (BIC falls by less than 10)"
             : !predicts       ? "rejected: held-out error falls by less than 20 %"
             : t->at_floor     ? "rejected: the baseline is already at the noise floor"
                               : "kept: significant, physical, predicts the held-out runs";
}

static void decide(trace_result *t)
{
    t->chosen = -1;
    for (size_t k = 0; k < t->n_cand; ++k) {
        const trace_candidate *c = &t->cand[k];
        if (c->accepted && (t->chosen < 0 || c->delta_bic < t->cand[t->chosen].delta_bic)) {
            t->chosen = (int)k;
        }
    }
    t->peak_hz = NAN;
    if (t->chosen >= 0) {
        t->effect = candidate_get(t->cand[t->chosen].kind)->name;
        t->after = t->cand[t->chosen].oe.params;
    } else if (t->at_floor) {
        t->effect = "none";
        t->after = t->before;
    } else {
        t->effect = "unexplained";
        t->after = t->before;
        if (t->spectrum.n_peaks > 0u) {
            t->peak_hz = t->spectrum.peak_hz[0];
        }
    }
}

/* Baseline residual: whiteness and spectrum over all runs, C_l residual. */
static int analyse_baseline(trace_result *t)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    size_t total = 0;
    for (size_t r = 0; r < n_runs; ++r) {
        total += t->runs[r].n;
    }
    double *all = malloc(total * sizeof *all);
    const double **rows = malloc(n_runs * sizeof *rows);
    size_t *lens = malloc(n_runs * sizeof *lens);
    int status = (all == NULL || rows == NULL || lens == NULL) ? -1 : 0;
    if (status == 0) {
        size_t at = 0;
        for (size_t r = 0; r < n_runs; ++r) {
            memcpy(all + at, t->resid_before[r], t->runs[r].n * sizeof *all);
            at += t->runs[r].n;
            rows[r] = t->resid_before[r];
            lens[r] = t->runs[r].n;
        }
        resid_whiteness_of(all, total, RESID_MAX_LAG, 20u, &t->white);
        status = resid_spectrum_of(rows, lens, n_runs, t->runs[0].dt, SPECTRUM_SEGMENT,
                                   SPECTRUM_MIN_HZ, &t->spectrum);
    }
    /* The equation-error residual in C_l of the baseline, every run. */
    double sum = 0.0;
    size_t count = 0;
    for (size_t r = 0; status == 0 && r < n_runs; ++r) {
        eqerr_signals sig;
        if (eqerr_prepare(&t->runs[r], t->base->sg_half, 0u, &t->before.rig, &sig) != 0) {
            status = -1;
            break;
        }
        eqerr_residual(&sig, &t->before, t->cl_resid[r]);
        for (size_t i = 0; i < t->runs[r].n; ++i) {
            sum += t->cl_resid[r][i] * t->cl_resid[r][i];
        }
        count += t->runs[r].n;
        eqerr_signals_free(&sig);
    }
    t->cl_resid_rms = count > 0u ? sqrt(sum / (double)count) : (double)NAN;
    free(all);
    free(rows);
    free(lens);
    return status;
}

static int parse_candidates(const char *text, trace_result *t)
{
    t->n_cand = 0;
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
        if (kind == CANDIDATE_NONE || t->n_cand == CANDIDATE_COUNT) {
            return -1;
        }
        for (size_t k = 0; k < t->n_cand; ++k) {
            if (t->cand[k].kind == kind) {
                return -1;
            }
        }
        t->cand[t->n_cand++].kind = kind;
        p += len + (comma != NULL);
    }
    return t->n_cand > 0u ? 0 : -1;
}

static int make_dir(const char *dir)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, CMD ": cannot create %s: %s\n", dir, strerror(errno));
        return -1;
    }
    return 0;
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
        const char *v = cli_value(CMD, argc, argv, &i);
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
                fprintf(stderr, CMD ": unknown structure '%s'\n", v);
                return -1;
            }
        } else if (strcmp(opt, "--t-grid") == 0) {
            if (ident_parse_grid(v, o) != 0) {
                fprintf(stderr, CMD ": --t-grid wants MIN:STEP:MAX in s, not '%s'\n", v);
                return -1;
            }
        } else if (strcmp(opt, "--candidates") == 0) {
            if (parse_candidates(v, t) != 0) {
                fprintf(stderr, CMD ": --candidates wants distinct names of the library, not '%s'\n",
                        v);
                return -1;
            }
        } else if (strcmp(opt, "--stiction-band") == 0) {
            if (cli_number(CMD, opt, v, &t->stiction_band_radps) != 0 ||
                !(t->stiction_band_radps >= 0.0)) {
                return -1;
            }
        } else {
            fprintf(stderr, CMD ": unknown option '%s'\n", opt);
            return -1;
        }
    }
    if (a->n_fit == 0u || a->n_hold == 0u || a->out == NULL) {
        fprintf(stderr, CMD ": --log, --holdout and --out are required\n");
        return -1;
    }
    return 0;
}

static void free_result(trace_result *t, size_t n_runs)
{
    free_rows(t->resid_before, n_runs);
    free_rows(t->resid_after, n_runs);
    free_rows(t->sim_before, n_runs);
    free_rows(t->sim_after, n_runs);
    free_rows(t->cl_resid, n_runs);
    resid_spectrum_free(&t->spectrum);
    free(t->base);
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
    if (simulate_set(&t->before, runs, 0, n_runs, t->base->substeps, t->sim_before,
                     t->resid_before) != 0) {
        fprintf(stderr, CMD ": the fitted baseline cannot simulate every run\n");
        return -1;
    }
    t->fit_before = trace_set_errors(runs, 0, t->n_fit, t->resid_before);
    t->hold_before = trace_set_errors(runs, t->n_fit, n_runs, t->resid_before);
    const double floor = TRACE_FLOOR_FACTOR * t->noise_floor_rad;
    t->at_floor = t->fit_before.rms_rad <= floor && t->hold_before.rms_rad <= floor;
    if (analyse_baseline(t) != 0) {
        fprintf(stderr, CMD ": out of memory in the residual analysis\n");
        return -1;
    }
    for (size_t k = 0; k < t->n_cand; ++k) {
        evaluate_candidate(t, &t->cand[k], t->sim_after, t->resid_after);
    }
    decide(t);
    /* The outputs show the chosen model's simulation (the baseline's otherwise). */
    simulate_set(&t->after, runs, 0, n_runs, t->base->substeps, t->sim_after, t->resid_after);
    t->fit_after = trace_set_errors(runs, 0, t->n_fit, t->resid_after);
    t->hold_after = trace_set_errors(runs, t->n_fit, n_runs, t->resid_after);
    return 0;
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
    t->n_cand = CANDIDATE_COUNT;
    for (size_t k = 0; k < CANDIDATE_COUNT; ++k) {
        t->cand[k].kind = (candidate_kind)k;
    }
    if (parse_args(argc, argv, &a, &o, t) != 0) {
        free(t);
        return 2;
    }
    const size_t n_runs = a.n_fit + a.n_hold;
    riglog logs[IDENT_MAX_RUNS];
    ident_run runs[IDENT_MAX_RUNS];
    if (ident_load_runs(a.logs, n_runs, logs, runs) != 0) {
        free(t);
        return 1;
    }
    t->runs = runs;
    t->n_fit = a.n_fit;
    t->n_hold = a.n_hold;
    model_rig_default(&t->before.rig);
    t->base = malloc(sizeof *t->base);
    t->resid_before = alloc_rows(runs, n_runs);
    t->resid_after = alloc_rows(runs, n_runs);
    t->sim_before = alloc_rows(runs, n_runs);
    t->sim_after = alloc_rows(runs, n_runs);
    t->cl_resid = alloc_rows(runs, n_runs);
    int status = 0;
    if (t->base == NULL || t->resid_before == NULL || t->resid_after == NULL ||
        t->sim_before == NULL || t->sim_after == NULL || t->cl_resid == NULL) {
        fprintf(stderr, CMD ": out of memory\n");
        status = 1;
    }
    if (status == 0 && (run_trace(t, &o) != 0 || make_dir(a.out) != 0 ||
                        trace_write_outputs(a.out, t) != 0)) {
        status = 1;
    }
    if (status == 0) {
        printf("%s: effect %s; held-out RMS %.3g -> %.3g rad, fit runs %.3g -> %.3g rad\n",
               a.out, t->effect, t->hold_before.rms_rad, t->hold_after.rms_rad,
               t->fit_before.rms_rad, t->fit_after.rms_rad);
    }
    free_result(t, n_runs);
    free(t);
    ident_free_runs(logs, n_runs);
    return status;
}
