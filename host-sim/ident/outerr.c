/* Levenberg-Marquardt output-error fit (outerr.h). */
#include "ident/outerr.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ident/eqerr.h"
#include "ident/sim.h"

/* A simulation that diverged counts as this error at every sample, rad. */
#define DIVERGED_ERROR_RAD 10.0
/* Forward-difference step, relative to the parameter's scale. */
#define DIFF_STEP 1e-3
/* Stop when an accepted step lowers the SSE by less than this fraction. */
#define OE_GAIN_MIN 1e-4

int oe_add_candidate(oe_setup *setup, candidate_kind kind, const double *theta0)
{
    if (setup->n_candidates >= OE_MAX_CANDIDATES || candidate_get(kind) == NULL) {
        return LS_ESHAPE;
    }
    for (size_t k = 0; k < setup->n_candidates; ++k) {
        if (setup->candidates[k] == kind) {
            return LS_ESHAPE;
        }
    }
    setup->candidates[setup->n_candidates] = kind;
    memcpy(setup->candidate_start[setup->n_candidates], theta0,
           sizeof setup->candidate_start[0]);
    ++setup->n_candidates;
    return 0;
}

void oe_params(const oe_setup *setup, const double *theta, model_params *p)
{
    *p = setup->start;
    size_t at = eqerr_coeff_count(p->form, p->order);
    for (size_t j = 0; j < at; ++j) {
        p->e[j] = (real_t)theta[j];
    }
    for (size_t k = 0; k < setup->n_candidates; ++k) {
        candidate_apply(setup->candidates[k], theta + at, setup->stiction_band_radps,
                        &p->effects);
        at += candidate_get(setup->candidates[k])->n_params;
    }
}

int oe_simulate(const model_params *p, const ident_run *run, unsigned substeps, double *sim)
{
    const double phi0 = run->phi[0] - (double)p->effects.encoder_offset_rad;
    return ident_simulate(p, phi0, run->u, run->n, run->dt, substeps, sim);
}

/* Residuals measured - simulated of all runs into r (length: all samples);
 * returns the sum of squares. */
static double residuals(const oe_setup *setup, const double *theta, const ident_run *runs,
                        size_t n_runs, double *r, int *sims)
{
    model_params p;
    oe_params(setup, theta, &p);
    double sse = 0.0;
    size_t at = 0;
    for (size_t k = 0; k < n_runs; ++k) {
        const int err = oe_simulate(&p, &runs[k], setup->substeps, r + at);
        ++*sims;
        for (size_t i = 0; i < runs[k].n; ++i) {
            const double d = err == 0 ? runs[k].phi[i] - r[at + i] : DIVERGED_ERROR_RAD;
            r[at + i] = d;
            sse += d * d;
        }
        at += runs[k].n;
    }
    return sse;
}

static void project(const oe_setup *setup, size_t ne, double *theta)
{
    size_t at = ne;
    for (size_t k = 0; k < setup->n_candidates; ++k) {
        candidate_project(setup->candidates[k], theta + at);
        at += candidate_get(setup->candidates[k])->n_params;
    }
}

int oe_fit(const oe_setup *setup, const ident_run *runs, size_t n_runs, oe_result *out)
{
    memset(out, 0, sizeof *out);
    const size_t ne = eqerr_coeff_count(setup->start.form, setup->start.order);
    size_t n = ne;
    for (size_t k = 0; k < setup->n_candidates; ++k) {
        out->candidate_at[k] = n;
        n += candidate_get(setup->candidates[k])->n_params;
    }
    size_t m = 0;
    for (size_t k = 0; k < n_runs; ++k) {
        m += runs[k].n;
    }
    if (n > LS_MAX_P || m <= n) {
        return LS_ESHAPE;
    }
    double theta[LS_MAX_P], scale[LS_MAX_P];
    for (size_t j = 0; j < ne; ++j) {
        theta[j] = (double)setup->start.e[j];
        scale[j] = setup->e_scale[j];
    }
    for (size_t k = 0; k < setup->n_candidates; ++k) {
        const candidate_info *info = candidate_get(setup->candidates[k]);
        for (size_t j = 0; j < info->n_params; ++j) {
            theta[out->candidate_at[k] + j] = setup->candidate_start[k][j];
            scale[out->candidate_at[k] + j] = info->scale[j];
        }
    }
    project(setup, ne, theta);

    /* J holds the Jacobian of the residual in scaled parameters z = theta / scale,
     * with n extra rows for the Marquardt damping. */
    double *r = malloc(m * sizeof *r);
    double *r_try = malloc((m + n) * sizeof *r_try);
    double *r_new = malloc(m * sizeof *r_new);
    double *J = malloc((m + n) * n * sizeof *J);
    if (r == NULL || r_try == NULL || r_new == NULL || J == NULL) {
        free(r);
        free(r_try);
        free(r_new);
        free(J);
        return LS_ENOMEM;
    }
    int sims = 0;
    double sse = residuals(setup, theta, runs, n_runs, r, &sims);
    int err = isfinite(sse) ? 0 : LS_ERANK;
    double lambda = 1e-3;
    int it = 0;
    for (; err == 0 && it < setup->max_iterations; ++it) {
        for (size_t j = 0; j < n; ++j) {
            double t[LS_MAX_P];
            memcpy(t, theta, sizeof t);
            const double h = DIFF_STEP * scale[j];
            t[j] += h;
            residuals(setup, t, runs, n_runs, r_try, &sims);
            /* d(residual)/dz_j = -d(sim)/dz_j; stored as d(sim)/dz_j. */
            for (size_t i = 0; i < m; ++i) {
                J[i * n + j] = (r[i] - r_try[i]) / DIFF_STEP;
            }
        }
        double colnorm[LS_MAX_P];
        for (size_t j = 0; j < n; ++j) {
            double s = 0.0;
            for (size_t i = 0; i < m; ++i) {
                s += J[i * n + j] * J[i * n + j];
            }
            colnorm[j] = sqrt(s);
        }
        bool accepted = false;
        double sse_new = sse;
        while (!accepted && lambda < 1e8) {
            for (size_t i = 0; i < n; ++i) {
                for (size_t j = 0; j < n; ++j) {
                    J[(m + i) * n + j] = i == j ? sqrt(lambda) * colnorm[j] : 0.0;
                }
            }
            double *rhs = r_try;
            memcpy(rhs, r, m * sizeof *rhs);
            memset(rhs + m, 0, n * sizeof *rhs);
            ls_result step;
            if (ls_solve(J, m + n, n, rhs, &step) != LS_OK) {
                lambda *= 10.0;
                continue;
            }
            double t[LS_MAX_P];
            for (size_t j = 0; j < n; ++j) {
                t[j] = theta[j] + step.x[j] * scale[j];
            }
            project(setup, ne, t);
            sse_new = residuals(setup, t, runs, n_runs, r_new, &sims);
            if (sse_new < sse) {
                accepted = true;
                memcpy(theta, t, sizeof t);
                memcpy(r, r_new, m * sizeof *r);
                lambda = fmax(lambda / 3.0, 1e-9);
            } else {
                lambda *= 4.0;
            }
        }
        if (!accepted) {
            break;
        }
        const double gain = (sse - sse_new) / sse;
        sse = sse_new;
        if (gain < OE_GAIN_MIN) {
            ++it;
            break;
        }
    }
    if (err == 0) {
        /* Covariance from the Jacobian at the optimum (undamped rows only). */
        for (size_t j = 0; j < n; ++j) {
            double t[LS_MAX_P];
            memcpy(t, theta, sizeof t);
            t[j] += DIFF_STEP * scale[j];
            residuals(setup, t, runs, n_runs, r_try, &sims);
            for (size_t i = 0; i < m; ++i) {
                J[i * n + j] = (r[i] - r_try[i]) / DIFF_STEP;
            }
        }
        ls_result lin;
        err = ls_solve(J, m, n, r, &lin);
        if (err == LS_OK) {
            const double s2 = sse / (double)(m - n);
            for (size_t i = 0; i < n; ++i) {
                for (size_t j = 0; j < n; ++j) {
                    /* lin.cov is scaled by lin's own s2; use the true SSE. */
                    const double c = lin.s2 > 0.0 ? lin.cov[i * n + j] / lin.s2 * s2 : 0.0;
                    out->cov[i * n + j] = c * scale[i] * scale[j];
                }
                out->se[i] = sqrt(out->cov[i * n + i]);
            }
        }
    }
    out->n_theta = n;
    memcpy(out->theta, theta, sizeof theta);
    out->sse = sse;
    out->n_samples = m;
    out->iterations = it;
    out->simulations = sims;
    out->T_s = setup->start.T_s;
    out->T_lo_s = out->T_hi_s = out->T_s;
    out->T_warning = NULL;
    oe_params(setup, theta, &out->params);
    free(r);
    free(r_try);
    free(r_new);
    free(J);
    return err;
}
