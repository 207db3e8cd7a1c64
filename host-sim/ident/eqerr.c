/* Equation-error fit of the e_i and the T sweep (eqerr.h). */
#include "ident/eqerr.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ident/smooth.h"
#include "rmath.h"

/* q s_w b_w, N m per unit C_l. */
static double dynamic_moment(const model_rig *r)
{
    return 0.5 * (double)r->rho_kgpm3 * (double)r->u_inf_mps * (double)r->u_inf_mps *
           (double)r->s_w_m2 * (double)r->b_w_m;
}

int eqerr_prepare(const ident_run *run, size_t half, size_t avg, const model_rig *rig,
                  eqerr_signals *sig)
{
    memset(sig, 0, sizeof *sig);
    if (avg >= run->n) {
        return -1;
    }
    sig->run = run;
    sig->avg = avg;
    const size_t n = run->n;
    sig->phi = malloc(n * sizeof(double));
    sig->phidot = malloc(n * sizeof(double));
    sig->phiddot = malloc(n * sizeof(double));
    sig->cl = malloc(n * sizeof(double));
    sig->xvb0_r = malloc(n * sizeof(double));
    sig->xvb0_l = malloc(n * sizeof(double));
    sig->a_gain = malloc(n * sizeof(double));
    if (sig->phi == NULL || sig->phidot == NULL || sig->phiddot == NULL || sig->cl == NULL ||
        sig->xvb0_r == NULL || sig->xvb0_l == NULL || sig->a_gain == NULL ||
        sg_derivatives(run->phi, n, run->dt, half, sig->phi, sig->phidot, sig->phiddot) != 0) {
        eqerr_signals_free(sig);
        return -1;
    }
    const double qsb = dynamic_moment(rig);
    for (size_t i = 0; i < n; ++i) {
        sig->cl[i] = ((double)rig->I_w_kgm2 * sig->phiddot[i] +
                      (double)rig->f_c_kgm2ps * sig->phidot[i] - run->u[i]) / qsb;
    }
    eqerr_refresh(sig, rig);
    return 0;
}

static real_t tan_sigma_of(const model_rig *r)
{
    const real_t sigma = r->sigma0_rad - r->dalpha_rad;
    return rm_sin(sigma) / rm_cos(sigma);
}

/*
 * X_vb is linear in x1 (eqs. 41-42), and x1 is all that depends on T: the
 * model's evaluation at x1 = 0 is done once per sample, not once per T.
 */
void eqerr_refresh(eqerr_signals *sig, const model_rig *rig)
{
    model_params shape;
    memset(&shape, 0, sizeof shape);
    shape.rig = *rig;
    shape.order = 1u;
    const real_t tan_sigma = tan_sigma_of(rig);
    for (size_t i = 0; i < sig->run->n; ++i) {
        model_eval ev;
        model_evaluate(&shape, tan_sigma, (real_t)sig->phi[i], (real_t)sig->phidot[i], 0.0f, &ev);
        sig->xvb0_r[i] = (double)ev.xvb_r;
        sig->xvb0_l[i] = (double)ev.xvb_l;
        sig->a_gain[i] = 1.65 / ((double)rm_cos((real_t)sig->phi[i]) * (double)tan_sigma);
    }
}

void eqerr_signals_free(eqerr_signals *sig)
{
    free(sig->phi);
    free(sig->phidot);
    free(sig->phiddot);
    free(sig->cl);
    free(sig->xvb0_r);
    free(sig->xvb0_l);
    free(sig->a_gain);
    memset(sig, 0, sizeof *sig);
}

size_t eqerr_coeff_count(model_cl_form form, uint32_t order)
{
    return form == MODEL_CL_STATIC ? (size_t)order + 1u : (size_t)order + 2u;
}

/*
 * x1(t_i) = integral over [t_i - T, t_i] of sin(c (t_i - tau)) p(tau) dtau
 * (eqs. 19-20 with a(t) taken out), by the trapezoidal rule on the samples:
 * with theta = pi / k (T = k dt), x1_i = dt l_ref Im Z_i for
 * Z_i = sum_{j=1..k} e^{i theta j} phidot_{i-j}, the end weights vanishing
 * since sin(0) = sin(pi) = 0, and phidot = 0 before the release. Shifting
 * the window by one sample rotates Z by theta and takes in the newest and
 * (as e^{i pi} = -1) the oldest sample with the same sign:
 *   Z_{i+1} = e^{i theta} (Z_i + phidot_i + phidot_{i-k}),
 * the discrete form of x2' = -c x1 + p(t) + p(t - T) of eq. (43). O(1) per
 * sample instead of O(k); |e^{i theta}| = 1 to rounding, so the error grows
 * at most like n ulp of |Z|.
 */
void eqerr_unsteady_state(const double *phidot, size_t n, double dt_l_ref, size_t k, double *x1)
{
    if (k < 2u) {
        memset(x1, 0, n * sizeof *x1);
        return;
    }
    const double theta = 3.14159265358979323846 / (double)k;
    const double c = cos(theta), s = sin(theta);
    double re = 0.0, im = 0.0;
    for (size_t i = 0; i < n; ++i) {
        x1[i] = dt_l_ref * im;
        const double in = phidot[i] + (i >= k ? phidot[i - k] : 0.0);
        const double a = re + in;
        re = c * a - s * im;
        im = s * a + c * im;
    }
}

/* x1 of run sig at shape's T. */
static void unsteady_integral(const eqerr_signals *sig, const model_params *shape, double *x1)
{
    const size_t k = (size_t)floor(shape->T_s / sig->run->dt + 0.5);
    eqerr_unsteady_state(sig->phidot, sig->run->n, sig->run->dt * (double)shape->rig.l_ref_s, k,
                         x1);
}

/* Regressor row of eq. (48) or (50) at sample i with unsteady state x1;
 * *xr, *xl get X_vbr, X_vbl. */
static void regressor_row(const model_params *shape, const eqerr_signals *sig, size_t i, double x1,
                          double *row, double *xr, double *xl)
{
    const size_t p = eqerr_coeff_count(shape->form, shape->order);
    const double phi = sig->phi[i];
    *xr = sig->xvb0_r[i] + sig->a_gain[i] * x1;
    *xl = sig->xvb0_l[i] - sig->a_gain[i] * x1;
    row[0] = 1.0;
    if (shape->form == MODEL_CL_STATIC) {
        for (size_t j = 1; j < p; ++j) {
            row[j] = row[j - 1u] * phi;
        }
        return;
    }
    row[1] = phi;
    double pl = 1.0, pr = 1.0;
    for (size_t j = 2; j < p; ++j) {
        pl *= *xl;
        pr *= *xr;
        row[j] = pl - pr;
    }
}

/*
 * Eq. (40) averaged over the window [t - L, t], L = avg samples: the
 * inertia term integrates exactly to I_w (phi'(t) - phi'(t - L)), so the
 * regression needs no second derivative of the quantized angle (the noise
 * that hides T in the pointwise form), and averaging both sides of a
 * relation that is linear in the e_i leaves the e_i unchanged. Rows
 * i >= avg are written: the trapezoidal mean of the pointwise rows, and the
 * averaged C_l. With avg == 0 the rows are pointwise with C_l from phi''.
 */
static size_t window_rows(const eqerr_signals *sig, const model_rig *rig, size_t p,
                          const double *rows, double *A, double *b)
{
    const size_t n = sig->run->n;
    const size_t w = sig->avg;
    if (w == 0u) {
        memcpy(A, rows, n * p * sizeof *A);
        memcpy(b, sig->cl, n * sizeof *b);
        return n;
    }
    const double dt = sig->run->dt;
    const double L = (double)w * dt;
    const double qsb = dynamic_moment(rig);
    double sum[LS_MAX_P] = {0};
    double usum = 0.0;
    /* Running trapezoid: sum holds dt * (rows[i-w]/2 + ... + rows[i]/2). */
    for (size_t i = 1; i < n; ++i) {
        for (size_t j = 0; j < p; ++j) {
            sum[j] += 0.5 * dt * (rows[(i - 1u) * p + j] + rows[i * p + j]);
            if (i > w) {
                sum[j] -= 0.5 * dt * (rows[(i - w - 1u) * p + j] + rows[(i - w) * p + j]);
            }
        }
        usum += 0.5 * dt * (sig->run->u[i - 1u] + sig->run->u[i]);
        if (i > w) {
            usum -= 0.5 * dt * (sig->run->u[i - w - 1u] + sig->run->u[i - w]);
        }
        if (i >= w) {
            const size_t out = i - w;
            for (size_t j = 0; j < p; ++j) {
                A[out * p + j] = sum[j] / L;
            }
            b[out] = ((double)rig->I_w_kgm2 * (sig->phidot[i] - sig->phidot[i - w]) +
                      (double)rig->f_c_kgm2ps * (sig->phi[i] - sig->phi[i - w]) - usum) /
                     (qsb * L);
        }
    }
    return n - w;
}

static size_t system_rows(const eqerr_signals *sig, size_t n_runs)
{
    size_t rows = 0;
    for (size_t r = 0; r < n_runs; ++r) {
        rows += sig[r].run->n - sig[r].avg;
    }
    return rows;
}

/* Rows of every run at shape's T (also the X_vb range). Caller frees. */
static int build_system(const eqerr_signals *sig, size_t n_runs, model_params *shape, double **A,
                        double **b, size_t *m)
{
    const size_t ne = eqerr_coeff_count(shape->form, shape->order);
    const size_t p = ne + sig[0].n_extra;
    size_t longest = 0;
    for (size_t r = 0; r < n_runs; ++r) {
        longest = sig[r].run->n > longest ? sig[r].run->n : longest;
    }
    const size_t rows = system_rows(sig, n_runs);
    *A = malloc(rows * p * sizeof **A);
    *b = malloc(rows * sizeof **b);
    double *x1 = malloc(longest * sizeof *x1);
    double *point = malloc(longest * p * sizeof *point);
    if (*A == NULL || *b == NULL || x1 == NULL || point == NULL) {
        free(*A);
        free(*b);
        free(x1);
        free(point);
        return LS_ENOMEM;
    }
    double er_min = INFINITY, er_max = -INFINITY, el_min = INFINITY, el_max = -INFINITY;
    size_t row = 0;
    for (size_t r = 0; r < n_runs; ++r) {
        unsteady_integral(&sig[r], shape, x1);
        for (size_t i = 0; i < sig[r].run->n; ++i) {
            double xr, xl;
            regressor_row(shape, &sig[r], i, x1[i], point + i * p, &xr, &xl);
            for (size_t k = 0; k < sig[r].n_extra; ++k) {
                point[i * p + ne + k] = sig[r].extra[k][i];
            }
            /* fmin and fmax, inline: a NaN leaves the range alone */
            er_min = xr < er_min ? xr : er_min;
            er_max = xr > er_max ? xr : er_max;
            el_min = xl < el_min ? xl : el_min;
            el_max = xl > el_max ? xl : el_max;
        }
        row += window_rows(&sig[r], &shape->rig, p, point, *A + row * p, *b + row);
    }
    free(x1);
    free(point);
    shape->envelope_r = (model_range){(real_t)er_min, (real_t)er_max};
    shape->envelope_l = (model_range){(real_t)el_min, (real_t)el_max};
    *m = rows;
    return LS_OK;
}

int eqerr_fit(const eqerr_signals *sig, size_t n_runs, model_params *shape, ls_result *fit)
{
    double *A, *b;
    size_t m;
    int err = build_system(sig, n_runs, shape, &A, &b, &m);
    if (err != LS_OK) {
        return err;
    }
    const size_t ne = eqerr_coeff_count(shape->form, shape->order);
    err = ls_solve(A, m, ne + sig[0].n_extra, b, fit);
    free(A);
    free(b);
    if (err != LS_OK) {
        return err;
    }
    memset(shape->e, 0, sizeof shape->e);
    for (size_t j = 0; j < ne; ++j) {
        shape->e[j] = (real_t)fit->x[j];
    }
    shape->has_envelope = true;
    return LS_OK;
}

double eqerr_residual(const eqerr_signals *sig, const model_params *shape, double *res)
{
    const size_t n = sig->run->n;
    const size_t p = eqerr_coeff_count(shape->form, shape->order);
    double *x1 = malloc(n * sizeof *x1);
    if (x1 == NULL) {
        return NAN;
    }
    unsteady_integral(sig, shape, x1);
    double worst = 0.0;
    for (size_t i = 0; i < n; ++i) {
        double row[LS_MAX_P], xr, xl;
        regressor_row(shape, sig, i, x1[i], row, &xr, &xl);
        double fitted = 0.0;
        for (size_t j = 0; j < p; ++j) {
            fitted += row[j] * (double)shape->e[j];
        }
        res[i] = sig->cl[i] - fitted;
        worst = fabs(res[i]) > worst ? fabs(res[i]) : worst;
    }
    free(x1);
    return worst;
}

/* By the normal equations about x where they are as accurate as QR, else
 * by QR (which also judges the rank). */
int eqerr_sse(const eqerr_signals *sig, size_t n_runs, model_params *shape, double *x,
              double *sse)
{
    double *A, *b;
    size_t m;
    int err = build_system(sig, n_runs, shape, &A, &b, &m);
    if (err != LS_OK) {
        return err;
    }
    const size_t p = eqerr_coeff_count(shape->form, shape->order) + sig[0].n_extra;
    err = ls_sse_refined(A, m, p, b, x, sse);
    if (err != LS_OK) {
        ls_result fit;
        err = ls_solve(A, m, p, b, &fit);
        if (err == LS_OK) {
            *sse = fit.sse;
            memcpy(x, fit.x, p * sizeof *x);
        }
    }
    free(A);
    free(b);
    return err;
}

/* Point k of the grid as the decimal it stands for: the sum's binary
 * rounding (0.05 + 57 * 0.001 = 0.10700000000000001) would otherwise go
 * into every parameter file written from it. */
static double grid_point(double t_min, double t_step, size_t k)
{
    char text[32];
    snprintf(text, sizeof text, "%.12g", t_min + (double)k * t_step);
    return strtod(text, NULL);
}

int eqerr_sweep(const eqerr_signals *sig, size_t n_runs, double t_min, double t_step, double t_max,
                model_params *shape, ls_result *fit, eqerr_sweep_point *sweep, size_t max_points,
                size_t *n_points)
{
    size_t count = 0;
    double best_mse = INFINITY;
    double best_T = NAN;
    const size_t rows = system_rows(sig, n_runs);
    double x[LS_MAX_P] = {0}; /* the last point's solution: the next one's start */
    for (size_t k = 0; count < max_points; ++k) {
        const double T = grid_point(t_min, t_step, k);
        if (T > t_max + 1e-9 * t_step) {
            break;
        }
        shape->T_s = T;
        double sse = NAN;
        const int err = eqerr_sse(sig, n_runs, shape, x, &sse);
        const double mse = err == LS_OK ? sse / (double)rows : (double)NAN;
        sweep[count].T_s = T;
        sweep[count].mse = mse;
        count++;
        if (err == LS_OK && mse < best_mse) {
            best_mse = mse;
            best_T = T;
        }
    }
    *n_points = count;
    if (!isfinite(best_T)) {
        return LS_ERANK;
    }
    shape->T_s = best_T;
    return eqerr_fit(sig, n_runs, shape, fit);
}
