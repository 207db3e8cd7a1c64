/* State equations (43) and the two integrators. */
#include <math.h>

#include "model.h"
#include "rmath.h"

/* A row of kind TORQUE is non-zero (effects.def); a shape alone is none.
 * Straight-line code: model_prepare runs it at every shadow release. */
#define IS_TORQUE_TORQUE 1
#define IS_TORQUE_SHAPE(row) 0
#define IS_TORQUE_MEASUREMENT 0

static bool has_effect_torque(const model_effects *fx)
{
    return false
#define MODEL_EFFECT(field, unit, kind, sign, q) || (IS_TORQUE_##kind && fx->field != REAL_C(0.0))
#include "effects.def"
#undef MODEL_EFFECT
        ;
}

int model_prepare(model_consts *k, const model_params *p, double dt_s, model_integrator integrator)
{
    const int err = model_params_validate(p, dt_s);
    if (err != MODEL_OK) {
        return err;
    }
    if (integrator != MODEL_INTEGRATOR_EULER && integrator != MODEL_INTEGRATOR_RK4) {
        return MODEL_EINTEGRATOR;
    }
    const model_rig *r = &p->rig;
    const real_t sigma = r->sigma0_rad - r->dalpha_rad;
    const real_t dynamic_pressure = REAL_C(0.5) * r->rho_kgpm3 * r->u_inf_mps * r->u_inf_mps;
    k->dt = (real_t)dt_s;
    k->c = (real_t)(3.14159265358979323846 / p->T_s);
    k->Q = dynamic_pressure * r->s_w_m2 * r->b_w_m / r->I_w_kgm2;
    k->b = r->f_c_kgm2ps / r->I_w_kgm2;
    k->inv_I_w = REAL_C(1.0) / r->I_w_kgm2;
    k->tan_sigma = rm_sin(sigma) / rm_cos(sigma);
    k->delay_steps = (uint32_t)floor(p->T_s / dt_s + 0.5);
    model_aero_prepare(p, k->tan_sigma, &k->aero);
    const model_effects *fx = &p->effects;
    k->l_ref = r->l_ref_s;
    k->has_effect_torque = has_effect_torque(fx);
    k->plain_euler = integrator == MODEL_INTEGRATOR_EULER && !k->has_effect_torque;
    k->sticks = fx->breakaway_Nm > REAL_C(0.0);
    return MODEL_OK;
}

void model_start(model_state *s, const model_params *p, const model_consts *k,
                   model_integrator integrator, real_t phi0)
{
    s->params = p;
    s->integrator = integrator;
    s->k = *k;
    s->stuck = s->k.sticks; /* at rest: the first step decides */
    s->x.x1 = REAL_C(0.0);
    s->x.x2 = REAL_C(0.0);
    s->x.phi = phi0;
    s->x.phidot = REAL_C(0.0);
    s->step = 0u;
    delay_line_reset(&s->history, REAL_C(0.0));
    model_evaluate_prepared(p, &s->k.aero, phi0, REAL_C(0.0), REAL_C(0.0), &s->out);
}

int model_init(model_state *s, const model_params *p, double dt_s, model_integrator integrator,
               real_t phi0)
{
    model_consts k;
    const int err = model_prepare(&k, p, dt_s, integrator);
    if (err != MODEL_OK) {
        return err;
    }
    if (!rm_isfinite(phi0)) {
        return MODEL_ENONFINITE;
    }
    model_start(s, p, &k, integrator, phi0);
    return MODEL_OK;
}

/* The state equations (43) with the total torque about the roll axis. */
static inline void derivative(const model_consts *k, const model_x *x, real_t p_delayed,
                              real_t torque_Nm, real_t cl, model_x *dx)
{
    dx->x1 = k->c * x->x2;
    dx->x2 = -k->c * x->x1 + k->l_ref * x->phidot + p_delayed;
    dx->phi = x->phidot;
    dx->phidot = k->Q * cl - k->b * x->phidot + torque_Nm * k->inv_I_w;
}

static inline real_t total_torque(const model_state *s, const model_x *x, real_t u_Nm)
{
    return s->k.has_effect_torque
               ? u_Nm + model_effect_torque(&s->params->effects, x->phi, x->phidot)
               : u_Nm;
}

void model_derivative(const model_state *s, const model_x *x, real_t p_delayed, real_t u_Nm,
                      const model_eval *ev, model_x *dx)
{
    derivative(&s->k, x, p_delayed, total_torque(s, x, u_Nm), ev->cl, dx);
}

/* x + h dx */
static model_x advance(const model_x *x, real_t h, const model_x *dx)
{
    const model_x y = {x->x1 + h * dx->x1, x->x2 + h * dx->x2, x->phi + h * dx->phi,
                       x->phidot + h * dx->phidot};
    return y;
}

static void evaluate_at(const model_state *s, const model_x *x, model_eval *ev)
{
    model_evaluate_prepared(s->params, &s->k.aero, x->phi, x->phidot, x->x1, ev);
}

static inline void step_euler(model_state *s, real_t torque_Nm)
{
    const real_t p_delayed = delay_line_at(&s->history, s->k.delay_steps);
    model_x dx;
    derivative(&s->k, &s->x, p_delayed, torque_Nm, s->out.cl, &dx);
    s->x = advance(&s->x, s->k.dt, &dx);
}

/* Out of line: the call of the effects would give every plain Euler step
 * a frame. */
__attribute__((noinline)) static void step_euler_with_effects(model_state *s, real_t u_Nm)
{
    step_euler(s, total_torque(s, &s->x, u_Nm));
}

/*
 * The rate has a kink at the release (zero before it, Q C_l l_ref slope
 * after), so a stencil that straddles the release would make an O(dt)
 * error there and cut RK4 to second order: before the release the value is
 * the rest value, zero; on the first interval after it a one-sided
 * quadratic through the samples at and after the release; further on the
 * centred four-point cubic. Each keeps the interpolation error at O(dt^3)
 * or better.
 */
real_t model_delayed_rate_midpoint(const model_state *s, uint32_t age)
{
    const model_delay_line *h = &s->history;
    if (s->step < age) {
        return REAL_C(0.0);
    }
    if (s->step == age) {
        return (REAL_C(3.0) * delay_line_at(h, age) + REAL_C(6.0) * delay_line_at(h, age - 1u) -
                delay_line_at(h, age - 2u)) * REAL_C(0.125);
    }
    return (REAL_C(9.0) * (delay_line_at(h, age) + delay_line_at(h, age - 1u)) -
            delay_line_at(h, age + 1u) - delay_line_at(h, age - 2u)) * REAL_C(0.0625);
}

void model_rk4_advance(const model_state *s, const model_x *x, const model_eval *ev, real_t h,
                       const model_delayed_rates *p, real_t u_Nm, model_x *out)
{
    const real_t half = REAL_C(0.5) * h;
    model_x k1, k2, k3, k4;
    model_eval stage;

    derivative(&s->k, x, p->start, total_torque(s, x, u_Nm), ev->cl, &k1);
    model_x y = advance(x, half, &k1);
    evaluate_at(s, &y, &stage);
    derivative(&s->k, &y, p->half, total_torque(s, &y, u_Nm), stage.cl, &k2);
    y = advance(x, half, &k2);
    evaluate_at(s, &y, &stage);
    derivative(&s->k, &y, p->half, total_torque(s, &y, u_Nm), stage.cl, &k3);
    y = advance(x, h, &k3);
    evaluate_at(s, &y, &stage);
    derivative(&s->k, &y, p->end, total_torque(s, &y, u_Nm), stage.cl, &k4);

    const real_t sixth = h / REAL_C(6.0);
    out->x1 = x->x1 + sixth * (k1.x1 + REAL_C(2.0) * (k2.x1 + k3.x1) + k4.x1);
    out->x2 = x->x2 + sixth * (k1.x2 + REAL_C(2.0) * (k2.x2 + k3.x2) + k4.x2);
    out->phi = x->phi + sixth * (k1.phi + REAL_C(2.0) * (k2.phi + k3.phi) + k4.phi);
    out->phidot = x->phidot + sixth * (k1.phidot + REAL_C(2.0) * (k2.phidot + k3.phidot) + k4.phidot);
}

/* Not inlined: its frame would otherwise be paid by every Euler step. */
__attribute__((noinline)) static void step_rk4(model_state *s, real_t u_Nm)
{
    const uint32_t n = s->k.delay_steps;
    const model_delayed_rates p = {delay_line_at(&s->history, n),
                                   model_delayed_rate_midpoint(s, n),
                                   delay_line_at(&s->history, n - 1u)};
    model_rk4_advance(s, &s->x, &s->out, s->k.dt, &p, u_Nm, &s->x);
}

/*
 * Stick-slip: a wing at rest at phi, C_l = cl there, is held while the
 * torques other than its friction, u + I_w Q C_l + the effects at rest,
 * stay within the breakaway torque (compared as the step's accelerations).
 */
bool model_stick_holds(const model_state *s, real_t phi, real_t cl, real_t u_Nm)
{
    const model_x at_rest = {REAL_C(0.0), REAL_C(0.0), phi, REAL_C(0.0)};
    const real_t accel = s->k.Q * cl + total_torque(s, &at_rest, u_Nm) * s->k.inv_I_w;
    const real_t limit = s->params->effects.breakaway_Nm * s->k.inv_I_w;
    return accel <= limit && accel >= -limit;
}

/*
 * A step of either integrator with stick-slip. Stuck and held: the step
 * runs for x1 and x2, and phi and phidot are put back (RK4's inner stages
 * see the rate the unbalanced torque gives within one step: an error in x2
 * of order l_ref a dt^2, 4e-8 per 1 ms step at 0.4 N m). Moving, with a
 * rate that passes through zero within the step and the wing held at its
 * new angle: it sticks there.
 */
bool model_stick_settle(model_state *s, const model_x *before, bool stays, real_t u_Nm)
{
    if (stays) {
        s->x.phi = before->phi;
        s->x.phidot = REAL_C(0.0);
        return true;
    }
    s->stuck = false;
    const real_t rate = s->x.phidot;
    const bool through_zero = (before->phidot > REAL_C(0.0) && rate <= REAL_C(0.0)) ||
                              (before->phidot < REAL_C(0.0) && rate >= REAL_C(0.0));
    if (!through_zero) {
        return false;
    }
    model_eval at_rest;
    model_evaluate_prepared(s->params, &s->k.aero, s->x.phi, REAL_C(0.0), s->x.x1, &at_rest);
    if (!model_stick_holds(s, s->x.phi, at_rest.cl, u_Nm)) {
        return false;
    }
    s->stuck = true;
    s->x.phidot = REAL_C(0.0);
    return true;
}

__attribute__((noinline)) static void step_stick_slip(model_state *s, real_t u_Nm)
{
    const model_x before = s->x;
    const bool stays = s->stuck && model_stick_holds(s, before.phi, s->out.cl, u_Nm);
    if (s->integrator == MODEL_INTEGRATOR_RK4) {
        step_rk4(s, u_Nm);
    } else {
        step_euler_with_effects(s, u_Nm);
    }
    (void)model_stick_settle(s, &before, stays, u_Nm);
}

void model_step(model_state *s, real_t u_Nm)
{
    if (s->k.plain_euler) {
        step_euler(s, u_Nm);
    } else if (s->k.sticks) {
        step_stick_slip(s, u_Nm);
    } else if (s->integrator == MODEL_INTEGRATOR_RK4) {
        step_rk4(s, u_Nm);
    } else {
        step_euler_with_effects(s, u_Nm);
    }
    delay_line_push(&s->history, s->k.l_ref * s->x.phidot);
    s->step++;
    evaluate_at(s, &s->x, &s->out);
}
