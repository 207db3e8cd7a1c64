/* Simulation of one release, sampled like the log (sim.h). */
#include "ident/sim.h"

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "measurement.h"

/* The process's tally (ident_sim_steps); the host tools run one thread. */
static ident_sim_tally tally;

ident_sim_tally ident_sim_steps(void)
{
    return tally;
}

int ident_simulate(const model_params *p, double phi0, const double *u, size_t n, double dt,
                   unsigned substeps, double *measured)
{
    /* model_state holds the delay line: too big for the stack. */
    model_state *s = malloc(sizeof *s);
    model_measurement *meas = malloc(sizeof *meas);
    if (s == NULL || meas == NULL) {
        free(s);
        free(meas);
        return IDENT_SIM_ENOMEM;
    }
    const double step = dt / (double)substeps;
    int err = model_init(s, p, step, MODEL_INTEGRATOR_RK4, (real_t)phi0);
    if (err == MODEL_OK) {
        err = model_measurement_init(meas, &p->effects, step, (real_t)phi0);
    }
    if (err == MODEL_OK && n > 0u) {
        measured[0] = (double)model_measurement_now(meas);
    }
    for (size_t i = 1; err == MODEL_OK && i < n; ++i) {
        const real_t torque = u != NULL ? (real_t)u[i - 1u] : REAL_C(0.0);
        real_t y = REAL_C(0.0);
        for (unsigned k = 0; k < substeps; ++k) {
            model_step(s, torque);
            y = model_measurement_push(meas, s->x.phi);
        }
        tally.plain += substeps;
        measured[i] = (double)y;
        if (!isfinite(measured[i]) || fabs(measured[i]) > 100.0) {
            for (size_t j = i; j < n; ++j) {
                measured[j] = NAN;
            }
            err = IDENT_SIM_EDIVERGED;
        }
    }
    free(s);
    free(meas);
    return err;
}

/* Step of the forward difference of C_l in phi, rad (one evaluation more per
 * stage). X_s has a square-root singularity where it crosses the trailing
 * edge (X_s = 2, E = 0 in aero.c), so near a crossing the difference is a
 * secant over this step. In float32 5e-4: its rounding (about 1e-9 / 5e-4 of
 * C_l's scale) and its truncation (h / 2 of the second derivative over the
 * first) both stay near 1e-4..1e-3 of the derivative; in the float64 build
 * 1e-9, where it matches differences of the simulation to 1e-6
 * (tests/test_sens.c). */
#define CL_PHI_STEP ((real_t)(sizeof(real_t) == sizeof(float) ? 5e-4 : 1e-9))

/* A ring of sensitivity rows (n_wrt doubles each), newest at `newest`. */
typedef struct {
    double *row;
    size_t n_wrt;
    uint32_t mask;
    uint32_t newest;
} sens_ring;

static int ring_init(sens_ring *r, size_t n_wrt, uint32_t min_len, const double *fill)
{
    uint32_t len = 4u;
    while (len < min_len) {
        len *= 2u;
    }
    r->row = malloc((size_t)len * (n_wrt > 0u ? n_wrt : 1u) * sizeof *r->row);
    if (r->row == NULL) {
        return IDENT_SIM_ENOMEM;
    }
    r->n_wrt = n_wrt;
    r->mask = len - 1u;
    r->newest = 0u;
    for (uint32_t i = 0; i < len; ++i) {
        for (size_t k = 0; k < n_wrt; ++k) {
            r->row[(size_t)i * n_wrt + k] = fill != NULL ? fill[k] : 0.0;
        }
    }
    return 0;
}

static const double *ring_at(const sens_ring *r, uint32_t age)
{
    return r->row + (size_t)((r->newest - age) & r->mask) * r->n_wrt;
}

static void ring_push(sens_ring *r, const double *value)
{
    r->newest = (r->newest + 1u) & r->mask;
    memcpy(r->row + (size_t)r->newest * r->n_wrt, value, r->n_wrt * sizeof *value);
}

/* Delayed rate sensitivities at the start, middle and end of the step: the
 * weights of model_step's RK4 (model_delayed_rate_midpoint), which are
 * linear in the samples. */
static void delayed_sens(const sens_ring *hist, uint32_t step, uint32_t age, double *start,
                         double *half, double *end)
{
    const double *a = ring_at(hist, age), *b = ring_at(hist, age - 1u);
    const double *older = ring_at(hist, age + 1u), *newer = ring_at(hist, age - 2u);
    for (size_t k = 0; k < hist->n_wrt; ++k) {
        start[k] = a[k];
        end[k] = b[k];
        if (step < age) {
            half[k] = 0.0;
        } else if (step == age) {
            half[k] = (3.0 * a[k] + 6.0 * b[k] - newer[k]) * 0.125;
        } else {
            half[k] = (9.0 * (a[k] + b[k]) - older[k] - newer[k]) * 0.0625;
        }
    }
}

/* Slope of the delayed reduced rate p(t - T) at the start, middle and end of
 * the step, from the delay line (central differences; zero before the
 * release). */
static void delayed_slope(const model_state *s, uint32_t age, double h, double slope[3])
{
    const model_delay_line *d = &s->history;
    const double p_older = (double)delay_line_at(d, age + 1u);
    const double p_at = (double)delay_line_at(d, age);
    const double p_next = (double)delay_line_at(d, age - 1u);
    const double p_newer = (double)delay_line_at(d, age - 2u);
    slope[0] = (p_next - p_older) / (2.0 * h);
    slope[1] = (p_next - p_at) / h;
    slope[2] = (p_newer - p_at) / (2.0 * h);
}

/* d(torque of the effects)/d(phi, phidot) at (phi, phidot). */
static void effect_partials(const model_effects *fx, double phi, double phidot, double *d_phi,
                            double *d_phidot)
{
    *d_phi = 0.0;
    *d_phidot = 0.0;
    const double band = (double)fx->stiction_band_radps;
    if (band > 0.0 && fabs(phidot) < band) {
        *d_phidot -= (double)fx->coulomb_Nm / band;
    }
    *d_phidot -= 2.0 * (double)fx->quad_damping_Nms2 * fabs(phidot);
    if (fx->imbalance_Nm != REAL_C(0.0)) {
        *d_phi -= (double)fx->imbalance_Nm * cos(phi + (double)fx->imbalance_phase_rad);
    }
}

/* The derivative of the effects' torque with respect to the parameter w. */
static double effect_param_partial(const model_effects *fx, ident_sens_kind w, double phi,
                                   double phidot)
{
    switch (w) {
    case IDENT_SENS_COULOMB: {
        const double band = (double)fx->stiction_band_radps;
        const double dir = band > 0.0 && fabs(phidot) < band ? phidot / band
                           : phidot > 0.0                    ? 1.0
                           : phidot < 0.0                    ? -1.0
                                                             : 0.0;
        return -dir;
    }
    case IDENT_SENS_QUADRATIC:
        return -phidot * fabs(phidot);
    case IDENT_SENS_IMBALANCE_SIN:
        return -sin(phi);
    case IDENT_SENS_IMBALANCE_COS:
        return -cos(phi);
    default:
        return 0.0;
    }
}

/* Everything one RK4 stage needs for the sensitivities. */
typedef struct {
    const model_state *s;
    const ident_sens_param *wrt;
    size_t n_wrt;
    size_t ne;
} sens_ctx;

/*
 * The stage derivative of the sensitivities: dts = A ts + B, with A the
 * state Jacobian of eq. (43) at (y, ev) and B the parameter derivatives;
 * sp_delayed the delayed rate's sensitivities and slope its slope in t.
 */
static void stage_sens(const sens_ctx *c, const model_x *y, const model_eval *ev,
                       const double *sp_delayed, double slope, double ts[4][IDENT_SENS_MAX],
                       double dts[4][IDENT_SENS_MAX])
{
    const model_state *s = c->s;
    const model_params *p = s->params;
    const model_consts *k = &s->k;
    const double phi = (double)y->phi, phidot = (double)y->phidot;
    double reg[MODEL_MAX_COEFFS];
    double cl_pd = 0.0, cl_x1 = 0.0;
    model_eval plus;
    model_evaluate_prepared(p, &k->aero, y->phi + CL_PHI_STEP, y->phidot, y->x1, &plus);
    const double cl_phi = ((double)plus.cl - (double)ev->cl) / (double)CL_PHI_STEP;
    if (p->form == MODEL_CL_STATIC) {
        double power = 1.0;
        for (size_t j = 0; j < c->ne; ++j) {
            reg[j] = power;
            power *= phi;
        }
    } else {
        const double xr = (double)ev->xvb_r, xl = (double)ev->xvb_l;
        double pr = 1.0, pl = 1.0; /* xr^(i-1), xl^(i-1) */
        double dcl_dxr = 0.0, dcl_dxl = 0.0;
        reg[0] = 1.0;
        reg[1] = phi;
        for (size_t i = 1; i + 1u < c->ne; ++i) {
            const double e = (double)p->e[i + 1u];
            dcl_dxr -= e * (double)i * pr;
            dcl_dxl += e * (double)i * pl;
            pr *= xr;
            pl *= xl;
            reg[i + 1u] = pl - pr;
        }
        const double inv_tan_alpha = 1.0 / (cos(phi) * (double)k->aero.tan_sigma);
        const double quasi_gain = (double)k->aero.quasi_per_rate * inv_tan_alpha;
        cl_pd = dcl_dxr * (double)ev->xs_r * quasi_gain - dcl_dxl * (double)ev->xs_l * quasi_gain;
        cl_x1 = (dcl_dxr - dcl_dxl) * 1.65 * inv_tan_alpha;
    }
    double tq_phi, tq_pd;
    effect_partials(&p->effects, phi, phidot, &tq_phi, &tq_pd);
    const double Q = (double)k->Q, inv_I = (double)k->inv_I_w, cc = (double)k->c;
    const double a_phi = Q * cl_phi + tq_phi * inv_I;
    const double a_pd = Q * cl_pd - (double)k->b + tq_pd * inv_I;
    const double a_x1 = Q * cl_x1;
    const double l_ref = (double)k->l_ref;
    for (size_t w = 0; w < c->n_wrt; ++w) {
        dts[0][w] = cc * ts[1][w];
        dts[1][w] = -cc * ts[0][w] + l_ref * ts[3][w] + sp_delayed[w];
        dts[2][w] = ts[3][w];
        dts[3][w] = a_phi * ts[2][w] + a_pd * ts[3][w] + a_x1 * ts[0][w];
        const ident_sens_kind kind = c->wrt[w].kind;
        if (kind == IDENT_SENS_E) {
            dts[3][w] += Q * reg[c->wrt[w].index];
        } else if (kind == IDENT_SENS_T) {
            /* c = pi / T, and the delayed rate p(t - T) moves by -p'. */
            const double dc = -cc / p->T_s;
            dts[0][w] += dc * (double)y->x2;
            dts[1][w] += -dc * (double)y->x1 - slope;
        } else {
            dts[3][w] += effect_param_partial(&p->effects, kind, phi, phidot) * inv_I;
        }
    }
}

static model_x advance(const model_x *x, real_t h, const model_x *dx)
{
    const model_x y = {x->x1 + h * dx->x1, x->x2 + h * dx->x2, x->phi + h * dx->phi,
                       x->phidot + h * dx->phidot};
    return y;
}

static void advance_sens(double ts[4][IDENT_SENS_MAX], double h, double d[4][IDENT_SENS_MAX],
                         size_t n_wrt, double out[4][IDENT_SENS_MAX])
{
    for (size_t i = 0; i < 4u; ++i) {
        for (size_t w = 0; w < n_wrt; ++w) {
            out[i][w] = ts[i][w] + h * d[i][w];
        }
    }
}

/*
 * One RK4 step of model_step (model_rk4_advance, the same operations in the
 * same order, so the same bits) with the sensitivities carried along.
 */
static void rk4_sens(const sens_ctx *c, model_state *s, real_t u, const sens_ring *hist,
                     double ts[4][IDENT_SENS_MAX])
{
    const uint32_t n = s->k.delay_steps;
    const model_delayed_rates p = model_step_delayed_rates(s);
    double sp_start[IDENT_SENS_MAX], sp_half[IDENT_SENS_MAX], sp_end[IDENT_SENS_MAX];
    delayed_sens(hist, s->step, n, sp_start, sp_half, sp_end);
    double slope[3];
    delayed_slope(s, n, (double)s->k.dt, slope);

    const real_t h = s->k.dt;
    const real_t half = REAL_C(0.5) * h;
    const model_x x = s->x;
    model_x k1, k2, k3, k4;
    model_eval stage;
    double d1[4][IDENT_SENS_MAX], d2[4][IDENT_SENS_MAX], d3[4][IDENT_SENS_MAX],
        d4[4][IDENT_SENS_MAX], ty[4][IDENT_SENS_MAX];

    model_derivative(s, &x, p.start, u, &s->out, &k1);
    stage_sens(c, &x, &s->out, sp_start, slope[0], ts, d1);
    model_x y = advance(&x, half, &k1);
    advance_sens(ts, (double)half, d1, c->n_wrt, ty);
    model_evaluate_prepared(s->params, &s->k.aero, y.phi, y.phidot, y.x1, &stage);
    model_derivative(s, &y, p.half, u, &stage, &k2);
    stage_sens(c, &y, &stage, sp_half, slope[1], ty, d2);
    y = advance(&x, half, &k2);
    advance_sens(ts, (double)half, d2, c->n_wrt, ty);
    model_evaluate_prepared(s->params, &s->k.aero, y.phi, y.phidot, y.x1, &stage);
    model_derivative(s, &y, p.half, u, &stage, &k3);
    stage_sens(c, &y, &stage, sp_half, slope[1], ty, d3);
    y = advance(&x, h, &k3);
    advance_sens(ts, (double)h, d3, c->n_wrt, ty);
    model_evaluate_prepared(s->params, &s->k.aero, y.phi, y.phidot, y.x1, &stage);
    model_derivative(s, &y, p.end, u, &stage, &k4);
    stage_sens(c, &y, &stage, sp_end, slope[2], ty, d4);

    const real_t sixth = h / REAL_C(6.0);
    s->x.x1 = x.x1 + sixth * (k1.x1 + REAL_C(2.0) * (k2.x1 + k3.x1) + k4.x1);
    s->x.x2 = x.x2 + sixth * (k1.x2 + REAL_C(2.0) * (k2.x2 + k3.x2) + k4.x2);
    s->x.phi = x.phi + sixth * (k1.phi + REAL_C(2.0) * (k2.phi + k3.phi) + k4.phi);
    s->x.phidot = x.phidot + sixth * (k1.phidot + REAL_C(2.0) * (k2.phidot + k3.phidot) + k4.phidot);
    const double hs = (double)h / 6.0;
    for (size_t i = 0; i < 4u; ++i) {
        for (size_t w = 0; w < c->n_wrt; ++w) {
            ts[i][w] += hs * (d1[i][w] + 2.0 * (d2[i][w] + d3[i][w]) + d4[i][w]);
        }
    }
}

/*
 * model_step with the sensitivities: the RK4 step, stick-slip as
 * model/dynamics.c has it (held: phi and its sensitivities stay, the rate
 * and its sensitivities are zero; the instant of sticking or breaking away
 * moves with the parameters, which these sensitivities leave out), then the
 * delay line, the step count and the evaluation.
 */
static void step_sens(const sens_ctx *c, model_state *s, real_t u, const sens_ring *hist,
                      double ts[4][IDENT_SENS_MAX])
{
    const model_x before = s->x;
    double phi_before[IDENT_SENS_MAX];
    memcpy(phi_before, ts[2], sizeof phi_before);
    const bool stays =
        s->k.sticks && s->stuck && model_stick_holds(s, before.phi, s->out.cl, u);
    rk4_sens(c, s, u, hist, ts);
    if (s->k.sticks && model_stick_settle(s, &before, stays, u)) {
        if (stays) {
            memcpy(ts[2], phi_before, sizeof phi_before);
        }
        memset(ts[3], 0, sizeof ts[3]);
    }
    delay_line_push(&s->history, s->k.l_ref * s->x.phidot);
    s->step++;
    model_evaluate_prepared(s->params, &s->k.aero, s->x.phi, s->x.phidot, s->x.x1, &s->out);
}

/* d measured / d wrt now: the delayed, interpolated angle of the encoder. */
static void measured_sens(const sens_ctx *c, const model_measurement *m, const sens_ring *angle,
                          double step, double *out)
{
    const double *newer = ring_at(angle, m->whole);
    const double *older = ring_at(angle, m->whole + 1u);
    const double f = (double)m->fraction;
    const uint32_t mask = MODEL_MEASUREMENT_CAPACITY - 1u;
    const double slope = ((double)m->angle[(m->newest - m->whole - 1u) & mask] -
                          (double)m->angle[(m->newest - m->whole) & mask]) / step;
    for (size_t w = 0; w < c->n_wrt; ++w) {
        out[w] = newer[w] + f * (older[w] - newer[w]);
        if (c->wrt[w].kind == IDENT_SENS_OFFSET) {
            out[w] += 1.0;
        } else if (c->wrt[w].kind == IDENT_SENS_DELAY) {
            out[w] += slope;
        }
    }
}

int ident_simulate_sens(const model_params *p, double phi0, const double *u, size_t n, double dt,
                        unsigned substeps, const ident_sens_param *wrt, size_t n_wrt,
                        double *measured, double *sens)
{
    const size_t ne = p->form == MODEL_CL_STATIC ? p->order + 1u : p->order + 2u;
    if (n_wrt > IDENT_SENS_MAX) {
        return IDENT_SIM_ESENS;
    }
    double start[IDENT_SENS_MAX] = {0};
    for (size_t w = 0; w < n_wrt; ++w) {
        if (wrt[w].kind > IDENT_SENS_RELEASE ||
            (wrt[w].kind == IDENT_SENS_E && wrt[w].index >= ne)) {
            return IDENT_SIM_ESENS;
        }
        /* phi0 = measured at release - offset */
        start[w] = wrt[w].kind == IDENT_SENS_OFFSET    ? -1.0
                   : wrt[w].kind == IDENT_SENS_RELEASE ? 1.0
                                                       : 0.0;
    }
    model_state *s = malloc(sizeof *s);
    model_measurement *meas = malloc(sizeof *meas);
    sens_ring hist = {NULL, 0, 0, 0}, angle = {NULL, 0, 0, 0};
    int err = s == NULL || meas == NULL ? IDENT_SIM_ENOMEM : 0;
    const double step = dt / (double)substeps;
    if (err == 0) {
        err = model_init(s, p, step, MODEL_INTEGRATOR_RK4, (real_t)phi0);
    }
    if (err == MODEL_OK) {
        err = model_measurement_init(meas, &p->effects, step, (real_t)phi0);
    }
    if (err == MODEL_OK) {
        err = ring_init(&hist, n_wrt, s->k.delay_steps + 3u, NULL);
    }
    if (err == MODEL_OK) {
        err = ring_init(&angle, n_wrt, meas->whole + 2u, start);
    }
    const sens_ctx c = {s, wrt, n_wrt, ne};
    double ts[4][IDENT_SENS_MAX] = {{0}};
    memcpy(ts[2], start, sizeof start);
    if (err == MODEL_OK && n > 0u) {
        measured[0] = (double)model_measurement_now(meas);
        measured_sens(&c, meas, &angle, step, sens);
    }
    for (size_t i = 1; err == MODEL_OK && i < n; ++i) {
        const real_t torque = u != NULL ? (real_t)u[i - 1u] : REAL_C(0.0);
        real_t y = REAL_C(0.0);
        for (unsigned k = 0; k < substeps; ++k) {
            step_sens(&c, s, torque, &hist, ts);
            double rate[IDENT_SENS_MAX] = {0.0};
            for (size_t w = 0; w < n_wrt; ++w) {
                rate[w] = (double)s->k.l_ref * ts[3][w];
            }
            ring_push(&hist, rate);
            y = model_measurement_push(meas, s->x.phi);
            ring_push(&angle, ts[2]);
        }
        tally.sens += substeps;
        measured[i] = (double)y;
        measured_sens(&c, meas, &angle, step, sens + i * n_wrt);
        if (!isfinite(measured[i]) || fabs(measured[i]) > 100.0) {
            for (size_t j = i; j < n; ++j) {
                measured[j] = NAN;
                for (size_t w = 0; w < n_wrt; ++w) {
                    sens[j * n_wrt + w] = NAN;
                }
            }
            err = IDENT_SIM_EDIVERGED;
        }
    }
    free(hist.row);
    free(angle.row);
    free(s);
    free(meas);
    return err;
}
