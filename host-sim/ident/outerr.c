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
/* Damped solves per iteration before giving up (lambda grows 10x each). */
#define LM_TRIES_MAX 8
/* The 95 % point of chi-square with one degree of freedom: the profile
 * likelihood interval of T. */
#define CHI2_1_95 3.841
/* The profile of T: Newton steps at most, each at most this long (s); the
 * iterations of a refit at a new T (it starts from the linear prediction,
 * so it has little left to do); tries per interval edge. */
#define T_NEWTON_MAX 4
#define T_STEP_MAX_S 0.01
#define T_REFIT_ITERATIONS 3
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
    memset(setup->candidate_held[setup->n_candidates], 0, sizeof setup->candidate_held[0]);
    ++setup->n_candidates;
    return 0;
}

/* Candidate k's parameters: the free ones from theta (from *at on, which
 * moves past them), the held ones from its start. */
static void candidate_full(const oe_setup *setup, size_t k, const double *theta, size_t *at,
                           double *full)
{
    for (size_t j = 0; j < candidate_get(setup->candidates[k])->n_params; ++j) {
        full[j] = setup->candidate_held[k][j] ? setup->candidate_start[k][j] : theta[(*at)++];
    }
}

void oe_params(const oe_setup *setup, const double *theta, model_params *p)
{
    *p = setup->start;
    size_t at = eqerr_coeff_count(p->form, p->order);
    for (size_t j = 0; j < at; ++j) {
        p->e[j] = (real_t)theta[j];
    }
    for (size_t k = 0; k < setup->n_candidates; ++k) {
        double full[CANDIDATE_MAX_PARAMS] = {0.0};
        candidate_full(setup, k, theta, &at, full);
        candidate_apply(setup->candidates[k], full, setup->stiction_band_radps, &p->effects);
    }
}

int oe_simulate(const model_params *p, const ident_run *run, unsigned substeps, double *sim)
{
    const double phi0 = run->phi[0] - (double)p->effects.encoder_offset_rad;
    return ident_simulate(p, phi0, run->u, run->n, run->dt, substeps, sim);
}


int oe_simulate_released(const model_params *p, const ident_run *run, unsigned substeps,
                         double *sim)
{
    double *s = malloc(run->n * sizeof *s);
    if (s == NULL) {
        return IDENT_SIM_ENOMEM;
    }
    /* One Gauss-Newton step, exact to second order in the fraction of a
     * count it moves: the sensitivity one RK4 step per sample, T on that
     * grid (evaluate() says why that is enough), the angle at substeps. */
    model_params coarse = *p;
    coarse.T_s = fmax(run->dt * floor(p->T_s / run->dt + 0.5), 2.0 * run->dt);
    const ident_sens_param release = {IDENT_SENS_RELEASE, 0u};
    const double phi0 = run->phi[0] - (double)p->effects.encoder_offset_rad;
    int err = ident_simulate_sens(&coarse, phi0, run->u, run->n, run->dt, 1u, &release, 1u, sim, s);
    if (err == 0) {
        err = oe_simulate(p, run, substeps, sim);
    }
    double ss = 0.0, sr = 0.0;
    for (size_t i = 0; err == 0 && i < run->n; ++i) {
        ss += s[i] * s[i];
        sr += s[i] * (run->phi[i] - sim[i]);
    }
    const double d = ss > 0.0 ? sr / ss : 0.0;
    for (size_t i = 0; err == 0 && i < run->n; ++i) {
        sim[i] += s[i] * d;
    }
    free(s);
    return err;
}

/* Each candidate's parameters onto what physics allows. */
static void project(const oe_setup *setup, size_t ne, double *theta)
{
    size_t at = ne;
    for (size_t k = 0; k < setup->n_candidates; ++k) {
        const size_t from = at;
        double full[CANDIDATE_MAX_PARAMS] = {0.0};
        candidate_full(setup, k, theta, &at, full);
        candidate_project(setup->candidates[k], full);
        for (size_t j = 0, i = from; j < candidate_get(setup->candidates[k])->n_params; ++j) {
            if (!setup->candidate_held[k][j]) {
                theta[i++] = full[j];
            }
        }
    }
}

/* The sensitivity that candidate kind's parameter j is (sim.h). */
static ident_sens_kind candidate_sens(candidate_kind kind, size_t j)
{
    switch (kind) {
    case CANDIDATE_COULOMB:
    case CANDIDATE_STICK_SLIP: /* the running torque; the breakaway is held */
        return IDENT_SENS_COULOMB;
    case CANDIDATE_QUADRATIC:
        return IDENT_SENS_QUADRATIC;
    case CANDIDATE_IMBALANCE:
        return j == 0u ? IDENT_SENS_IMBALANCE_SIN : IDENT_SENS_IMBALANCE_COS;
    case CANDIDATE_OFFSET:
        return IDENT_SENS_OFFSET;
    case CANDIDATE_DELAY:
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
    ident_sens_param wrt[LS_MAX_P + 2u]; /* theta's, T, the release angle */
    double h_T;        /* simulation step: the grid of T, s */
    double T_lo, T_hi; /* the T range on that grid */
    double *sens;      /* one run's sensitivities, n + 1 per sample */
    double *r, *r_try; /* residuals at the point and at a trial */
    double *J;         /* d sim / d z (z = theta / scale), m x n */
    double *g;         /* d sim / d T */
    double *raw;       /* the simulated angles of the last trial, before the residual */
    double raw_theta[LS_MAX_P], raw_T;
    bool raw_valid;    /* raw is for raw_theta, raw_T and the kept release angles */
    double *s;         /* d sim / d release angle, each run's own */
    double *release;   /* each run's release angle, rad */
    double *keep_r, *keep_J, *keep_g, *keep_s, *keep_release; /* all at the best point of T's profile */
    int sims;
    bool diverged;     /* a run diverged at the last Jacobian's point */
    unsigned substeps; /* RK4 steps per sample of the residual */
} problem;

/* Keep r, J, g of the point just evaluated, or bring the kept ones back
 * (cheaper than simulating the point again). */
static void keep(problem *P, bool back)
{
    double *const from[5] = {P->r, P->J, P->g, P->s, P->release};
    double *const to[5] = {P->keep_r, P->keep_J, P->keep_g, P->keep_s, P->keep_release};
    const size_t len[5] = {P->m, P->m * P->n, P->m, P->m, P->n_runs};
    for (int k = 0; k < 5; ++k) {
        memcpy(back ? from[k] : to[k], back ? to[k] : from[k], len[k] * sizeof(double));
    }
    P->raw_valid = P->raw_valid && !back;
}

/* The simulated angles of run k (its samples from `at` on) at p into y, and
 * with_J its sensitivities into P->sens (one RK4 step per sample, T on that
 * grid: the Jacobian needs a few digits, not the residual's accuracy;
 * Gauss-Newton with it still converges to the fine model's optimum, since
 * the residual is noise there). reuse: the angles of the last trial are
 * those of p. Returns 0 or the error of the simulation. */
static int simulate_run(problem *P, const model_params *p, size_t k, size_t at, bool with_J,
                        bool reuse, double *y)
{
    const ident_run *run = &P->runs[k];
    const double T_coarse = fmax(run->dt * floor(p->T_s / run->dt + 0.5), 2.0 * run->dt);
    int err = 0;
    if (with_J) {
        model_params coarse = *p;
        coarse.T_s = T_coarse;
        err = ident_simulate_sens(&coarse, P->release[k], run->u, run->n, run->dt, 1u, P->wrt,
                                  P->n + 2u, y, P->sens);
        ++P->sims;
    }
    if (err == 0 && reuse) {
        memcpy(y, P->raw + at, run->n * sizeof *y);
    } else if (err == 0 && (!with_J || P->substeps != 1u || T_coarse != p->T_s)) {
        err = ident_simulate(p, P->release[k], run->u, run->n, run->dt, P->substeps, y);
        ++P->sims;
    }
    if (!with_J) {
        memcpy(P->raw + at, y, run->n * sizeof *y);
    }
    return err;
}

/* Run k's simulated angles in y into its residual with the release angle
 * at its optimum along s (P->s from `at` on, taken from P->sens first when
 * with_J, which also moves the kept angle); adds the run's squared errors
 * to *sse, returns |s|^2. */
static double release_residual(problem *P, size_t k, size_t at, bool with_J, int err, double *y,
                               double *sse)
{
    const ident_run *run = &P->runs[k];
    const size_t nw = P->n + 2u;
    double *s = P->s + at;
    double sr = 0.0, ss = 0.0;
    for (size_t i = 0; i < run->n; ++i) {
        y[i] = err == 0 ? run->phi[i] - y[i] : DIVERGED_ERROR_RAD;
        if (with_J) {
            s[i] = err == 0 ? P->sens[i * nw + P->n + 1u] : 0.0;
        }
        ss += s[i] * s[i];
        sr += s[i] * y[i];
    }
    const double d = err == 0 && ss > 0.0 ? sr / ss : 0.0;
    for (size_t i = 0; i < run->n; ++i) {
        y[i] -= s[i] * d;
        *sse += y[i] * y[i];
    }
    if (with_J) {
        P->release[k] += d;
    }
    return ss;
}

/* Run k's rows of J and g (from `at` on) from P->sens, orthogonal to its
 * release sensitivity s (|s|^2 = ss): the variable projection. */
static void jacobian_rows(problem *P, size_t k, size_t at, int err, double ss, double *J,
                          double *g)
{
    const size_t n = P->n, nw = n + 2u, len = P->runs[k].n;
    const double *s = P->s + at;
    double *Jk = J + at * n, *gk = g + at;
    double along[LS_MAX_P + 1u] = {0};
    for (size_t i = 0; i < len; ++i) {
        for (size_t j = 0; j < n; ++j) {
            Jk[i * n + j] = err == 0 ? P->sens[i * nw + j] * P->scale[j] : 0.0;
            along[j] += s[i] * Jk[i * n + j];
        }
        gk[i] = err == 0 ? P->sens[i * nw + n] : 0.0;
        along[n] += s[i] * gk[i];
    }
    for (size_t j = 0; ss > 0.0 && j <= n; ++j) {
        along[j] /= ss;
    }
    for (size_t i = 0; ss > 0.0 && i < len; ++i) {
        for (size_t j = 0; j < n; ++j) {
            Jk[i * n + j] -= s[i] * along[j];
        }
        gk[i] -= s[i] * along[n];
    }
}

/*
 * The residuals at theta and T into res (and the Jacobian into J and g when
 * J is not NULL); returns the sum of squares. The release angle of each run
 * is a parameter too (the log gives it only to an encoder count, and half a
 * count at the release biases T by milliseconds), eliminated by variable
 * projection: at every point it is at its optimum for that run, by a
 * Gauss-Newton step along its sensitivity s (one step is exact to second
 * order in a fraction of a count), and J and g are the parts orthogonal to
 * s. A Jacobian evaluation moves the kept angles and s; a trial uses them,
 * and stops at the run where the sum reaches `bound` (INFINITY: none): a
 * trial of Levenberg-Marquardt that cannot be accepted needs no more runs.
 */
static double evaluate(problem *P, const double *theta, double T, double bound, double *res,
                       double *J, double *g)
{
    model_params p;
    oe_params(P->setup, theta, &p);
    p.T_s = T;
    const bool with_J = J != NULL;
    /* A Jacobian at the trial just accepted: its angles are simulated already. */
    const bool reuse = with_J && P->raw_valid && T == P->raw_T &&
                       memcmp(theta, P->raw_theta, P->n * sizeof *theta) == 0;
    double sse = 0.0;
    size_t at = 0;
    if (with_J) {
        P->diverged = false;
    }
    for (size_t k = 0; k < P->n_runs; ++k) {
        const int err = simulate_run(P, &p, k, at, with_J, reuse, res + at);
        const double ss = release_residual(P, k, at, with_J, err, res + at, &sse);
        if (with_J) {
            P->diverged = P->diverged || err != 0;
            P->raw_valid = false;
            jacobian_rows(P, k, at, err, ss, J, g);
        } else if (sse >= bound) {
            P->raw_valid = false;
            return sse;
        }
        at += P->runs[k].n;
    }
    if (!with_J) {
        memcpy(P->raw_theta, theta, P->n * sizeof *theta);
        P->raw_T = T;
        P->raw_valid = true;
    }
    return sse;
}

/*
 * Levenberg-Marquardt from theta at T for at most max_it accepted steps.
 * Leaves theta and *sse at the final theta, and P->r, P->J, P->g there too
 * when final_J (else they may belong to the step before). Returns the
 * accepted steps.
 */
static int lm(problem *P, double *theta, double T, int max_it, bool final_J, double *sse)
{
    const size_t m = P->m, n = P->n;
    double lambda = 1e-3;
    int it = 0;
    bool done = false;
    *sse = evaluate(P, theta, T, INFINITY, P->r, P->J, P->g);
    for (;;) {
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
        double sse_new = *sse, t[LS_MAX_P] = {0.0};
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
            sse_new = evaluate(P, t, T, *sse, P->r_try, NULL, NULL);
            if (sse_new < *sse) {
                accepted = true;
            } else {
                lambda *= 10.0;
            }
        }
        if (!accepted) {
            break;
        }
        lambda = fmax(lambda / 3.0, 1e-9);
        memcpy(theta, t, n * sizeof *theta);
        ++it;
        done = (*sse - sse_new) / *sse < OE_GAIN_MIN;
        if ((done || it >= max_it) && !final_J) {
            *sse = sse_new;
            break;
        }
        *sse = evaluate(P, theta, T, INFINITY, P->r, P->J, P->g);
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
                       int iterations, bool final_J, profile_point *out)
{
    out->T = T;
    for (size_t j = 0; j < P->n; ++j) {
        out->theta[j] = b->theta[j] - x[j] * (T - b->T) * P->scale[j];
    }
    project(P->setup, P->ne, out->theta);
    lm(P, out->theta, T, iterations, final_J, &out->sse);
}

static double on_grid(const problem *P, double T)
{
    return fmin(fmax(P->h_T * floor(T / P->h_T + 0.5), P->T_lo), P->T_hi);
}

/*
 * The profile at T from the best point b (P->J, r, g still b's), for the
 * interval's edges where only the cost is wanted: the parameters moved by
 * the linear prediction x, the residual simulated there, and the
 * Gauss-Newton step from it taken in the model, with b's Jacobian:
 * SSE - c^T G^-1 c, c = J^T r, G = J^T J. Exact to second order in the
 * distance, one simulation per run.
 */
static double profile_predicted(problem *P, const profile_point *b, const double *x,
                                const double *G, double T)
{
    double theta[LS_MAX_P], c[LS_MAX_P], dz[LS_MAX_P], unused[LS_MAX_P * LS_MAX_P];
    for (size_t j = 0; j < P->n; ++j) {
        theta[j] = b->theta[j] - x[j] * (T - b->T) * P->scale[j];
    }
    project(P->setup, P->ne, theta);
    const double sse = evaluate(P, theta, T, INFINITY, P->r_try, NULL, NULL);
    ls_gram(P->J, P->m, P->n, P->r_try, unused, c);
    if (ls_spd_solve(G, P->n, c, dz) != LS_OK) {
        return sse;
    }
    return fmax(sse - dot(c, dz, P->n), 0.0);
}

/* The profile's prediction at best itself, with G = J^T J of best's
 * Jacobian (P->J, r): best is the end of an iteration cap or of a stop on
 * a small gain, so the prediction's own Gauss-Newton step gains there too,
 * and a prediction elsewhere is judged against this one. */
static double predicted_at_best(const problem *P, const profile_point *best, double *G)
{
    double c[LS_MAX_P], dz[LS_MAX_P];
    ls_gram(P->J, P->m, P->n, P->r, G, c);
    return ls_spd_solve(G, P->n, c, dz) == LS_OK ? best->sse - dot(c, dz, P->n) : best->sse;
}

/* Best moved by `steps` grid steps of T, halved until a refit there is
 * lower; a step whose prediction (one simulation per run) is not below the
 * prediction at best is halved without the refit (several). P->r, J, g at
 * best on return. Returns whether best moved. */
static bool line_search_T(problem *P, profile_point *best, const double *x, double steps)
{
    double G[LS_MAX_P * LS_MAX_P];
    const double at_best = predicted_at_best(P, best, G);
    while (steps != 0.0) {
        const double T = on_grid(P, best->T + steps * P->h_T);
        if (T == best->T) {
            break;
        }
        if (profile_predicted(P, best, x, G, T) < at_best) {
            profile_point tried;
            profile_at(P, best, x, T, T_REFIT_ITERATIONS, true, &tried);
            if (tried.sse < best->sse) {
                *best = tried;
                keep(P, false);
                return true;
            }
            keep(P, true);
        }
        steps = steps / 2.0;
        steps = steps > 0.0 ? floor(steps) : ceil(steps);
    }
    return false;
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
        const double most = floor(T_STEP_MAX_S / P->h_T + 0.5);
        const double steps = fmin(fmax(floor(d / P->h_T + 0.5), -most), most);
        const bool moved = line_search_T(P, best, x, steps);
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
 * the minimum. A lower point found on the way sets *lower_T (then *found).
 * Returns the edge, or the range's end when the profile stays within delta
 * up to it (*open set).
 */
static double interval_edge(problem *P, const profile_point *best, const double *x,
                            const double *G, double w, double delta, int side, bool *open,
                            double *lower_T, double *lower_sse, bool *found)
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
        const double sse = profile_predicted(P, best, x, G, T);
        if (sse < best->sse && (!*found || sse < *lower_sse)) {
            *lower_T = T;
            *lower_sse = sse;
            *found = true;
        }
        const double rise = sse - best->sse;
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
    profile_point best = {*T, {0}, *sse};
    memcpy(best.theta, theta, P->n * sizeof *theta);
    /* Until the edges are found, the interval is the range. */
    double x[LS_MAX_P], curv = 0.0, lo = P->T_lo, hi = P->T_hi;
    bool open_lo = false, open_hi = false;
    int err = LS_OK;
    /* A lower point found while looking for the edges restarts the search there. */
    for (int restart = 0; restart < 2 && err == LS_OK; ++restart) {
        err = newton_T(P, &best, x, &curv);
        if (err != LS_OK) {
            break;
        }
        const double n_eff = effective_samples(P);
        const double delta = best.sse * expm1(CHI2_1_95 / n_eff);
        const double w = curv > 0.0 ? sqrt(delta / curv) : P->T_hi - P->T_lo;
        double G[LS_MAX_P * LS_MAX_P], unused[LS_MAX_P], lower_T = best.T, lower_sse = best.sse;
        ls_gram(P->J, P->m, P->n, P->r, G, unused);
        bool found = false;
        lo = interval_edge(P, &best, x, G, w, delta, -1, &open_lo, &lower_T, &lower_sse, &found);
        hi = interval_edge(P, &best, x, G, w, delta, +1, &open_hi, &lower_T, &lower_sse, &found);
        if (!found) {
            break;
        }
        profile_point lower;
        profile_at(P, &best, x, lower_T, T_REFIT_ITERATIONS, true, &lower);
        if (!(lower.sse < best.sse)) {
            keep(P, true);
            break;
        }
        best = lower;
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

/* P's parameter layout from setup: the e_i, then each candidate's free
 * parameters (their theta index into out->candidate_at), then T and the
 * release angle as sensitivities; theta at the start. Returns the count. */
static size_t layout(problem *P, const oe_setup *setup, double *theta, oe_result *out)
{
    P->ne = eqerr_coeff_count(setup->start.form, setup->start.order);
    size_t n = P->ne;
    for (size_t j = 0; j < P->ne; ++j) {
        P->wrt[j].kind = IDENT_SENS_E;
        P->wrt[j].index = (unsigned)j;
        P->scale[j] = setup->e_scale[j];
        theta[j] = (double)setup->start.e[j];
    }
    for (size_t k = 0; k < setup->n_candidates; ++k) {
        const candidate_info *info = candidate_get(setup->candidates[k]);
        out->candidate_at[k] = n;
        for (size_t j = 0; j < info->n_params && n < LS_MAX_P; ++j) {
            if (setup->candidate_held[k][j]) {
                continue;
            }
            P->wrt[n].kind = candidate_sens(setup->candidates[k], j);
            P->wrt[n].index = 0u;
            theta[n] = setup->candidate_start[k][j];
            P->scale[n] = info->scale[j];
            ++n;
        }
    }
    P->n = n;
    P->wrt[n].kind = IDENT_SENS_T;
    P->wrt[n + 1u].kind = IDENT_SENS_RELEASE;
    return n;
}

static void free_arrays(problem *P)
{
    free(P->sens);
    free(P->r);
    free(P->r_try);
    free(P->J);
    free(P->g);
    free(P->keep_r);
    free(P->keep_J);
    free(P->keep_g);
    free(P->s);
    free(P->raw);
    free(P->keep_s);
    free(P->release);
    free(P->keep_release);
}

/* P's work arrays for runs of at most `longest` samples, every release
 * angle at the measured one. LS_OK or LS_ENOMEM. */
static int alloc_arrays(problem *P, size_t longest)
{
    const size_t m = P->m, n = P->n;
    P->sens = malloc(longest * (n + 2u) * sizeof *P->sens);
    P->r = malloc(m * sizeof *P->r);
    P->r_try = malloc(m * sizeof *P->r_try);
    P->J = malloc(m * n * sizeof *P->J);
    P->g = malloc(m * sizeof *P->g);
    P->keep_r = malloc(m * sizeof *P->keep_r);
    P->keep_J = malloc(m * n * sizeof *P->keep_J);
    P->keep_g = malloc(m * sizeof *P->keep_g);
    P->s = calloc(m, sizeof *P->s);
    P->raw = malloc(m * sizeof *P->raw);
    P->keep_s = malloc(m * sizeof *P->keep_s);
    P->release = malloc(P->n_runs * sizeof *P->release);
    P->keep_release = malloc(P->n_runs * sizeof *P->keep_release);
    if (P->sens == NULL || P->r == NULL || P->r_try == NULL || P->J == NULL || P->g == NULL ||
        P->keep_r == NULL || P->keep_J == NULL || P->keep_g == NULL || P->s == NULL ||
        P->raw == NULL || P->keep_s == NULL || P->release == NULL || P->keep_release == NULL) {
        return LS_ENOMEM;
    }
    for (size_t k = 0; k < P->n_runs; ++k) {
        P->release[k] = P->runs[k].phi[0] - (double)P->setup->start.effects.encoder_offset_rad;
    }
    return LS_OK;
}

/* The range of T on the simulation's grid (T >= 2 steps, model_init) and T
 * to start from on it. LS_OK, or LS_ESHAPE when the range is empty. */
static int T_range(problem *P, double *T)
{
    const oe_setup *setup = P->setup;
    P->h_T = P->runs[0].dt / (double)setup->substeps;
    P->T_lo = fmax(ceil(setup->T_min_s / P->h_T - 1e-9), 2.0) * P->h_T;
    P->T_hi = fmin(floor(setup->T_max_s / P->h_T + 1e-9), floor(MODEL_T_MAX_S / P->h_T + 1e-9)) *
              P->h_T;
    *T = setup->start.T_s;
    if (setup->fit_T) {
        if (!(P->T_lo <= P->T_hi)) {
            return LS_ESHAPE;
        }
        *T = on_grid(P, *T);
    }
    return LS_OK;
}

/* Levenberg-Marquardt at T, then T's profile when it is fitted, then the
 * covariance, into out. Returns 0 or a negative enum ls_error. */
static int fit(problem *P, double *theta, double *T, double *sse, oe_result *out)
{
    const oe_setup *setup = P->setup;
    out->T_lo_s = out->T_hi_s = *T;
    out->iterations = lm(P, theta, *T, setup->max_iterations, true, sse);
    int err = isfinite(*sse) ? LS_OK : LS_ERANK;
    /* A model that diverges has no profile in T worth the search; with no
     * iterations asked for, the model is only evaluated, T as given. */
    if (err == LS_OK && setup->fit_T && setup->max_iterations > 0 && !P->diverged) {
        err = profile_T(P, theta, T, sse, out);
    }
    if (err == LS_OK) {
        err = covariance(P, *sse, setup->fit_T, out);
    }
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
    P.substeps = setup->substeps;
    double theta[LS_MAX_P];
    const size_t n = layout(&P, setup, theta, out);
    size_t longest = 0;
    for (size_t k = 0; k < n_runs; ++k) {
        P.m += runs[k].n;
        longest = runs[k].n > longest ? runs[k].n : longest;
    }
    if (n_runs == 0u || n + 1u > LS_MAX_P || P.m <= n + 1u + n_runs || setup->substeps == 0u) {
        return LS_ESHAPE;
    }
    double T;
    if (T_range(&P, &T) != LS_OK) {
        return LS_ESHAPE;
    }
    project(setup, P.ne, theta);
    double sse = 0.0;
    int err = alloc_arrays(&P, longest);
    if (err == LS_OK) {
        err = fit(&P, theta, &T, &sse, out);
    }
    out->n_theta = n;
    memcpy(out->theta, theta, n * sizeof *theta);
    out->sse = sse;
    out->n_samples = P.m;
    out->simulations = P.sims;
    out->T_s = T;
    oe_params(setup, theta, &out->params);
    out->params.T_s = T;
    free_arrays(&P);
    return err;
}
