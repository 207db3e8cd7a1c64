/* The equation-error start of a trace refit (trace_start.h). */
#include "ident/trace_start.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* Coarse step of the start's T sweep, in steps of the identification grid. */
#define COARSE 5.0

/* One fit run as the start sees it. */
typedef struct {
    ident_run view;          /* the run with the measurement effects undone */
    double *phi_buf;         /* the angle of a view that changes it */
    double *u_buf;           /* servo torque plus the kept torque effects */
    double *extra[EQERR_MAX_EXTRA];
    eqerr_signals sig;
    bool prepared;
} start_run;

typedef struct {
    const trace_start_ctx *ctx;
    const model_params *current;
    const trace_effects *kept;
    candidate_kind add;
    start_run run[IDENT_MAX_RUNS];
} start_work;

static double qsb_of(const model_rig *r)
{
    return 0.5 * (double)r->rho_kgpm3 * (double)r->u_inf_mps * (double)r->u_inf_mps *
           (double)r->s_w_m2 * (double)r->b_w_m;
}

static void release_signals(start_work *w)
{
    for (size_t r = 0; r < w->ctx->n_fit; ++r) {
        if (w->run[r].prepared) {
            eqerr_signals_free(&w->run[r].sig);
            w->run[r].prepared = false;
        }
    }
}

static void free_work(start_work *w)
{
    release_signals(w);
    for (size_t r = 0; r < w->ctx->n_fit; ++r) {
        free(w->run[r].phi_buf);
        free(w->run[r].u_buf);
        for (size_t j = 0; j < EQERR_MAX_EXTRA; ++j) {
            free(w->run[r].extra[j]);
        }
    }
}

static int alloc_work(start_work *w)
{
    int status = 0;
    for (size_t r = 0; r < w->ctx->n_fit; ++r) {
        const size_t n = w->ctx->runs[r].n;
        start_run *s = &w->run[r];
        s->phi_buf = malloc(n * sizeof(double));
        s->u_buf = malloc(n * sizeof(double));
        status |= s->phi_buf == NULL || s->u_buf == NULL ? -1 : 0;
        for (size_t j = 0; j < EQERR_MAX_EXTRA; ++j) {
            s->extra[j] = malloc(n * sizeof(double));
            status |= s->extra[j] == NULL ? -1 : 0;
        }
    }
    return status;
}

/* The runs through the views of the kept measurement effects and, when
 * add_theta is given, of the added one. */
static void make_views(start_work *w, const double *add_theta)
{
    for (size_t r = 0; r < w->ctx->n_fit; ++r) {
        start_run *s = &w->run[r];
        s->view = w->ctx->runs[r];
        for (size_t k = 0; k < w->kept->n; ++k) {
            const candidate_info *c = candidate_get(w->kept->kind[k]);
            if (c->view != NULL) {
                const ident_run in = s->view;
                c->view(w->kept->theta[k], &in, s->phi_buf, &s->view);
            }
        }
        if (add_theta != NULL) {
            const ident_run in = s->view;
            candidate_get(w->add)->view(add_theta, &in, s->phi_buf, &s->view);
        }
    }
}

/* The kept torque effects are known: they move to the servo side of eq. (40). */
static void fold_kept_torque(start_work *w, start_run *s, double qsb)
{
    model_effects fx;
    memset(&fx, 0, sizeof fx);
    bool any = false;
    for (size_t k = 0; k < w->kept->n; ++k) {
        if (candidate_get(w->kept->kind[k])->unit_torque != NULL) {
            candidate_apply(w->kept->kind[k], w->kept->theta[k], w->ctx->stiction_band_radps, &fx);
            any = true;
        }
    }
    if (!any) {
        return;
    }
    for (size_t i = 0; i < s->view.n; ++i) {
        const double tau =
            (double)model_effect_torque(&fx, (real_t)s->sig.phi[i], (real_t)s->sig.phidot[i]);
        s->u_buf[i] = s->view.u[i] + tau;
        s->sig.cl[i] -= tau / qsb;
    }
    s->view.u = s->u_buf;
}

/* The added torque effect's regressors: its torque at unit size, in C_l. */
static void add_regressors(start_work *w, start_run *s, double qsb)
{
    const candidate_info *c = candidate_get(w->add);
    s->sig.n_extra = c->unit_torque != NULL ? c->n_regressors : 0u;
    for (size_t j = 0; j < s->sig.n_extra; ++j) {
        model_effects unit;
        memset(&unit, 0, sizeof unit);
        c->unit_torque(j, w->ctx->stiction_band_radps, &unit);
        for (size_t i = 0; i < s->view.n; ++i) {
            s->extra[j][i] = (double)model_effect_torque(&unit, (real_t)s->sig.phi[i],
                                                         (real_t)s->sig.phidot[i]) /
                             qsb;
        }
        s->sig.extra[j] = s->extra[j];
    }
}

/* Signals of every view, the kept torques folded in, the added regressors on. */
static int prepare_signals(start_work *w)
{
    const ident_fit_result *b = w->ctx->base;
    const double qsb = qsb_of(&w->current->rig);
    for (size_t r = 0; r < w->ctx->n_fit; ++r) {
        start_run *s = &w->run[r];
        if (eqerr_prepare(&s->view, b->sg_half, b->cl_window, &w->current->rig, &s->sig) != 0) {
            release_signals(w);
            return -1;
        }
        s->prepared = true;
        s->sig.run = &s->view;
        fold_kept_torque(w, s, qsb);
        add_regressors(w, s, qsb);
    }
    return 0;
}

static eqerr_signals *signals_of(start_work *w, eqerr_signals *sig)
{
    for (size_t r = 0; r < w->ctx->n_fit; ++r) {
        sig[r] = w->run[r].sig;
    }
    return sig;
}

/* The added measurement effect's theta[0]: the grid point of least
 * equation-error SSE at the current T. */
static int grid_search(start_work *w, double *theta)
{
    const candidate_info *c = candidate_get(w->add);
    double best = INFINITY, best_value = 0.0;
    const int steps = (int)floor((c->grid_hi - c->grid_lo) / c->grid_step + 0.5);
    for (int k = 0; k <= steps; ++k) {
        double trial[CANDIDATE_MAX_PARAMS] = {c->grid_lo + (double)k * c->grid_step, 0.0};
        make_views(w, trial);
        if (prepare_signals(w) != 0) {
            return -1;
        }
        eqerr_signals sig[IDENT_MAX_RUNS];
        model_params shape = *w->current;
        double x[LS_MAX_P] = {0}, sse;
        if (eqerr_sse(signals_of(w, sig), w->ctx->n_fit, &shape, x, &sse) == LS_OK &&
            sse < best) {
            best = sse;
            best_value = trial[0];
        }
        release_signals(w);
    }
    theta[0] = best_value;
    return 0;
}

/* T again, coarse to fine: steps of COARSE grid steps over the whole grid,
 * then single steps around the best; the e_i and the regressor
 * coefficients of the best into start and coef. */
static int sweep_T(start_work *w, model_params *start, double *coef)
{
    const ident_fit_result *b = w->ctx->base;
    const double lo = b->sweep[0].T_s, hi = b->sweep[b->n_sweep - 1u].T_s;
    const double step = b->n_sweep > 1u ? b->sweep[1].T_s - b->sweep[0].T_s : w->ctx->runs[0].dt;
    eqerr_sweep_point *sweep = malloc(IDENT_MAX_SWEEP * sizeof *sweep);
    eqerr_signals sig[IDENT_MAX_RUNS];
    signals_of(w, sig);
    ls_result fit;
    size_t np;
    int status = sweep == NULL ||
                         eqerr_sweep(sig, w->ctx->n_fit, lo, COARSE * step, hi, start, &fit, sweep,
                                     IDENT_MAX_SWEEP, &np) != LS_OK
                     ? -1
                     : 0;
    if (status == 0) {
        const double fine_lo = fmax(lo, start->T_s - COARSE * step);
        const double fine_hi = fmin(hi, start->T_s + COARSE * step);
        status = eqerr_sweep(sig, w->ctx->n_fit, fine_lo, step, fine_hi, start, &fit, sweep,
                             IDENT_MAX_SWEEP, &np) != LS_OK
                     ? -1
                     : 0;
    }
    const size_t ne = eqerr_coeff_count(start->form, start->order);
    for (size_t j = 0; status == 0 && j < sig[0].n_extra; ++j) {
        coef[j] = fit.x[ne + j];
    }
    free(sweep);
    return status;
}

int trace_start(const trace_start_ctx *ctx, const model_params *current, const trace_effects *kept,
                candidate_kind add, model_params *start, double theta_add[CANDIDATE_MAX_PARAMS])
{
    start_work *w = calloc(1, sizeof *w);
    if (w == NULL) {
        return -1;
    }
    w->ctx = ctx;
    w->current = current;
    w->kept = kept;
    w->add = add;
    const candidate_info *c = candidate_get(add);
    memset(theta_add, 0, CANDIDATE_MAX_PARAMS * sizeof *theta_add);
    *start = *current;
    int status = alloc_work(w);
    if (status == 0 && c->view != NULL) {
        status = grid_search(w, theta_add);
    }
    if (status == 0) {
        make_views(w, c->view != NULL ? theta_add : NULL);
        status = prepare_signals(w);
    }
    double coef[EQERR_MAX_EXTRA] = {0.0, 0.0};
    if (status == 0) {
        status = sweep_T(w, start, coef);
    }
    if (status == 0 && c->unit_torque != NULL) {
        if (c->from_regressors != NULL) {
            c->from_regressors(coef, theta_add);
        } else {
            memcpy(theta_add, coef, c->n_regressors * sizeof *coef);
        }
    }
    candidate_project(add, theta_add);
    candidate_apply(add, theta_add, ctx->stiction_band_radps, &start->effects);
    free_work(w);
    free(w);
    return status;
}
