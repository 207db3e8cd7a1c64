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

static const trace_candidate *chosen(const trace_result *t)
{
    return t->chosen >= 0 ? &t->cand[t->chosen] : NULL;
}

static void write_summary(FILE *f, const trace_result *t)
{
    const trace_candidate *c = chosen(t);
    fprintf(f, "{\n  \"effect\": \"%s\",\n  \"effect_params\": {", t->effect);
    for (size_t j = 0; c != NULL && j < candidate_value_count(c->kind); ++j) {
        fprintf(f, "%s\"%s\": ", j ? ", " : "", candidate_value_name(c->kind, j));
        json_number(f, c->value[j]);
    }
    fprintf(f, "},\n  \"effect_params_se\": {");
    for (size_t j = 0; c != NULL && j < candidate_value_count(c->kind); ++j) {
        fprintf(f, "%s\"%s\": ", j ? ", " : "", candidate_value_name(c->kind, j));
        json_number(f, c->se[j]);
    }
    fprintf(f, "},\n  \"rms_before_rad\": ");
    json_number(f, t->hold_before.rms_rad);
    fprintf(f, ",\n  \"rms_after_rad\": ");
    json_number(f, t->hold_after.rms_rad);
    fprintf(f, ",\n  \"fit_rms_before_rad\": ");
    json_number(f, t->fit_before.rms_rad);
    fprintf(f, ",\n  \"fit_rms_after_rad\": ");
    json_number(f, t->fit_after.rms_rad);
    fprintf(f, ",\n  \"unexplained_peak_hz\": ");
    json_number(f, t->peak_hz);
    fprintf(f, ",\n  \"T_s\": ");
    json_number(f, t->after.T_s);
    fprintf(f, ",\n  \"e\": [");
    const size_t ne = eqerr_coeff_count(t->after.form, t->after.order);
    for (size_t j = 0; j < ne; ++j) {
        fprintf(f, "%s", j ? ", " : "");
        json_number(f, (double)t->after.e[j]);
    }
    fprintf(f, "],\n  \"noise_floor_rad\": ");
    json_number(f, t->noise_floor_rad);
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
    fprintf(f, "],\n  \"candidates\": [\n");
    for (size_t k = 0; k < t->n_cand; ++k) {
        const trace_candidate *d = &t->cand[k];
        fprintf(f, "    {\"name\": \"%s\", \"fitted\": %s, \"accepted\": %s, \"delta_bic\": ",
                candidate_get(d->kind)->name, d->fitted ? "true" : "false",
                d->accepted ? "true" : "false");
        json_number(f, d->fitted ? d->delta_bic : (double)NAN);
        fprintf(f, ", \"holdout_rms_rad\": ");
        json_number(f, d->fitted ? d->hold.rms_rad : (double)NAN);
        fprintf(f, ", \"signature_share\": ");
        json_number(f, d->explained);
        fprintf(f, ", \"iterations\": %d, \"simulations\": %d", d->oe.iterations,
                d->oe.simulations);
        fprintf(f, ", \"params\": {");
        for (size_t j = 0; d->fitted && j < candidate_value_count(d->kind); ++j) {
            fprintf(f, "%s\"%s\": ", j ? ", " : "", candidate_value_name(d->kind, j));
            json_number(f, d->value[j]);
        }
        fprintf(f, "}}%s\n", k + 1u < t->n_cand ? "," : "");
    }
    fprintf(f, "  ]\n}\n");
}

static void errors_row(FILE *f, const char *set, const trace_errors *b, const trace_errors *a)
{
    fprintf(f, "| %s | %.3g | %.3g | %.3g | %.3g | %.1f | %.1f |\n", set, b->rms_rad, a->rms_rad,
            b->max_rad, a->max_rad, b->fit_pct, a->fit_pct);
}

static void write_report(FILE *f, const trace_result *t)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    const trace_candidate *c = chosen(t);
    fprintf(f, "# Residual tracing\n\n");
    fprintf(f, "Fit runs:");
    for (size_t r = 0; r < t->n_fit; ++r) {
        fprintf(f, " `%s` (run%zu.svg)", t->runs[r].name, r + 1u);
    }
    fprintf(f, ". Held-out runs:");
    for (size_t r = t->n_fit; r < n_runs; ++r) {
        fprintf(f, " `%s` (run%zu.svg)", t->runs[r].name, r + 1u);
    }
    fprintf(f, ".\n\n## Finding: `%s`\n\n", t->effect);
    if (c != NULL) {
        fprintf(f, "The model lacks **%s**: %s. Identified size:", candidate_get(c->kind)->name,
                candidate_get(c->kind)->what);
        for (size_t j = 0; j < candidate_value_count(c->kind); ++j) {
            fprintf(f, " %s = %.5g +- %.2g (standard error)%s", candidate_value_name(c->kind, j),
                    c->value[j], c->se[j], j + 1u < candidate_value_count(c->kind) ? "," : ".");
        }
        fprintf(f, " The effect is now part of the model (params_after.txt); the\n"
                   "board runs it through the same model library.\n\n");
    } else if (t->at_floor) {
        fprintf(f, "No candidate is supported and the residual is at the noise floor: RMS %.3g rad\n"
                   "(fit) and %.3g rad (held-out) against a quantization floor q/sqrt(12) = %.3g rad.\n"
                   "Nothing is missing that these runs can show.\n\n",
                t->fit_before.rms_rad, t->hold_before.rms_rad, t->noise_floor_rad);
    } else {
        fprintf(f, "No candidate explains the residual, and it is well above the noise floor\n"
                   "(RMS %.3g rad held-out against q/sqrt(12) = %.3g rad). ",
                t->hold_before.rms_rad, t->noise_floor_rad);
        if (isfinite(t->peak_hz)) {
            fprintf(f, "Its spectrum peaks at **%.2f Hz** (%.0fx the median level), a frequency\n"
                       "that nothing in the model or the library produces: look for a forcing at that\n"
                       "frequency (tunnel unsteadiness, a structural mode).\n\n",
                    t->peak_hz, t->spectrum.peak_ratio[0]);
        } else {
            fprintf(f, "Its spectrum has no dominant peak.\n\n");
        }
    }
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
    fprintf(f, "Spectrum (spectrum.svg, Welch, Hann window):");
    if (t->spectrum.n_peaks == 0u) {
        fprintf(f, " no peak 10x above the median.\n\n");
    }
    for (size_t k = 0; k < t->spectrum.n_peaks; ++k) {
        fprintf(f, " %.2f Hz (%.0fx median)%s", t->spectrum.peak_hz[k], t->spectrum.peak_ratio[k],
                k + 1u < t->spectrum.n_peaks ? "," : ".\n\n");
    }
    fprintf(f, "### Candidates\n\n"
               "Signature share: the part of the baseline residual energy that a least-squares\n"
               "combination of the effect's sensitivity (d simulated angle / d size) explains.\n"
               "Each candidate is then refitted with the e_i (output error) and judged.\n\n"
               "| candidate | signature share | size | fit RMS (rad) | held-out RMS (rad) | dBIC |"
               " verdict |\n|---|---|---|---|---|---|---|\n");
    for (size_t k = 0; k < t->n_cand; ++k) {
        const trace_candidate *d = &t->cand[k];
        fprintf(f, "| %s | %.3f | ", candidate_get(d->kind)->name, d->explained);
        if (!d->fitted) {
            fprintf(f, "- | - | - | - | %s |\n", d->why);
            continue;
        }
        for (size_t j = 0; j < candidate_value_count(d->kind); ++j) {
            fprintf(f, "%s%s = %.4g", j ? ", " : "", candidate_value_name(d->kind, j), d->value[j]);
            if (isfinite(d->se[j])) {
                fprintf(f, " +- %.2g", d->se[j]);
            }
        }
        fprintf(f, " | %.3g | %.3g | %.1f | %s |\n", d->fit.rms_rad, d->hold.rms_rad, d->delta_bic,
                d->why);
    }
    fprintf(f,
            "\nSelection rule: BIC with the effective sample count N (1 - r1)/(1 + r1) of the\n"
            "candidate's fit residual, because the candidates are not nested in each other and\n"
            "differ in parameter count (an F-test only compares each with the baseline), and\n"
            "because output-error residuals are autocorrelated (raw N would make everything\n"
            "significant). Kept: dBIC < %.0f, held-out RMS down by at least %.0f %%, and the size\n"
            "not on its physical bound. When the baseline RMS is within %.0f quantization floors\n"
            "nothing is kept (`none`); otherwise, without a kept candidate, `unexplained`.\n\n",
            TRACE_DBIC_MAX, 100.0 * TRACE_HOLD_GAIN_MIN, TRACE_FLOOR_FACTOR);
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

static int plot_residuals(const char *dir, const trace_result *t)
{
    const size_t n_runs = t->n_fit + t->n_hold;
    svg_series *angle = calloc(n_runs, sizeof *angle), *cl = calloc(n_runs, sizeof *cl);
    double **x = calloc(n_runs, sizeof *x);
    char (*labels)[48] = calloc(n_runs, sizeof *labels);
    int err = (angle == NULL || cl == NULL || x == NULL || labels == NULL) ? -1 : 0;
    for (size_t r = 0; err == 0 && r < n_runs; ++r) {
        x[r] = time_axis(&t->runs[r]);
        err = x[r] == NULL ? -1 : 0;
        snprintf(labels[r], sizeof labels[r], "run %zu%s", r + 1u, r < t->n_fit ? "" : " (held-out)");
        angle[r] = (svg_series){x[r], t->resid_before[r], t->runs[r].n, labels[r], NULL, 0};
        cl[r] = (svg_series){x[r], t->cl_resid[r], t->runs[r].n, labels[r], NULL, 0};
    }
    if (err == 0) {
        const svg_panel panels[] = {{"angle residual (rad)", angle, n_runs, 0},
                                    {"C_l residual, eq. (40) (1)", cl, n_runs, 0}};
        const svg_figure fig = {"Baseline residuals", "time (s)", panels, 2};
        char path[4200];
        snprintf(path, sizeof path, "%s/residual.svg", dir);
        err = svg_write(path, &fig);
    }
    for (size_t r = 0; x != NULL && r < n_runs; ++r) {
        free(x[r]);
    }
    free(x);
    free(angle);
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
    const svg_series s[] = {{lag, t->white.acf, n, "autocorrelation", NULL, 0},
                            {lag, hi, n, "95 % band (white)", "#888888", 1},
                            {lag, lo, n, "", "#888888", 1}};
    const svg_panel panel = {"autocorrelation (1)", s, 3, 0};
    const svg_figure fig = {"Baseline residual: autocorrelation", "lag (s)", &panel, 1};
    char path[4200];
    snprintf(path, sizeof path, "%s/acf.svg", dir);
    return svg_write(path, &fig);
}

static int plot_spectrum(const char *dir, const trace_result *t)
{
    /* Up to 100 Hz: the rig's dynamics and any forcing of interest. */
    size_t n = 0;
    while (n < t->spectrum.n_freq && t->spectrum.freq_hz[n] <= 100.0) {
        ++n;
    }
    double *y = malloc(n * sizeof *y);
    if (y == NULL) {
        return -1;
    }
    for (size_t k = 0; k < n; ++k) {
        y[k] = log10(fmax(t->spectrum.psd[k], 1e-30));
    }
    const svg_series s = {t->spectrum.freq_hz, y, n, "baseline residual", NULL, 0};
    const svg_panel panel = {"log10 PSD (rad^2/Hz)", &s, 1, 0};
    const svg_figure fig = {"Baseline residual spectrum (Welch, Hann)", "frequency (Hz)", &panel, 1};
    char path[4200];
    snprintf(path, sizeof path, "%s/spectrum.svg", dir);
    const int err = svg_write(path, &fig);
    free(y);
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
        snprintf(comment, sizeof comment, "rollsim trace: after tracing (effect: %s)", t->effect);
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
