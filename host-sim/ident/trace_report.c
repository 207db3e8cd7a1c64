/* Outputs of rollsim trace: report.md, summary.json, parameter files, SVG plots. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "ident/report.h"
#include "ident/trace.h"
#include "paramfile.h"
#include "svgplot.h"

static void json_number(FILE *f, double v)
{
    if (isfinite(v)) {
        fprintf(f, "%.9g", v);
    } else {
        fprintf(f, "null");
    }
}

static void json_errors(FILE *f, const char *key, const trace_errors *e)
{
    fprintf(f, "    \"%s\": {\"rms_rad\": ", key);
    json_number(f, e->rms_rad);
    fprintf(f, ", \"max_rad\": ");
    json_number(f, e->max_rad);
    fprintf(f, ", \"fit_pct\": ");
    json_number(f, e->fit_pct);
    fprintf(f, "}");
}

/* Kept effect k of the final model: its values and standard errors in the
 * final (joint) fit. */
static void kept_values(const trace_result *t, size_t k, double *value, double *se)
{
    trace_effect_values(t->model_oe, &t->kept, k, value, se);
}

static void json_values(FILE *f, candidate_kind kind, const double *v)
{
    fprintf(f, "{");
    for (size_t j = 0; j < candidate_value_count(kind); ++j) {
        fprintf(f, "%s\"%s\": ", j ? ", " : "", candidate_value_name(kind, j));
        json_number(f, v[j]);
    }
    fprintf(f, "}");
}

static void json_string_or_null(FILE *f, const char *s)
{
    if (s != NULL) {
        fprintf(f, "\"%s\"", s);
    } else {
        fprintf(f, "null");
    }
}

static size_t coeff_count(const model_params *p)
{
    return eqerr_coeff_count(p->form, p->order);
}

static void write_summary_effects(FILE *f, const trace_result *t)
{
    double value[CANDIDATE_MAX_PARAMS] = {0}, se[CANDIDATE_MAX_PARAMS] = {0};
    fprintf(f, "{\n  \"effect\": \"%s\",\n  \"effect_params\": ", t->effect);
    if (t->kept.n > 0u) {
        kept_values(t, 0, value, se);
    }
    const candidate_kind first = t->kept.n > 0u ? t->kept.kind[0] : CANDIDATE_NONE;
    json_values(f, first, value);
    fprintf(f, ",\n  \"effect_params_se\": ");
    json_values(f, first, se);
    fprintf(f, ",\n  \"effects\": [");
    for (size_t k = 0; k < t->kept.n; ++k) {
        kept_values(t, k, value, se);
        fprintf(f, "%s\n    {\"name\": \"%s\", \"params\": ", k ? "," : "",
                candidate_get(t->kept.kind[k])->name);
        json_values(f, t->kept.kind[k], value);
        fprintf(f, ", \"se\": ");
        json_values(f, t->kept.kind[k], se);
        fprintf(f, "}");
    }
    fprintf(f, "%s],\n  \"partly_explained\": %s", t->kept.n > 0u ? "\n  " : "",
            t->partly_explained ? "true" : "false");
    fprintf(f, ",\n  \"unexplained_peaks\": [");
    for (size_t k = 0; k < t->n_peaks; ++k) {
        fprintf(f, "%s{\"hz\": ", k ? ", " : "");
        json_number(f, t->peak_hz[k]);
        fprintf(f, ", \"share\": ");
        json_number(f, t->peak_share[k]);
        fprintf(f, "}");
    }
    fprintf(f, "],\n  \"unexplained_peak_hz\": ");
    json_number(f, t->n_peaks > 0u ? t->peak_hz[0] : (double)NAN);
}

static void write_summary_model(FILE *f, const trace_result *t)
{
    fprintf(f, ",\n  \"T_s\": ");
    json_number(f, t->model_oe->T_s);
    fprintf(f, ",\n  \"T_interval_s\": [");
    json_number(f, t->model_oe->T_lo_s);
    fprintf(f, ", ");
    json_number(f, t->model_oe->T_hi_s);
    fprintf(f, "],\n  \"T_warning\": ");
    json_string_or_null(f, t->model_oe->T_warning);
    fprintf(f, ",\n  \"e\": [");
    for (size_t j = 0; j < coeff_count(&t->after); ++j) {
        fprintf(f, "%s", j ? ", " : "");
        json_number(f, (double)t->after.e[j]);
    }
    fprintf(f, "],\n  \"e_se\": [");
    for (size_t j = 0; j < coeff_count(&t->after); ++j) {
        fprintf(f, "%s", j ? ", " : "");
        json_number(f, t->model_oe->se[j]);
    }
    fprintf(f, "],\n  \"noise_floor_rad\": ");
    json_number(f, t->noise_floor_rad);
}

static void write_summary_candidates(FILE *f, const trace_result *t)
{
    fprintf(f, ",\n  \"candidates\": [\n");
    for (size_t k = 0; k < t->n_eval; ++k) {
        const trace_candidate *d = &t->eval[k];
        fprintf(f, "    {\"name\": \"%s\", \"step\": %zu, \"fitted\": %s, \"accepted\": %s",
                candidate_get(d->kind)->name, d->step, d->fitted ? "true" : "false",
                d->accepted ? "true" : "false");
        fprintf(f, ", \"delta_bic\": ");
        json_number(f, d->fitted ? d->delta_bic : (double)NAN);
        fprintf(f, ", \"holdout_rms_rad\": ");
        json_number(f, d->fitted ? d->hold.rms_rad : (double)NAN);
        fprintf(f, ", \"holdout_gain\": ");
        json_number(f, d->fitted ? d->hold_gain : (double)NAN);
        fprintf(f, ", \"size_share\": ");
        json_number(f, d->fitted ? d->size_share : (double)NAN);
        fprintf(f, ", \"e_shift\": ");
        json_number(f, d->fitted ? d->e_shift : (double)NAN);
        fprintf(f, ", \"own_rad\": ");
        json_number(f, d->fitted ? d->own_rad : (double)NAN);
        fprintf(f, ", \"cv_gain\": ");
        json_number(f, d->cv.done ? d->cv.gain : (double)NAN);
        fprintf(f, ", \"cv_runs_better\": %zu, \"cv_boot_lo\": ", d->cv.runs_better);
        json_number(f, d->cv.done ? d->cv.boot_lo : (double)NAN);
        fprintf(f, ", \"signature_share\": ");
        json_number(f, d->explained);
        fprintf(f, ", \"iterations\": %d, \"simulations\": %d, \"params\": ", d->oe.iterations,
                d->oe.simulations);
        json_values(f, d->fitted ? d->kind : CANDIDATE_NONE, d->value);
        fprintf(f, ", \"why\": \"%s\"}%s\n", d->why != NULL ? d->why : "",
                k + 1u < t->n_eval ? "," : "");
    }
    fprintf(f, "  ]\n}\n");
}

static void write_summary(FILE *f, const trace_result *t)
{
    write_summary_effects(f, t);
    fprintf(f, ",\n  \"rms_before_rad\": ");
    json_number(f, t->hold_before.rms_rad);
    fprintf(f, ",\n  \"rms_after_rad\": ");
    json_number(f, t->hold_after.rms_rad);
    fprintf(f, ",\n  \"fit_rms_before_rad\": ");
    json_number(f, t->fit_before.rms_rad);
    fprintf(f, ",\n  \"fit_rms_after_rad\": ");
    json_number(f, t->fit_after.rms_rad);
    write_summary_model(f, t);
    fprintf(f, ",\n  \"errors\": {\n");
    json_errors(f, "fit_before", &t->fit_before);
    fprintf(f, ",\n");
    json_errors(f, "fit_after", &t->fit_after);
    fprintf(f, ",\n");
    json_errors(f, "holdout_before", &t->hold_before);
    fprintf(f, ",\n");
    json_errors(f, "holdout_after", &t->hold_after);
    fprintf(f, "\n  },\n  \"ljung_box_p\": ");
    json_number(f, t->white.lb_p_value);
    fprintf(f, ",\n  \"spectral_peaks_hz\": [");
    for (size_t k = 0; k < t->spectrum.n_peaks; ++k) {
        fprintf(f, "%s", k ? ", " : "");
        json_number(f, t->spectrum.peak_hz[k]);
    }
    fprintf(f, "]");
    write_summary_candidates(f, t);
}

static void errors_row(FILE *f, const char *set, const trace_errors *b, const trace_errors *a)
{
    fprintf(f, "| %s | %.3g | %.3g | %.3g | %.3g | %.1f | %.1f |\n", set, b->rms_rad, a->rms_rad,
            b->max_rad, a->max_rad, b->fit_pct, a->fit_pct);
}

/* The final model at the top: effects, T, e_i, each with its standard error. */
static void report_model(FILE *f, const trace_result *t)
{
    fprintf(f, "## Final model\n\n");
    if (t->kept.n == 0u) {
        fprintf(f, "The paper's model with no added effect.\n\n");
    }
    for (size_t k = 0; k < t->kept.n; ++k) {
        double value[CANDIDATE_MAX_PARAMS], se[CANDIDATE_MAX_PARAMS];
        kept_values(t, k, value, se);
        const candidate_kind kind = t->kept.kind[k];
        fprintf(f, "- **%s** (%s):", candidate_get(kind)->name, candidate_get(kind)->what);
        for (size_t j = 0; j < candidate_value_count(kind); ++j) {
            fprintf(f, " %s = %.5g", candidate_value_name(kind, j), value[j]);
            if (isfinite(se[j])) {
                fprintf(f, " +- %.2g", se[j]);
            } else {
                fprintf(f, " (held in the fit: no standard error)");
            }
            fputs(j + 1u < candidate_value_count(kind) ? "," : "\n", f);
        }
    }
    fprintf(f, "%sT = %.4f s (within the cost's noise: %.4f .. %.4f s)%s%s\n\n",
            t->kept.n > 0u ? "\n" : "", t->after.T_s, t->model_oe->T_lo_s, t->model_oe->T_hi_s,
            t->model_oe->T_warning != NULL ? "; warning: " : "",
            t->model_oe->T_warning != NULL ? t->model_oe->T_warning : "");
    fprintf(f, "| coefficient | value | standard error |\n|---|---|---|\n");
    for (size_t j = 0; j < coeff_count(&t->after); ++j) {
        fprintf(f, "| e%zu (%s) | %.6g | %.2g |\n", j, report_coeff_unit(&t->after, j),
                (double)t->after.e[j], t->model_oe->se[j]);
    }
    fprintf(f, "\nStandard errors assume a white residual and are optimistic.\n\n");
}

static void report_peaks(FILE *f, const trace_result *t)
{
    if (t->n_peaks == 0u) {
        fprintf(f, "What re-tuning the model cannot produce has no dominant spectral peak.\n\n");
        return;
    }
    fprintf(f, "Removing what re-tuning the model (its e_i, T and kept effects) could produce\n"
               "leaves %.0f %% of the residual energy; its strongest peaks:",
            100.0 * t->projected_share);
    for (size_t k = 0; k < t->n_peaks; ++k) {
        fprintf(f, " **%.2f Hz** (%.1f %% of the residual energy)%s", t->peak_hz[k],
                100.0 * t->peak_share[k], k + 1u < t->n_peaks ? "," : ".");
    }
    fprintf(f, " Nothing in the model produces these: look for a forcing or a mode there\n"
               "(tunnel unsteadiness, a structural mode, a drive).");
    if (isfinite(t->model_hz)) {
        fprintf(f, " The model's own oscillation (%.2f Hz) and its band are not among them.",
                t->model_hz);
    }
    fprintf(f, "\n\n");
}

static void report_finding(FILE *f, const trace_result *t)
{
    fprintf(f, "## Finding: `%s`%s\n\n", t->effect,
            t->partly_explained ? ", partly explained" : "");
    if (t->kept.n > 0u) {
        fprintf(f, "The model lacks");
        for (size_t k = 0; k < t->kept.n; ++k) {
            fprintf(f, "%s **%s**", k == 0u ? "" : k + 1u < t->kept.n ? "," : " and",
                    candidate_get(t->kept.kind[k])->name);
        }
        fprintf(f, " (kept in this order, all refitted together). The effects are now part of\n"
                   "the model (params_after.txt); the board runs them through the same model\n"
                   "library.\n\n");
        if (t->partly_explained) {
            fprintf(f, "**Partly explained**: the residual left (RMS %.3g rad fit, %.3g rad "
                       "held-out) stays\nabove %.0f quantization floors (q/sqrt(12) = %.3g rad). ",
                    t->fit_after.rms_rad, t->hold_after.rms_rad, TRACE_PARTLY_FACTOR,
                    t->noise_floor_rad);
            report_peaks(f, t);
        }
    } else if (t->at_floor) {
        fprintf(f, "The residual is at the noise floor: RMS %.3g rad (fit) and %.3g rad\n"
                   "(held-out) against a quantization floor q/sqrt(12) = %.3g rad. Nothing is\n"
                   "missing that these runs can show; no candidate was tried.\n\n",
                t->fit_before.rms_rad, t->hold_before.rms_rad, t->noise_floor_rad);
    } else {
        fprintf(f, "No candidate explains the residual, and it is well above the noise floor\n"
                   "(RMS %.3g rad held-out against q/sqrt(12) = %.3g rad). ",
                t->hold_before.rms_rad, t->noise_floor_rad);
        report_peaks(f, t);
    }
}

static void report_candidates(FILE *f, const trace_result *t)
{
    fprintf(f, "### Candidates\n\n"
               "Step k adds a candidate to the k effects kept before; all are refitted together\n"
               "with the e_i and T. Signature share: the part of the step's residual energy that\n"
               "a least-squares combination of the effect's sensitivity explains. Own: the RMS\n"
               "change of the simulated angle the effect itself makes, in quantization floors\n"
               "(below %.0f: too small to matter). Size share: the size against its plausible\n"
               "bound (above 1: implausible). e shift: how far the re-tuned e_i and T alone move\n"
               "the simulated angle, over the motion's RMS (above %.2f: the effect is cancelled\n"
               "by them). CV: leave-one-run-out over every run, gain and runs better; boot: lower\n"
               "5 %% bound of the mean left-out loss difference (rad^2).\n\n"
               "| step | candidate | signature share | size | held-out RMS (rad) | held-out gain |"
               " own | size share | e shift | CV gain (runs better) | boot | dBIC | verdict |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
            TRACE_OWN_FLOORS_MIN, TRACE_E_SHIFT_MAX);
    for (size_t k = 0; k < t->n_eval; ++k) {
        const trace_candidate *d = &t->eval[k];
        fprintf(f, "| %zu | %s | %.3f | ", d->step, candidate_get(d->kind)->name, d->explained);
        if (!d->fitted) {
            fprintf(f, "- | - | - | - | - | - | - | - | - | %s |\n", d->why);
            continue;
        }
        for (size_t j = 0; j < candidate_value_count(d->kind); ++j) {
            fprintf(f, "%s%s = %.4g", j ? ", " : "", candidate_value_name(d->kind, j), d->value[j]);
            if (isfinite(d->se[j])) {
                fprintf(f, " +- %.2g", d->se[j]);
            }
        }
        fprintf(f, " | %.3g | %.2f | %.1f | %.2f | %.2f | ", d->hold.rms_rad, d->hold_gain,
                d->own_rad / t->noise_floor_rad, d->size_share, d->e_shift);
        if (d->cv.done) {
            fprintf(f, "%.2f (%zu of %zu) | %.3g | ", d->cv.gain, d->cv.runs_better, d->cv.n_runs,
                    d->cv.boot_lo);
        } else {
            fprintf(f, "- | - | ");
        }
        fprintf(f, "%.1f | %s |\n", d->delta_bic, d->why);
    }
    fprintf(f,
            "\nSelection rule (forward stepwise): a candidate is screened on the held-out runs\n"
            "(size not on its physical bound, large enough to move the angle, plausible for the\n"
            "rig, not cancelled by the e_i, held-out RMS down by at least %.0f %%), then the best\n"
            "screened one is\n"
            "cross-validated: each run predicted by the models with and without it fitted on\n"
            "the other runs; kept when the left-out RMS falls by at least %.0f %%, on every run,\n"
            "and the block bootstrap's lower bound of the mean improvement is above zero. The\n"
            "dBIC column (effective sample count) is shown for comparison only: on a smooth\n"
            "residual it rejects real effects. When the baseline RMS is within %.1f\n"
            "quantization floors nothing is tried (`none`).\n\n",
            100.0 * TRACE_HOLD_GAIN_MIN, 100.0 * TRACE_HOLD_GAIN_MIN, TRACE_FLOOR_FACTOR);
}

static void write_report(FILE *f, const trace_result *t)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    fprintf(f, "# Residual tracing\n\n");
    report_model(f, t);
    fprintf(f, "Fit runs:");
    for (size_t r = 0; r < t->n_fit; ++r) {
        fprintf(f, " `%s` (run%zu.svg)", t->runs[r].name, r + 1u);
    }
    fprintf(f, ". Held-out runs:");
    for (size_t r = t->n_fit; r < n_runs; ++r) {
        fprintf(f, " `%s` (run%zu.svg)", t->runs[r].name, r + 1u);
    }
    fprintf(f, ".\n\n");
    report_finding(f, t);
    fprintf(f, "## Error before and after\n\n"
               "| runs | RMS before (rad) | RMS after (rad) | max before (rad) | max after (rad) |"
               " fit %% before | fit %% after |\n|---|---|---|---|---|---|---|\n");
    errors_row(f, "fit", &t->fit_before, &t->fit_after);
    errors_row(f, "held-out", &t->hold_before, &t->hold_after);
    fprintf(f, "\nFit %% is 100 (1 - |y - yhat| / |y - mean(y)|), averaged over the runs.\n\n");

    fprintf(f, "## Evidence\n\n### The baseline residual\n\n");
    fprintf(f,
            "Whiteness: %zu of %zu autocorrelation lags lie outside the 95 %% band +-%.3g\n"
            "(acf.svg); Ljung-Box Q = %.4g over %zu lags, p = %.3g (%s).\n",
            t->white.outside_band, t->white.max_lag, t->white.band, t->white.ljung_box,
            t->white.lb_lags, t->white.lb_p_value,
            t->white.lb_p_value < 0.05 ? "not white: structure is left" : "white");
    fprintf(f, "Equation-error residual in C_l (pointwise eq. 40): RMS %.3g.\n", t->cl_resid_rms);
    fprintf(f, "Spectrum (spectrum.svg, Welch, Hann window, before any projection):");
    if (t->spectrum.n_peaks == 0u) {
        fprintf(f, " no peak 10x above the median.\n\n");
    }
    for (size_t k = 0; k < t->spectrum.n_peaks; ++k) {
        fprintf(f, " %.2f Hz (%.0fx median)%s", t->spectrum.peak_hz[k], t->spectrum.peak_ratio[k],
                k + 1u < t->spectrum.n_peaks ? "," : ".\n\n");
    }
    report_candidates(f, t);
    fprintf(f, "## Plots\n\n");
    for (size_t r = 0; r < n_runs; ++r) {
        fprintf(f, "![run %zu](run%zu.svg)\n", r + 1u, r + 1u);
    }
    fprintf(f, "![residual](residual.svg)\n![autocorrelation](acf.svg)\n"
               "![spectrum](spectrum.svg)\n![MSE vs T](mse_vs_T.svg)\n\n");
    report_identification(f, t->base, t->runs, t->n_fit);
}

static double *time_axis(const ident_run *run)
{
    double *x = malloc(run->n * sizeof *x);
    for (size_t i = 0; x != NULL && i < run->n; ++i) {
        x[i] = (double)i * run->dt;
    }
    return x;
}

static int plot_run(const char *dir, const trace_result *t, size_t r)
{
    const ident_run *run = &t->runs[r];
    double *x = time_axis(run);
    if (x == NULL) {
        return -1;
    }
    const svg_series angle[] = {
        {x, run->phi, run->n, "measured", "#000000", 0},
        {x, t->sim_before[r], run->n, "baseline model", NULL, 0},
        {x, t->sim_after[r], run->n, "after tracing", NULL, 1},
    };
    const svg_series error[] = {
        {x, t->resid_before[r], run->n, "baseline error", NULL, 0},
        {x, t->resid_after[r], run->n, "error after", NULL, 1},
    };
    const svg_panel panels[] = {{"roll angle (rad)", angle, 3, 0},
                                {"measured - simulated (rad)", error, 2, 0}};
    char title[512], path[4200];
    snprintf(title, sizeof title, "%s (%s run): measured vs simulated", run->name,
             r < t->n_fit ? "fit" : "held-out");
    const svg_figure fig = {title, "time (s)", panels, 2};
    snprintf(path, sizeof path, "%s/run%zu.svg", dir, r + 1u);
    const int err = svg_write(path, &fig);
    free(x);
    return err;
}

/* The angle residual of every run before (the baseline) and after tracing,
 * each in a panel at its own scale (after is the smaller by the effect's
 * size), and the baseline's equation-error C_l residual. */
static int plot_residuals(const char *dir, const trace_result *t)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    svg_series *before = calloc(n_runs, sizeof *before), *after = calloc(n_runs, sizeof *after);
    svg_series *cl = calloc(n_runs, sizeof *cl);
    double **x = calloc(n_runs, sizeof *x);
    char (*labels)[48] = calloc(n_runs, sizeof *labels);
    int err = (before == NULL || after == NULL || cl == NULL || x == NULL || labels == NULL) ? -1 : 0;
    for (size_t r = 0; err == 0 && r < n_runs; ++r) {
        x[r] = time_axis(&t->runs[r]);
        err = x[r] == NULL ? -1 : 0;
        snprintf(labels[r], sizeof labels[r], "run %zu%s", r + 1u, r < t->n_fit ? "" : " (held-out)");
        before[r] = (svg_series){x[r], t->resid_before[r], t->runs[r].n, labels[r], NULL, 0};
        after[r] = (svg_series){x[r], t->resid_after[r], t->runs[r].n, labels[r], NULL, 0};
        cl[r] = (svg_series){x[r], t->cl_resid[r], t->runs[r].n, labels[r], NULL, 0};
    }
    if (err == 0) {
        const svg_panel panels[] = {{"angle residual, baseline (rad)", before, n_runs, 0},
                                    {"angle residual, after tracing (rad)", after, n_runs, 0},
                                    {"C_l residual, eq. (40), baseline (1)", cl, n_runs, 0}};
        const svg_figure fig = {"Residuals before and after tracing", "time (s)", panels, 3};
        char path[4200];
        snprintf(path, sizeof path, "%s/residual.svg", dir);
        err = svg_write(path, &fig);
    }
    for (size_t r = 0; x != NULL && r < n_runs; ++r) {
        free(x[r]);
    }
    free(x);
    free(before);
    free(after);
    free(cl);
    free(labels);
    return err;
}

static int plot_acf(const char *dir, const trace_result *t)
{
    const size_t n = t->white.max_lag + 1u;
    double lag[RESID_MAX_LAG + 1u], hi[RESID_MAX_LAG + 1u], lo[RESID_MAX_LAG + 1u];
    for (size_t k = 0; k < n; ++k) {
        lag[k] = (double)k * t->runs[0].dt;
        hi[k] = t->white.band;
        lo[k] = -t->white.band;
    }
    const svg_series s[] = {{lag, t->white.acf, n, "baseline residual", NULL, 0},
                            {lag, t->white_after.acf, t->white_after.max_lag + 1u,
                             "after tracing", NULL, 1},
                            {lag, hi, n, "95 % band (white)", "#888888", 1},
                            {lag, lo, n, NULL, "#888888", 1}};
    const svg_panel panel = {"autocorrelation (1)", s, 4, 0};
    const svg_figure fig = {"Residual autocorrelation before and after tracing", "lag (s)",
                            &panel, 1};
    char path[4200];
    snprintf(path, sizeof path, "%s/acf.svg", dir);
    return svg_write(path, &fig);
}

/* log10 of the PSD up to 100 Hz (the rig's dynamics and any forcing of
 * interest) into a new array, *n its length; NULL when out of memory. */
static double *log_psd(const resid_spectrum *s, size_t *n)
{
    *n = 0;
    while (*n < s->n_freq && s->freq_hz[*n] <= 100.0) {
        ++*n;
    }
    double *y = malloc((*n > 0u ? *n : 1u) * sizeof *y);
    for (size_t k = 0; y != NULL && k < *n; ++k) {
        y[k] = log10(fmax(s->psd[k], 1e-30));
    }
    return y;
}

static int plot_spectrum(const char *dir, const trace_result *t)
{
    size_t n_before, n_after;
    double *before = log_psd(&t->spectrum, &n_before);
    double *after = log_psd(&t->spectrum_after, &n_after);
    int err = -1;
    if (before != NULL && after != NULL) {
        const svg_series s[] = {
            {t->spectrum.freq_hz, before, n_before, "baseline residual", NULL, 0},
            {t->spectrum_after.freq_hz, after, n_after, "after tracing", NULL, 1}};
        const svg_panel panel = {"log10 PSD (rad^2/Hz)", s, 2, 0};
        const svg_figure fig = {"Residual spectrum before and after tracing (Welch, Hann)",
                                "frequency (Hz)", &panel, 1};
        char path[4200];
        snprintf(path, sizeof path, "%s/spectrum.svg", dir);
        err = svg_write(path, &fig);
    }
    free(before);
    free(after);
    return err;
}

static int plot_sweep(const char *dir, const trace_result *t)
{
    const ident_fit_result *b = t->base;
    double T[IDENT_MAX_SWEEP], mse[IDENT_MAX_SWEEP];
    for (size_t k = 0; k < b->n_sweep; ++k) {
        T[k] = b->sweep[k].T_s;
        mse[k] = b->sweep[k].mse;
    }
    const svg_series s = {T, mse, b->n_sweep, "equation-error MSE", NULL, 0};
    const svg_panel panel = {"mean squared C_l error (1)", &s, 1, 1};
    const svg_figure fig = {"Equation-error MSE vs T (the paper's Fig. 4)", "T (s)", &panel, 1};
    char path[4200];
    snprintf(path, sizeof path, "%s/mse_vs_T.svg", dir);
    return svg_write(path, &fig);
}

static int write_text(const char *dir, const char *name, const trace_result *t,
                      void (*body)(FILE *, const trace_result *))
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        fprintf(stderr, "trace: cannot create %s\n", path);
        return -1;
    }
    body(f, t);
    if (atomic_commit(&af) != 0) {
        fprintf(stderr, "trace: cannot write %s\n", path);
        return -1;
    }
    return 0;
}

static int write_params(const char *dir, const char *name, const model_params *p,
                        const char *comment)
{
    char path[4200], err[PARAMFILE_ERR_LEN];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (paramfile_write(path, p, comment, err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

int trace_write_outputs(const char *dir, const trace_result *t)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    int err = write_params(dir, "params_before.txt", &t->before,
                           "rollsim trace: the paper's model fitted to the --log runs");
    if (err == 0) {
        char comment[256];
        snprintf(comment, sizeof comment, "rollsim trace: after tracing (effect: %s%s)", t->effect,
                 t->partly_explained ? ", partly explained" : "");
        err = write_params(dir, "params_after.txt", &t->after, comment);
    }
    for (size_t r = 0; err == 0 && r < n_runs; ++r) {
        err = plot_run(dir, t, r);
    }
    if (err == 0) {
        err = plot_residuals(dir, t) | plot_acf(dir, t) | plot_spectrum(dir, t) |
              plot_sweep(dir, t);
        if (err != 0) {
            fprintf(stderr, "trace: cannot write the plots in %s\n", dir);
        }
    }
    if (err == 0) {
        err = write_text(dir, "report.md", t, write_report);
    }
    if (err == 0) {
        err = write_text(dir, "summary.json", t, write_summary);
    }
    return err;
}
