/* Levenberg-Marquardt output-error fit with forward sensitivities, and T by
 * its profile (outerr.h). */
#include "ident/outerr.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ident/eqerr.h"
#include "ident/sim.h"

/* A simulation that diverged counts as this error at every sample, rad. */
#define DIVERGED_ERROR_RAD 10.0
/* Stop when an accepted step lowers the SSE by less than this fraction. */
#define OE_GAIN_MIN 1e-4
/* Damped solves per iteration before giving up (lambda grows 4x each). */
#define LM_TRIES_MAX 12
/* The 95 % point of chi-square with one degree of freedom: the profile
 * likelihood interval of T. */
#define CHI2_1_95 3.841
/* The profile of T: Newton steps at most, each at most this many grid steps;
 * the iterations of a refit at a new T (it starts from the linear
 * prediction, so it has little left to do), and at an interval edge, where
 * only the cost is wanted; tries per interval edge. */
#define T_NEWTON_MAX 8
#define T_STEP_MAX 25
#define T_REFIT_ITERATIONS 3
#define T_EDGE_ITERATIONS 1
#define T_EDGE_TRIES 6
/* An interval wider than this share of the T range is a flat profile. */
#define T_FLAT_SHARE 0.5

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


/* Each candidate's parameters onto what physics allows. */
static void project(const oe_setup *setup, size_t ne, double *theta)
{
    size_t at = ne;
    for (size_t k = 0; k < setup->n_candidates; ++k) {
        candidate_project(setup->candidates[k], theta + at);
        at += candidate_get(setup->candidates[k])->n_params;
    }
}

/* The sensitivity that candidate kind's parameter j is (sim.h). */
static ident_sens_kind candidate_sens(candidate_kind kind, size_t j)
{
    switch (kind) {
    case CANDIDATE_COULOMB:
        return IDENT_SENS_COULOMB;
    case CANDIDATE_QUADRATIC:
        return IDENT_SENS_QUADRATIC;
    case CANDIDATE_IMBALANCE:
        return j == 0u ? IDENT_SENS_IMBALANCE_SIN : IDENT_SENS_IMBALANCE_COS;
    case CANDIDATE_OFFSET:
        return IDENT_SENS_OFFSET;
    default:
        return IDENT_SENS_DELAY;
    }
}

/* One fit's data, parameter layout and work arrays. */
typedef struct {
    const oe_setup *setup;
    const ident_run *runs;
    size_t n_runs;
    size_t ne, n, m;   /* e count, parameters, samples */
    double scale[LS_MAX_P];
    ident_sens_param wrt[LS_MAX_P + 1u]; /* theta's, then T */
    double h_T;        /* simulation step: the grid of T, s */
    double T_lo, T_hi; /* the T range on that grid */
    double *sens;      /* one run's sensitivities, n + 1 per sample */
    double *r, *r_try; /* residuals at the point and at a trial */
    double *J;         /* d sim / d z (z = theta / scale), m x n */
    double *g;         /* d sim / d T */
    double *keep_r, *keep_J, *keep_g; /* r, J, g at the best point of T's profile */
    int sims;
} problem;

/* Keep r, J, g of the point just evaluated, or bring the kept ones back
 * (cheaper than simulating the point again). */
static void keep(problem *P, bool back)
{
    double *const from[3] = {P->r, P->J, P->g}, *const to[3] = {P->keep_r, P->keep_J, P->keep_g};
    const size_t len[3] = {P->m, P->m * P->n, P->m};
    for (int k = 0; k < 3; ++k) {
        memcpy(back ? from[k] : to[k], back ? to[k] : from[k], len[k] * sizeof(double));
    }
}

/* The residuals at theta and T into res (and the Jacobian into J and g when
 * J is not NULL); returns the sum of squares. */
static double evaluate(problem *P, const double *theta, double T, double *res, double *J,
                       double *g)
{
    model_params p;
    oe_params(P->setup, theta, &p);
    p.T_s = T;
    const size_t nw = P->n + 1u;
    double sse = 0.0;
    size_t at = 0;
    for (size_t k = 0; k < P->n_runs; ++k) {
        const ident_run *run = &P->runs[k];
        int err;
        if (J != NULL) {
            const double phi0 = run->phi[0] - (double)p.effects.encoder_offset_rad;
            err = ident_simulate_sens(&p, phi0, run->u, run->n, run->dt, P->setup->substeps,
                                      P->wrt, nw, res + at, P->sens);
        } else {
            err = oe_simulate(&p, run, P->setup->substeps, res + at);
        }
        ++P->sims;
        for (size_t i = 0; i < run->n; ++i) {
            const double d = err == 0 ? run->phi[i] - res[at + i] : DIVERGED_ERROR_RAD;
            res[at + i] = d;
            sse += d * d;
            if (J != NULL) {
                for (size_t j = 0; j < P->n; ++j) {
                    J[(at + i) * P->n + j] = err == 0 ? P->sens[i * nw + j] * P->scale[j] : 0.0;
                }
                g[at + i] = err == 0 ? P->sens[i * nw + P->n] : 0.0;
            }
        }
        at += run->n;
    }
    return sse;
}

/*
 * Levenberg-Marquardt from theta at T for at most max_it accepted steps.
 * Leaves theta, *sse, and P->r, P->J, P->g at the final theta. Returns the
 * accepted steps.
 */
static int lm(problem *P, double *theta, double T, int max_it, double *sse)
{
    const size_t m = P->m, n = P->n;
    double lambda = 1e-3;
    int it = 0;
    bool done = false;
    for (;;) {
        *sse = evaluate(P, theta, T, P->r, P->J, P->g);
        if (done || it >= max_it || !isfinite(*sse)) {
            break;
        }
        /* The damped normal equations (G + lambda diag G) x = J^T r; a
         * parameter without effect, or held on its bound, gets x = 0. */
        double G[LS_MAX_P * LS_MAX_P], c[LS_MAX_P];
        ls_gram(P->J, m, n, P->r, G, c);
        bool accepted = false, fixed[LS_MAX_P] = {false};
        for (size_t j = 0; j < n; ++j) {
            fixed[j] = !(G[j * n + j] > 0.0);
        }
        double sse_new = *sse, t[LS_MAX_P];
        for (int tries = 0; !accepted && tries < LM_TRIES_MAX; ++tries) {
            double M[LS_MAX_P * LS_MAX_P], rhs[LS_MAX_P], x[LS_MAX_P];
            for (size_t i = 0; i < n; ++i) {
                for (size_t j = i; j < n; ++j) {
                    M[i * n + j] = fixed[i] || fixed[j] ? (i == j ? 1.0 : 0.0)
                                   : i == j          ? G[i * n + i] * (1.0 + lambda)
                                                     : G[i * n + j];
                }
                rhs[i] = fixed[i] ? 0.0 : c[i];
            }
            if (ls_spd_solve(M, n, rhs, x) != LS_OK) {
                lambda *= 10.0;
                continue;
            }
            bool clipped = false;
            for (size_t j = 0; j < n; ++j) {
                t[j] = theta[j] + x[j] * P->scale[j];
            }
            double free_t[LS_MAX_P];
            memcpy(free_t, t, sizeof free_t);
            project(P->setup, P->ne, t);
            for (size_t j = 0; j < n; ++j) {
                if (t[j] != free_t[j] && !fixed[j]) {
                    /* On its physical bound and pushed beyond it: held there
                     * for this step (its column out), so that the others
                     * still get a Gauss-Newton step. */
                    fixed[j] = clipped = true;
                }
            }
            if (clipped) {
                continue;
            }
            sse_new = evaluate(P, t, T, P->r_try, NULL, NULL);
            if (sse_new < *sse) {
                accepted = true;
            } else {
                lambda *= 4.0;
            }
        }
        if (!accepted) {
            break;
        }
        lambda = fmax(lambda / 3.0, 1e-9);
        memcpy(theta, t, n * sizeof *theta);
        ++it;
        done = (*sse - sse_new) / *sse < OE_GAIN_MIN;
    }
    return it;
}

/* x = J^+ v (scaled parameters) and the part of v that J cannot produce
 * into perp; 0 or a negative enum ls_error. */
static int split(const problem *P, const double *v, double *x, double *perp)
{
    double G[LS_MAX_P * LS_MAX_P], c[LS_MAX_P];
    ls_gram(P->J, P->m, P->n, v, G, c);
    const int err = ls_spd_solve(G, P->n, c, x);
    if (err != LS_OK) {
        return err;
    }
    /* Formed explicitly: |perp|^2 is stationary in x, so the normal
     * equations' error in x hardly reaches it. */
    for (size_t i = 0; i < P->m; ++i) {
        double s = v[i];
        for (size_t j = 0; j < P->n; ++j) {
            s -= P->J[i * P->n + j] * x[j];
        }
        perp[i] = s;
    }
    return LS_OK;
}

static double dot(const double *a, const double *b, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; ++i) {
        s += a[i] * b[i];
    }
    return s;
}

/* The effective sample count N (1 - r1) / (1 + r1) of the residual in
 * P->r, r1 its lag-1 autocorrelation pooled over the runs. */
static double effective_samples(const problem *P)
{
    double c0 = 0.0, c1 = 0.0;
    size_t at = 0;
    for (size_t k = 0; k < P->n_runs; ++k) {
        const size_t len = P->runs[k].n;
        double mean = 0.0;
        for (size_t i = 0; i < len; ++i) {
            mean += P->r[at + i] / (double)len;
        }
        for (size_t i = 0; i < len; ++i) {
            const double d = P->r[at + i] - mean;
            c0 += d * d;
            c1 += i > 0u ? d * (P->r[at + i - 1u] - mean) : 0.0;
        }
        at += len;
    }
    const double r1 = c0 > 0.0 ? fmax(c1 / c0, 0.0) : 0.0;
    return fmin(fmax((double)P->m * (1.0 - r1) / (1.0 + r1), 1.0), (double)P->m);
}

/* The point of the profile of T being worked on. */
typedef struct {
    double T;
    double theta[LS_MAX_P];
    double sse;
} profile_point;

/* The profile at T from the best point b: the parameters moved by the linear
 * prediction x (d z / d T = -x), then refitted. */
static void profile_at(problem *P, const profile_point *b, const double *x, double T,
                       int iterations, profile_point *out)
{
    out->T = T;
    for (size_t j = 0; j < P->n; ++j) {
        out->theta[j] = b->theta[j] - x[j] * (T - b->T) * P->scale[j];
    }
    project(P->setup, P->ne, out->theta);
    lm(P, out->theta, T, iterations, &out->sse);
}

static double on_grid(const problem *P, double T)
{
    return fmin(fmax(P->h_T * floor(T / P->h_T + 0.5), P->T_lo), P->T_hi);
}

/*
 * Newton steps in T on the profile from best (P->r, J, g at best): the
 * Gauss-Newton model of the profile is SSE(T + d) = SSE - 2 d g'.r + d^2 |g'|^2
 * with g' the part of dsim/dT the other parameters cannot produce (the
 * envelope: they are refitted). Sets *x = J^+ g and *curv = |g'|^2 at the
 * returned best. Returns 0 or a negative enum ls_error.
 */
static int newton_T(problem *P, profile_point *best, double *x, double *curv)
{
    double *gp = P->r_try;
    keep(P, false);
    for (int k = 0; k < T_NEWTON_MAX; ++k) {
        int err = split(P, P->g, x, gp);
        if (err != LS_OK) {
            return err;
        }
        *curv = dot(gp, gp, P->m);
        if (!(*curv > 0.0)) {
            return LS_OK;
        }
        const double d = dot(gp, P->r, P->m) / *curv;
        double steps = fmin(fmax(floor(d / P->h_T + 0.5), -T_STEP_MAX), T_STEP_MAX);
        bool moved = false;
        while (!moved && steps != 0.0) {
            const double T = on_grid(P, best->T + steps * P->h_T);
            if (T == best->T) {
                break;
            }
            profile_point tried;
            profile_at(P, best, x, T, T_REFIT_ITERATIONS, &tried);
            if (tried.sse < best->sse) {
                *best = tried;
                keep(P, false);
                moved = true;
            } else {
                steps = steps / 2.0;
                steps = steps > 0.0 ? floor(steps) : ceil(steps);
            }
        }
        keep(P, true);
        if (!moved) {
            err = split(P, P->g, x, gp);
            *curv = dot(gp, gp, P->m);
            return err;
        }
    }
    return LS_OK;
}

/*
 * One edge of the interval of T (side -1 or +1) around best: where the
 * profile rises by delta above best->sse, between the grid points tried
 * (from the Gauss-Newton half-width w, doubling), by the quadratic through
 * the minimum. A lower point found on the way is returned in *lower
 * (then *found is true). Returns the edge, or the range's end when the
 * profile stays within delta up to it (*open set).
 */
static double interval_edge(problem *P, const profile_point *best, const double *x, double w,
                            double delta, int side, bool *open, profile_point *lower,
                            bool *found)
{
    const double end = side < 0 ? P->T_lo : P->T_hi;
    double inside = best->T;
    double dist = fmax(ceil(w / P->h_T), 1.0) * P->h_T;
    *open = false;
    for (int k = 0; k < T_EDGE_TRIES; ++k) {
        const double T = on_grid(P, best->T + (double)side * dist);
        if (T == inside) {
            *open = true;
            return end;
        }
        profile_point tried;
        profile_at(P, best, x, T, T_EDGE_ITERATIONS, &tried);
        if (tried.sse < best->sse && (!*found || tried.sse < lower->sse)) {
            *lower = tried;
            *found = true;
        }
        const double rise = tried.sse - best->sse;
        if (rise >= delta) {
            const double edge = best->T + (T - best->T) * sqrt(delta / rise);
            return side < 0 ? fmin(fmax(edge, T), inside) : fmax(fmin(edge, T), inside);
        }
        inside = T;
        dist *= 2.0;
    }
    *open = inside == end;
    return inside;
}

/* T at its profile minimum and its interval into out; theta, *sse and
 * P->r, J, g at the minimum. Returns 0 or a negative enum ls_error. */
static int profile_T(problem *P, double *theta, double *T, double *sse, oe_result *out)
{
    profile_point best = {*T, {0}, *sse}, lower;
    memcpy(best.theta, theta, P->n * sizeof *theta);
    double x[LS_MAX_P], curv = 0.0, lo = best.T, hi = best.T;
    bool open_lo = false, open_hi = false;
    int err = LS_OK;
    /* A lower point found while looking for the edges restarts the search there. */
    for (int restart = 0; restart < 3 && err == LS_OK; ++restart) {
        err = newton_T(P, &best, x, &curv);
        if (err != LS_OK) {
            break;
        }
        const double n_eff = effective_samples(P);
        const double delta = best.sse * expm1(CHI2_1_95 / n_eff);
        const double w = curv > 0.0 ? sqrt(delta / curv) : P->T_hi - P->T_lo;
        bool found = false;
        lo = interval_edge(P, &best, x, w, delta, -1, &open_lo, &lower, &found);
        hi = interval_edge(P, &best, x, w, delta, +1, &open_hi, &lower, &found);
        if (!found) {
            break;
        }
        best = lower;
        lm(P, best.theta, best.T, 0, &best.sse);
        keep(P, false);
    }
    keep(P, true);
    memcpy(theta, best.theta, P->n * sizeof *theta);
    *T = best.T;
    *sse = best.sse;
    out->T_lo_s = lo;
    out->T_hi_s = hi;
    const double range = P->T_hi - P->T_lo;
    if (best.T <= P->T_lo || best.T >= P->T_hi) {
        out->T_warning = "the cost is least at the edge of the T range: T may lie beyond it";
    } else if (open_lo || open_hi || hi - lo > T_FLAT_SHARE * range) {
        out->T_warning = "the cost is flat in T: it stays within its noise over much of the range";
    }
    return err;
}

/* Covariance of theta from the Jacobian at the optimum (and T's column when
 * T was fitted: the marginal covariance). */
static int covariance(problem *P, double sse, bool with_T, oe_result *out)
{
    const size_t n = P->n, p = n + (with_T ? 1u : 0u), m = P->m;
    if (m <= p) {
        return LS_ESHAPE;
    }
    double *A = malloc(m * p * sizeof *A);
    if (A == NULL) {
        return LS_ENOMEM;
    }
    for (size_t i = 0; i < m; ++i) {
        memcpy(A + i * p, P->J + i * n, n * sizeof *A);
        if (with_T) {
            A[i * p + n] = P->g[i];
        }
    }
    ls_result lin;
    const int err = ls_solve(A, m, p, P->r, &lin);
    if (err == LS_OK) {
        const double s2 = sse / (double)(m - p);
        for (size_t i = 0; i < n; ++i) {
            for (size_t j = 0; j < n; ++j) {
                /* lin.cov is scaled by lin's own s2; use the true SSE. */
                const double c = lin.s2 > 0.0 ? lin.cov[i * p + j] / lin.s2 * s2 : 0.0;
                out->cov[i * n + j] = c * P->scale[i] * P->scale[j];
            }
            out->se[i] = sqrt(out->cov[i * n + i]);
        }
    }
    free(A);
    return err;
}

int oe_fit(const oe_setup *setup, const ident_run *runs, size_t n_runs, oe_result *out)
{
    memset(out, 0, sizeof *out);
    problem P;
    memset(&P, 0, sizeof P);
    P.setup = setup;
    P.runs = runs;
    P.n_runs = n_runs;
    P.ne = eqerr_coeff_count(setup->start.form, setup->start.order);
    size_t n = P.ne;
    for (size_t j = 0; j < P.ne; ++j) {
        P.wrt[j].kind = IDENT_SENS_E;
        P.wrt[j].index = (unsigned)j;
        P.scale[j] = setup->e_scale[j];
    }
    double theta[LS_MAX_P];
    for (size_t j = 0; j < P.ne; ++j) {
        theta[j] = (double)setup->start.e[j];
    }
    for (size_t k = 0; k < setup->n_candidates; ++k) {
        const candidate_info *info = candidate_get(setup->candidates[k]);
        out->candidate_at[k] = n;
        for (size_t j = 0; j < info->n_params && n < LS_MAX_P; ++j, ++n) {
            P.wrt[n].kind = candidate_sens(setup->candidates[k], j);
            P.wrt[n].index = 0u;
            theta[n] = setup->candidate_start[k][j];
            P.scale[n] = info->scale[j];
        }
    }
    P.n = n;
    P.wrt[n].kind = IDENT_SENS_T;
    P.wrt[n].index = 0u;
    size_t longest = 0;
    for (size_t k = 0; k < n_runs; ++k) {
        P.m += runs[k].n;
        longest = runs[k].n > longest ? runs[k].n : longest;
    }
    if (n_runs == 0u || n + 1u > LS_MAX_P || P.m <= n + 1u || setup->substeps == 0u) {
        return LS_ESHAPE;
    }
    P.h_T = runs[0].dt / (double)setup->substeps;
    /* The range on the simulation's grid, T >= 2 steps (model_init). */
    P.T_lo = fmax(ceil(setup->T_min_s / P.h_T - 1e-9), 2.0) * P.h_T;
    P.T_hi = fmin(floor(setup->T_max_s / P.h_T + 1e-9), floor(MODEL_T_MAX_S / P.h_T + 1e-9)) *
             P.h_T;
    double T = setup->start.T_s;
    if (setup->fit_T) {
        if (!(P.T_lo <= P.T_hi)) {
            return LS_ESHAPE;
        }
        T = on_grid(&P, T);
    }
    project(setup, P.ne, theta);
    P.sens = malloc(longest * (n + 1u) * sizeof *P.sens);
    P.r = malloc(P.m * sizeof *P.r);
    P.r_try = malloc(P.m * sizeof *P.r_try);
    P.J = malloc(P.m * n * sizeof *P.J);
    P.g = malloc(P.m * sizeof *P.g);
    P.keep_r = malloc(P.m * sizeof *P.keep_r);
    P.keep_J = malloc(P.m * n * sizeof *P.keep_J);
    P.keep_g = malloc(P.m * sizeof *P.keep_g);
    int err = P.sens == NULL || P.r == NULL || P.r_try == NULL || P.J == NULL || P.g == NULL ||
                      P.keep_r == NULL || P.keep_J == NULL || P.keep_g == NULL
                  ? LS_ENOMEM
                  : LS_OK;
    double sse = 0.0;
    out->T_lo_s = out->T_hi_s = T;
    if (err == LS_OK) {
        out->iterations = lm(&P, theta, T, setup->max_iterations, &sse);
        err = isfinite(sse) ? LS_OK : LS_ERANK;
    }
    if (err == LS_OK && setup->fit_T) {
        err = profile_T(&P, theta, &T, &sse, out);
    }
    if (err == LS_OK) {
        err = covariance(&P, sse, setup->fit_T, out);
    }
    out->n_theta = n;
    memcpy(out->theta, theta, n * sizeof *theta);
    out->sse = sse;
    out->n_samples = P.m;
    out->simulations = P.sims;
    out->T_s = T;
    oe_params(setup, theta, &out->params);
    out->params.T_s = T;
    free(P.sens);
    free(P.r);
    free(P.r_try);
    free(P.J);
    free(P.g);
    free(P.keep_r);
    free(P.keep_J);
    free(P.keep_g);
    return err;
}
