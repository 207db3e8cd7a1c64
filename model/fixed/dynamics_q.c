/*
 * State equations (43) and the two integrators in fixed point, with the
 * semantics of model/dynamics.c: history zero, x1 = x2 = 0 at release,
 * p = l_ref phidot pushed after each step, the delayed rate at age
 * T / dt = n + f (linear between the samples of ages n and n + 1 when f is
 * not 0), and, f = 0, RK4's half-step delayed rate from the four-point cubic.
 *
 * Every derivative is formed directly as an increment dt f(x) in the
 * format of its state (the constants carry dt, model_q_consts), so the
 * stages y = x + k/2 and the final sum need no other scaling.
 */
#include <math.h>

#include "model_q.h"

/* 1/6 and 1/3 in Q32, the RK4 weights. */
#define SIXTH_Q32 Q_LIT(1.0 / 6.0, 32)
#define THIRD_Q32 Q_LIT(1.0 / 3.0, 32)

static void delay_line_reset_q(model_q_delay_line *d)
{
    for (uint32_t i = 0u; i < MODEL_Q_DELAY_CAPACITY; ++i) {
        d->sample_q31[i] = 0;
    }
    d->newest = 0u;
}

static void delay_line_push_q(model_q_delay_line *d, q31_t p_q31)
{
    d->newest = (d->newest + 1u) & (MODEL_Q_DELAY_CAPACITY - 1u);
    d->sample_q31[d->newest] = p_q31;
}

/* The sample pushed `age` pushes ago (age 0 is the newest). */
static q31_t delay_line_at_q(const model_q_delay_line *d, uint32_t age)
{
    return d->sample_q31[(d->newest - age) & (MODEL_Q_DELAY_CAPACITY - 1u)];
}

/* `fraction` (Q0.31, >= 0) of the way from the sample of age `age` to the
 * older one of age + 1; the product fits 64 bits (|difference| < 2^32). */
static q31_t delay_line_between_q(const model_q_delay_line *d, uint32_t age, q31_t fraction)
{
    const q63_t newer = delay_line_at_q(d, age);
    const q63_t older = delay_line_at_q(d, age + 1u);
    return q_sat(newer + q_round_shift((older - newer) * fraction, 31u));
}

/* The delayed rate model_delayed_rate reads: age + f. */
static q31_t delayed_rate_q31(const model_q_state *s, uint32_t age)
{
    const q31_t f = s->k.delay_fraction_q31;
    return f == 0 ? delay_line_at_q(&s->history, age)
                  : delay_line_between_q(&s->history, age, f);
}

int model_q_start(model_q_state *s, const model_q_consts *k, model_integrator integrator,
                  q31_t phi0_q28)
{
    if (integrator != MODEL_INTEGRATOR_EULER && integrator != MODEL_INTEGRATOR_RK4) {
        return MODEL_EINTEGRATOR;
    }
    if (&s->k != k) {
        s->k = *k;
    }
    s->integrator = integrator;
    s->x.x1_q34 = 0;
    s->x.x2_q34 = 0;
    s->x.phi_q28 = phi0_q28;
    s->x.phidot_q24 = 0;
    s->step = 0u;
    model_q_stick_start(s);
    delay_line_reset_q(&s->history);
    model_q_evaluate(&s->k, s->x.phi_q28, 0, 0, &s->out);
    return MODEL_OK;
}

int model_q_init(model_q_state *s, const model_params *p, double dt_s,
                 model_integrator integrator, real_t phi0_rad)
{
    const int err = model_q_consts_make(p, dt_s, &s->k);
    if (err != MODEL_OK) {
        return err;
    }
    if (integrator != MODEL_INTEGRATOR_EULER && integrator != MODEL_INTEGRATOR_RK4) {
        return MODEL_EINTEGRATOR;
    }
    if (!isfinite(phi0_rad)) {
        return MODEL_ENONFINITE;
    }
    const double phi0_q28 = (double)phi0_rad * (double)(1 << MODEL_Q_ANGLE_FRAC);
    if (!(phi0_q28 < (double)INT32_MAX && phi0_q28 > (double)INT32_MIN)) {
        return MODEL_Q_ERANGE;
    }
    return model_q_start(s, &s->k, integrator,
                         (q31_t)(phi0_q28 < 0.0 ? phi0_q28 - 0.5 : phi0_q28 + 0.5));
}

/* dt f(x): the increment of every state over one step at the slope of x. */
static void increment(const model_q_consts *k, const model_q_x *x, q31_t p_delayed_q31,
                      q31_t u_q24, const model_q_eval *ev, model_q_x *dx)
{
    const q31_t torque_q24 =
        k->effect_torque
            ? q_sat((q63_t)u_q24 + model_q_effect_torque(&k->effects, x->phi_q28, x->phidot_q24))
            : u_q24;
    const model_q_row *r = &k->dt_x1;
    dx->x1_q34 = model_q_row_apply1(r, x->x2_q34);
    r = &k->dt_x2;
    dx->x2_q34 = model_q_row_value(r, q_mla64(q_mla64(q_mla64(r->round, x->x1_q34, r->m[0]), x->phidot_q24,
                                              r->m[1]),
                                      p_delayed_q31, r->m[2]));
    r = &k->dt_phi;
    dx->phi_q28 = model_q_row_apply1(r, x->phidot_q24);
    r = &k->dt_phidot;
    dx->phidot_q24 = model_q_row_value(r, q_mla64(q_mla64(q_mla64(r->round, ev->cl_q29, r->m[0]),
                                                  x->phidot_q24, r->m[1]),
                                          torque_q24, r->m[2]));
}

/* x + dx / 2^halvings, rounded and saturated (halvings 0 or 1). */
static q31_t advance1(q31_t x, q31_t dx, unsigned halvings, uint32_t *flags)
{
    const q31_t step = halvings == 0u ? dx : (dx >> 1) + (dx & 1);
    q31_t y;
    if (__builtin_add_overflow(x, step, &y)) {
        *flags |= MODEL_Q_FLAG_SATURATED;
        y = step < 0 ? INT32_MIN : INT32_MAX;
    }
    return y;
}

static model_q_x advance(const model_q_x *x, const model_q_x *dx, unsigned halvings,
                         uint32_t *flags)
{
    const model_q_x y = {advance1(x->x1_q34, dx->x1_q34, halvings, flags),
                         advance1(x->x2_q34, dx->x2_q34, halvings, flags),
                         advance1(x->phi_q28, dx->phi_q28, halvings, flags),
                         advance1(x->phidot_q24, dx->phidot_q24, halvings, flags)};
    return y;
}

static void evaluate_at(const model_q_consts *k, const model_q_x *x, model_q_eval *ev)
{
    model_q_evaluate(k, x->phi_q28, x->phidot_q24, x->x1_q34, ev);
}

/* An RK4 stage's evaluation: its C_l is all the increment reads. */
static void stage_moment_at(const model_q_consts *k, const model_q_x *x, model_q_eval *ev)
{
    ev->cl_q29 = model_q_rolling_moment(k, x->phi_q28, x->phidot_q24, x->x1_q34);
}

static uint32_t step_euler(model_q_state *s, q31_t u_q24)
{
    uint32_t flags = 0u;
    const q31_t p_delayed_q31 = delayed_rate_q31(s, s->k.delay_steps);
    model_q_x dx;
    increment(&s->k, &s->x, p_delayed_q31, u_q24, &s->out, &dx);
    s->x = advance(&s->x, &dx, 0u, &flags);
    return flags;
}

/* x + (k1 + 2 k2 + 2 k3 + k4) / 6: the weights 1/6 and 1/3 at 2^-32, one
 * multiply-accumulate per stage, the rounding in the high word. */
static q31_t rk4_combine(q31_t x, q31_t k1, q31_t k2, q31_t k3, q31_t k4, uint32_t *flags)
{
    q63_t sum = (q63_t)1 << 31;
    sum = q_mla64(sum, k1, SIXTH_Q32);
    sum = q_mla64(sum, k2, THIRD_Q32);
    sum = q_mla64(sum, k3, THIRD_Q32);
    sum = q_mla64(sum, k4, SIXTH_Q32);
    return advance1(x, (q31_t)(sum >> 32), 0u, flags);
}

/*
 * p(t + dt/2 - T), as model/dynamics.c: f = 0, the rest value before the
 * release, the one-sided quadratic on the first interval after it (the
 * rate has a kink there), the centred four-point cubic further on, weights
 * in sixteenths, summed exactly in 64 bits, rounded once; f > 0, linear
 * between the samples either side.
 */
static q31_t delayed_rate_half_step_q31(const model_q_state *s)
{
    const uint32_t n = s->k.delay_steps;
    const model_q_delay_line *h = &s->history;
    const q31_t f = s->k.delay_fraction_q31;
    const q31_t half = (q31_t)1 << 30;
    if (f != 0) {
        return f < half ? delay_line_between_q(h, n - 1u, f + half)
                        : delay_line_between_q(h, n, f - half);
    }
    if (s->step < n) {
        return 0;
    }
    const q63_t p_now = delay_line_at_q(h, n);
    const q63_t p_end = delay_line_at_q(h, n - 1u);
    const q63_t p_after = delay_line_at_q(h, n - 2u);
    const q63_t sixteenths = s->step == n ? 6 * p_now + 12 * p_end - 2 * p_after
                                          : 9 * (p_now + p_end) - delay_line_at_q(h, n + 1u) -
                                                p_after;
    return q_sat(q_round_shift(sixteenths, 4u));
}

model_q_delayed model_q_delayed_rates(const model_q_state *s)
{
    const uint32_t n = s->k.delay_steps;
    const model_q_delayed p = {delayed_rate_q31(s, n), delayed_rate_half_step_q31(s),
                               delayed_rate_q31(s, n - 1u)};
    return p;
}

q31_t model_q_history_at(const model_q_state *s, uint32_t age)
{
    return delay_line_at_q(&s->history, age);
}

static uint32_t step_rk4(model_q_state *s, q31_t u_q24)
{
    const model_q_delayed p = model_q_delayed_rates(s);
    const q31_t p_now = p.start_q31, p_half = p.half_q31, p_end = p.end_q31;
    uint32_t flags = 0u;
    model_q_x k1, k2, k3, k4;
    model_q_eval ev;

    increment(&s->k, &s->x, p_now, u_q24, &s->out, &k1);
    model_q_x y = advance(&s->x, &k1, 1u, &flags);
    stage_moment_at(&s->k, &y, &ev);
    increment(&s->k, &y, p_half, u_q24, &ev, &k2);
    y = advance(&s->x, &k2, 1u, &flags);
    stage_moment_at(&s->k, &y, &ev);
    increment(&s->k, &y, p_half, u_q24, &ev, &k3);
    y = advance(&s->x, &k3, 0u, &flags);
    stage_moment_at(&s->k, &y, &ev);
    increment(&s->k, &y, p_end, u_q24, &ev, &k4);

    model_q_x *x = &s->x;
    x->x1_q34 = rk4_combine(x->x1_q34, k1.x1_q34, k2.x1_q34, k3.x1_q34, k4.x1_q34, &flags);
    x->x2_q34 = rk4_combine(x->x2_q34, k1.x2_q34, k2.x2_q34, k3.x2_q34, k4.x2_q34, &flags);
    x->phi_q28 = rk4_combine(x->phi_q28, k1.phi_q28, k2.phi_q28, k3.phi_q28, k4.phi_q28, &flags);
    x->phidot_q24 = rk4_combine(x->phidot_q24, k1.phidot_q24, k2.phidot_q24, k3.phidot_q24,
                                k4.phidot_q24, &flags);
    return flags;
}

void model_q_step_to(model_q_state *s, const model_q_x *x)
{
    s->x = *x;
    delay_line_push_q(&s->history, model_q_row_apply1(&s->k.lref, s->x.phidot_q24));
    s->step++;
    evaluate_at(&s->k, &s->x, &s->out);
}

void model_q_step(model_q_state *s, q31_t u_q24)
{
    const model_q_x before = s->x;
    const uint32_t flags =
        s->integrator == MODEL_INTEGRATOR_RK4 ? step_rk4(s, u_q24) : step_euler(s, u_q24);
    model_q_stick_slip(s, &before, u_q24);
    model_q_step_to(s, &s->x);
    s->out.flags |= flags;
}
