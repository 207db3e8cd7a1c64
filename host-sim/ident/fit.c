/* Identification of the paper's model from runs (fit.h). */
#include "ident/fit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ident/sim.h"
#include "ident/smooth.h"

/* Halve the simulation step until it changes the angle by less than this:
 * an integration error of a few tenths of a count, systematic and smooth,
 * moves the output-error T by several ms (tests/test_oe_T.c: 0.3 counts at
 * 1 ms gave T 0.084 s for a true 0.080 s; at 0.5 ms, 0.02 counts, 0.078 s). */
#define STEP_ERROR_MAX_COUNTS 0.1
#define MAX_SUBSTEPS 16u

void ident_options_default(ident_options *o)
{
    memset(o, 0, sizeof *o);
    o->form = MODEL_CL_VORTEX;
    o->order = 5u;
    o->t_min = 0.05;
    o->t_step = 0.001;
    o->t_max = 0.2;
    o->cl_window_s = 0.05;
    o->refine = true;
    o->spread = true;
    o->max_iterations = 20;
}

int ident_parse_structure(const char *text, ident_options *o)
{
    char *end;
    if (strcmp(text, "linear") == 0) {
        o->form = MODEL_CL_VORTEX;
        o->order = 1u;
        return 0;
    }
    const char *digits = NULL;
    if (strncmp(text, "poly", 4) == 0) {
        o->form = MODEL_CL_VORTEX;
        digits = text + 4;
    } else if (strncmp(text, "static", 6) == 0) {
        o->form = MODEL_CL_STATIC;
        digits = text + 6;
    } else {
        return -1;
    }
    const long n = strtol(digits, &end, 10);
    if (*digits == '\0' || *end != '\0' || n < 1 || n > (long)MODEL_MAX_ORDER) {
        return -1;
    }
    o->order = (uint32_t)n;
    return 0;
}

int ident_parse_grid(const char *text, ident_options *o)
{
    double a, b, c;
    char tail;
    if (sscanf(text, "%lf:%lf:%lf%c", &a, &b, &c, &tail) != 3 || !(a > 0.0) || !(b > 0.0) ||
        !(c >= a) || c > MODEL_T_MAX_S) {
        return -1;
    }
    o->t_min = a;
    o->t_step = b;
    o->t_max = c;
    return 0;
}

static bool on_grid(double x, double dt)
{
    const double k = floor(x / dt + 0.5);
    return fabs(x - k * dt) <= 1e-9 * x;
}

/* Max |sim(k) - sim(2k)| over run 0 in counts, for the model p. */
static double step_error(const model_params *p, const ident_run *run, unsigned k, double quantum)
{
    double *a = malloc(run->n * sizeof *a), *b = malloc(run->n * sizeof *b);
    double worst = INFINITY;
    if (a != NULL && b != NULL && oe_simulate(p, run, k, a) == 0 &&
        oe_simulate(p, run, 2u * k, b) == 0) {
        worst = 0.0;
        for (size_t i = 0; i < run->n; ++i) {
            worst = fmax(worst, fabs(a[i] - b[i]));
        }
        worst /= quantum;
    }
    free(a);
    free(b);
    return worst;
}

unsigned ident_substeps(const model_params *p, const ident_run *run, double quantum,
                        double *step_error_counts)
{
    unsigned k = 1u;
    *step_error_counts = step_error(p, run, k, quantum);
    while (*step_error_counts > STEP_ERROR_MAX_COUNTS && k < MAX_SUBSTEPS) {
        k *= 2u;
        *step_error_counts = step_error(p, run, k, quantum);
    }
    return k;
}

void ident_oe_setup(const ident_fit_result *res, const model_params *start, oe_setup *setup)
{
    memset(setup, 0, sizeof *setup);
    setup->start = *start;
    const size_t ne = eqerr_coeff_count(start->form, start->order);
    for (size_t j = 0; j < ne; ++j) {
        /* A coefficient near zero still gets a step that moves C_l by 1e-5
         * where its regressor is typical (its RMS over the fit rows). */
        const double rms = res->eqfit.colnorm[j] / sqrt((double)res->eqfit_rows);
        setup->e_scale[j] = fmax(fabs((double)start->e[j]), 1e-5 / rms);
    }
    setup->stiction_band_radps = IDENT_STICTION_BAND_RADPS;
    /* T free over the equation-error sweep's range. */
    setup->fit_T = res->n_sweep > 0u;
    setup->T_min_s = res->n_sweep > 0u ? res->sweep[0].T_s : start->T_s;
    setup->T_max_s = res->n_sweep > 0u ? res->sweep[res->n_sweep - 1u].T_s : start->T_s;
    setup->substeps = res->substeps;
    setup->max_iterations = 20;
}

/* Each run alone at its own best T: the paper's error bounds (spread). */
static void run_spread(const eqerr_signals *sig, size_t n_runs, const ident_options *o,
                       ident_fit_result *res)
{
    res->has_spread = false;
    if (n_runs < 2u) {
        return;
    }
    const size_t ne = eqerr_coeff_count(res->eq.form, res->eq.order);
    eqerr_sweep_point *sweep = malloc(IDENT_MAX_SWEEP * sizeof *sweep);
    if (sweep == NULL) {
        return;
    }
    res->T_spread = 0.0;
    memset(res->e_spread, 0, sizeof res->e_spread);
    bool any = false;
    for (size_t r = 0; r < n_runs; ++r) {
        model_params alone = res->eq;
        ls_result fit;
        size_t np;
        if (eqerr_sweep(&sig[r], 1u, o->t_min, o->t_step, o->t_max, &alone, &fit, sweep,
                        IDENT_MAX_SWEEP, &np) != LS_OK) {
            continue;
        }
        any = true;
        res->T_spread = fmax(res->T_spread, fabs(alone.T_s - res->eq.T_s));
        for (size_t j = 0; j < ne; ++j) {
            res->e_spread[j] = fmax(res->e_spread[j], fabs(fit.x[j] - res->eqfit.x[j]));
        }
    }
    res->has_spread = any;
    free(sweep);
}

/* The C_l bound of eq. (49) on the pointwise C_l of eq. (40). */
static void cl_bound(const eqerr_signals *sig, size_t n_runs, ident_fit_result *res)
{
    res->cl_bound = 0.0;
    double sum = 0.0;
    size_t count = 0;
    for (size_t r = 0; r < n_runs; ++r) {
        double *cres = malloc(sig[r].run->n * sizeof *cres);
        if (cres == NULL) {
            continue;
        }
        res->cl_bound = fmax(res->cl_bound, eqerr_residual(&sig[r], &res->eq, cres));
        for (size_t i = 0; i < sig[r].run->n; ++i) {
            sum += cres[i] * cres[i];
        }
        count += sig[r].run->n;
        free(cres);
    }
    res->cl_rms = count > 0u ? sqrt(sum / (double)count) : (double)NAN;
}

int ident_fit(const ident_run *runs, size_t n_runs, const model_rig *rig, const ident_options *o,
              ident_fit_result *res, char err[IDENT_ERR_LEN])
{
    memset(res, 0, sizeof *res);
    if (n_runs == 0u || n_runs > IDENT_MAX_RUNS) {
        snprintf(err, IDENT_ERR_LEN, "need 1 to %u runs", IDENT_MAX_RUNS);
        return -1;
    }
    const double dt = runs[0].dt;
    double quantum = 0.0;
    for (size_t r = 0; r < n_runs; ++r) {
        if (fabs(runs[r].dt - dt) > 1e-9 * dt) {
            snprintf(err, IDENT_ERR_LEN, "%s: sample step %g s differs from %g s of %s",
                     runs[r].name, runs[r].dt, dt, runs[0].name);
            return -1;
        }
        quantum = fmax(quantum, runs[r].quantum);
    }
    if (!on_grid(o->t_min, dt) || !on_grid(o->t_step, dt)) {
        snprintf(err, IDENT_ERR_LEN, "T grid %g:%g:%g is not in whole sample steps of %g s",
                 o->t_min, o->t_step, o->t_max, dt);
        return -1;
    }
    /* Without an encoder count in the log, assume the rig's 16384 counts per revolution. */
    quantum = quantum > 0.0 ? quantum : 2.0 * 3.14159265358979323846 / 16384.0;
    res->sg_half = o->sg_half > 0u ? o->sg_half
                                   : sg_choose_half(quantum / sqrt(12.0), IDENT_PHIDDOT_NOISE, dt);
    res->phiddot_noise = quantum / sqrt(12.0) * sg_second_derivative_gain(res->sg_half, dt);
    res->cl_window = (size_t)floor(o->cl_window_s / dt + 0.5);

    eqerr_signals sig[IDENT_MAX_RUNS];
    size_t prepared = 0;
    int status = 0;
    for (; prepared < n_runs; ++prepared) {
        if (runs[prepared].n <= 2u * res->sg_half + res->cl_window + 1u ||
            eqerr_prepare(&runs[prepared], res->sg_half, res->cl_window, rig, &sig[prepared]) != 0) {
            snprintf(err, IDENT_ERR_LEN, "%s: too short (%zu samples) for the derivative window",
                     runs[prepared].name, runs[prepared].n);
            status = -1;
            break;
        }
    }
    if (status == 0) {
        memset(&res->eq, 0, sizeof res->eq);
        res->eq.rig = *rig;
        res->eq.form = o->form;
        res->eq.order = o->order;
        const int e = eqerr_sweep(sig, n_runs, o->t_min, o->t_step, o->t_max, &res->eq,
                                  &res->eqfit, res->sweep, IDENT_MAX_SWEEP, &res->n_sweep);
        if (e != LS_OK) {
            snprintf(err, IDENT_ERR_LEN, "equation-error fit failed (%s)",
                     e == LS_ERANK ? "regressors rank deficient at every T" : "no memory");
            status = -1;
        }
    }
    if (status == 0) {
        for (size_t r = 0; r < n_runs; ++r) {
            res->eqfit_rows += runs[r].n - res->cl_window;
        }
        if (o->spread) {
            run_spread(sig, n_runs, o, res);
        }
        cl_bound(sig, n_runs, res);
        res->substeps = ident_substeps(&res->eq, &runs[0], quantum, &res->step_error_counts);
        res->final = res->eq;
        if (o->refine) {
            oe_setup setup;
            ident_oe_setup(res, &res->eq, &setup);
            setup.max_iterations = o->max_iterations;
            if (oe_fit(&setup, runs, n_runs, &res->oe) == 0) {
                res->refined = true;
                res->final = res->oe.params;
            } else {
                snprintf(err, IDENT_ERR_LEN, "output-error refinement failed");
                status = -1;
            }
        }
    }
    for (size_t r = 0; r < prepared; ++r) {
        eqerr_signals_free(&sig[r]);
    }
    return status;
}
