/* Identification report (report.h). */
#include "ident/report.h"

#include <math.h>

#include "atomic_file.h"

const char *report_coeff_unit(const model_params *p, size_t j)
{
    if (p->form == MODEL_CL_STATIC) {
        return j == 0u ? "1" : "rad^-i";
    }
    return j == 1u ? "rad^-1" : "1";
}

static const char *structure_name(const model_params *p, char *buf, size_t cap)
{
    if (p->form == MODEL_CL_STATIC) {
        snprintf(buf, cap, "static%u (eq. 50)", (unsigned)p->order);
    } else if (p->order == 1u) {
        snprintf(buf, cap, "linear (eq. 44)");
    } else {
        snprintf(buf, cap, "poly%u (eq. 47)", (unsigned)p->order);
    }
    return buf;
}

void report_identification(FILE *f, const ident_fit_result *res, const ident_run *runs,
                           size_t n_runs)
{
    char name[64];
    const double dt = runs[0].dt;
    fprintf(f, "## Identification: %s\n\n", structure_name(&res->eq, name, sizeof name));
    fprintf(f, "| run | samples | duration (s) | release angle (rad) |\n|---|---|---|---|\n");
    for (size_t r = 0; r < n_runs; ++r) {
        fprintf(f, "| %s | %zu | %.3f | %.4f |\n", runs[r].name, runs[r].n,
                (double)(runs[r].n - 1u) * runs[r].dt, runs[r].phi[0]);
    }
    fprintf(f,
            "\nDerivatives: Savitzky-Golay, degree 4, %zu samples (%.1f ms) per window, chosen as\n"
            "the shortest whose phi'' noise from encoder quantization is at most %.1f rad/s^2\n"
            "(it is %.2f rad/s^2). The fit uses eq. (40) averaged over %.3f s, where the\n"
            "inertia term is a difference of phi' (no phi'' of the quantized angle).\n\n",
            2u * res->sg_half + 1u, (double)(2u * res->sg_half + 1u) * dt * 1e3,
            IDENT_PHIDDOT_NOISE, res->phiddot_noise, (double)res->cl_window * dt);
    double worst = 0.0, at_best = NAN;
    for (size_t k = 0; k < res->n_sweep; ++k) {
        if (isfinite(res->sweep[k].mse)) {
            worst = fmax(worst, res->sweep[k].mse);
        }
        if (fabs(res->sweep[k].T_s - res->eq.T_s) < 0.5 * dt) {
            at_best = res->sweep[k].mse;
        }
    }
    fprintf(f,
            "T sweep (Fig. 4): %zu values from %.3f to %.3f s; least mean squared C_l error\n"
            "%.4g at **T = %.3f s** (largest on the grid %.4g).",
            res->n_sweep, res->sweep[0].T_s, res->sweep[res->n_sweep - 1u].T_s, at_best,
            res->eq.T_s, worst);
    if (res->has_spread) {
        fprintf(f, " Spread across runs (each fitted alone): +-%.3f s.", res->T_spread);
    }
    /* The curve every 10 ms (the whole of it: --sweep-csv, or trace's mse_vs_T.svg). */
    fprintf(f, "\n\n| T (s) | MSE of C_l |\n|---|---|\n");
    const size_t every = (size_t)fmax(1.0, floor(0.01 / (res->n_sweep > 1u
                                                             ? res->sweep[1].T_s - res->sweep[0].T_s
                                                             : 0.01) + 0.5));
    for (size_t k = 0; k < res->n_sweep; k += every) {
        fprintf(f, "| %.3f | %.4g |\n", res->sweep[k].T_s, res->sweep[k].mse);
    }
    fprintf(f, "\nEquation-error coefficients (condition number of the scaled regressors "
               "%.3g):\n\n| coefficient | value | standard error | spread across runs |\n"
               "|---|---|---|---|\n",
            res->eqfit.cond);
    for (size_t j = 0; j < res->eqfit.p; ++j) {
        fprintf(f, "| e%zu (%s) | %.6g | %.3g | ", j, report_coeff_unit(&res->eq, j),
                res->eqfit.x[j], res->eqfit.se[j]);
        if (res->has_spread) {
            fprintf(f, "+-%.3g |\n", res->e_spread[j]);
        } else {
            fprintf(f, "%s |\n", n_runs < 2u ? "(one run)" : "(not computed)");
        }
    }
    fprintf(f,
            "\nC_l bound of eq. (49) on the pointwise C_l of eq. (40): Delta = %.5f (RMS %.5f;\n"
            "the paper has 0.001645). X_vb envelope seen: X_vbr %.3f .. %.3f, X_vbl %.3f .. %.3f.\n\n",
            res->cl_bound, res->cl_rms, (double)res->eq.envelope_r.min,
            (double)res->eq.envelope_r.max, (double)res->eq.envelope_l.min,
            (double)res->eq.envelope_l.max);
    fprintf(f,
            "Simulation: RK4, %u step(s) per sample (%.3g ms); halving the step moves the\n"
            "simulated angle by at most %.3f encoder counts.\n\n",
            res->substeps, dt / res->substeps * 1e3, res->step_error_counts);
    if (!res->refined) {
        fprintf(f, "Output-error refinement: not run.\n\n");
        return;
    }
    const oe_result *oe = &res->oe;
    fprintf(f,
            "Output-error refinement (Levenberg-Marquardt on the simulated angle, %d iterations,\n"
            "%d simulations): RMS angle error %.3g rad over %zu samples.\n\n"
            "| coefficient | value | standard error |\n|---|---|---|\n",
            oe->iterations, oe->simulations, sqrt(oe->sse / (double)oe->n_samples),
            oe->n_samples);
    for (size_t j = 0; j < oe->n_theta; ++j) {
        fprintf(f, "| e%zu | %.6g | %.3g |\n", j, oe->theta[j], oe->se[j]);
    }
    fprintf(f,
            "\nT, refitted with the output error (its profile over the simulation step's\n"
            "multiples): **T = %.4f s**, within the cost's noise over %.4f .. %.4f s\n"
            "(docs/identification.md, \"How T is estimated\").\n",
            oe->T_s, oe->T_lo_s, oe->T_hi_s);
    if (oe->T_warning != NULL) {
        fprintf(f, "\n**Warning: %s.**\n", oe->T_warning);
    }
    fprintf(f, "\nStandard errors assume white residuals; the residual analysis says how far\n"
               "that holds.\n\n");
}

int report_sweep_csv(const char *path, const ident_fit_result *res)
{
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        return -1;
    }
    fprintf(f, "T_s,mse\n");
    for (size_t k = 0; k < res->n_sweep; ++k) {
        fprintf(f, "%.6f,%.9g\n", res->sweep[k].T_s, res->sweep[k].mse);
    }
    return atomic_commit(&af);
}
