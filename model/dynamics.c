/* State equations (43) and the two integrators. */
#include <math.h>

#include "model.h"
#include "rmath.h"

int model_init(model_state *s, const model_params *p, double dt_s, model_integrator integrator,
               real_t phi0)
{
    const int err = model_params_validate(p, dt_s);
    if (err != MODEL_OK) {
        return err;
    }
    if (integrator != MODEL_INTEGRATOR_EULER && integrator != MODEL_INTEGRATOR_RK4) {
        return MODEL_EINTEGRATOR;
    }
    if (!rm_isfinite(phi0)) {
        return MODEL_ENONFINITE;
    }
    const model_rig *r = &p->rig;
    const real_t sigma = r->sigma0_rad - r->dalpha_rad;
    const real_t dynamic_pressure = REAL_C(0.5) * r->rho_kgpm3 * r->u_inf_mps * r->u_inf_mps;
    s->params = p;
    s->integrator = integrator;
    s->k.dt = (real_t)dt_s;
    s->k.c = (real_t)(3.14159265358979323846 / p->T_s);
    s->k.Q = dynamic_pressure * r->s_w_m2 * r->b_w_m / r->I_w_kgm2;
    s->k.b = r->f_c_kgm2ps / r->I_w_kgm2;
    s->k.inv_I_w = REAL_C(1.0) / r->I_w_kgm2;
    s->k.tan_sigma = rm_sin(sigma) / rm_cos(sigma);
    s->k.delay_steps = (uint32_t)floor(p->T_s / dt_s + 0.5);
    s->x.x1 = REAL_C(0.0);
    s->x.x2 = REAL_C(0.0);
    s->x.phi = phi0;
    s->x.phidot = REAL_C(0.0);
    s->step = 0u;
    delay_line_reset(&s->history, REAL_C(0.0));
    model_evaluate(p, s->k.tan_sigma, phi0, REAL_C(0.0), REAL_C(0.0), &s->out);
    return MODEL_OK;
}

double model_time(const model_state *s)
{
    return (double)s->step * (double)s->k.dt;
}

void model_derivative(const model_state *s, const model_x *x, real_t p_delayed, real_t u_Nm,
                      const model_eval *ev, model_x *dx)
{
    const model_consts *k = &s->k;
    const real_t torque = u_Nm + model_effect_torque(&s->params->effects, x->phi, x->phidot);
    dx->x1 = k->c * x->x2;
    dx->x2 = -k->c * x->x1 + s->params->rig.l_ref_s * x->phidot + p_delayed;
    dx->phi = x->phidot;
    dx->phidot = k->Q * ev->cl - k->b * x->phidot + torque * k->inv_I_w;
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
    model_evaluate(s->params, s->k.tan_sigma, x->phi, x->phidot, x->x1, ev);
}

static void step_euler(model_state *s, real_t u_Nm)
{
    const real_t p_delayed = delay_line_at(&s->history, s->k.delay_steps);
    model_x dx;
    model_derivative(s, &s->x, p_delayed, u_Nm, &s->out, &dx);
    s->x = advance(&s->x, s->k.dt, &dx);
}

/*
 * The delayed reduced rate at the half step, p(t + dt/2 - T), which falls
 * midway between the samples at ages n and n - 1. The rate has a kink at
 * the release (zero before it, Q C_l l_ref slope after), so a stencil that
 * straddles the release would make an O(dt) error there and cut RK4 to
 * second order: before the release the value is the rest value, zero; on
 * the first interval after it a one-sided quadratic through the samples at
 * and after the release; further on the centred four-point cubic. Each
 * keeps the interpolation error at O(dt^3) or better.
 */
static real_t delayed_rate_half_step(const model_state *s)
{
    const uint32_t n = s->k.delay_steps;
    const model_delay_line *h = &s->history;
    if (s->step < n) {
        return REAL_C(0.0);
    }
    if (s->step == n) {
        return (REAL_C(3.0) * delay_line_at(h, n) + REAL_C(6.0) * delay_line_at(h, n - 1u) -
                delay_line_at(h, n - 2u)) * REAL_C(0.125);
    }
    return (REAL_C(9.0) * (delay_line_at(h, n) + delay_line_at(h, n - 1u)) -
            delay_line_at(h, n + 1u) - delay_line_at(h, n - 2u)) * REAL_C(0.0625);
}

/* Classical RK4; the delayed rate at the stages from the delay line. */
static void step_rk4(model_state *s, real_t u_Nm)
{
    const uint32_t n = s->k.delay_steps;
    const real_t p_now = delay_line_at(&s->history, n);
    const real_t p_end = delay_line_at(&s->history, n - 1u);
    const real_t p_half = delayed_rate_half_step(s);
    const real_t dt = s->k.dt;
    const real_t half = REAL_C(0.5) * dt;
    model_x k1, k2, k3, k4;
    model_eval ev;

    model_derivative(s, &s->x, p_now, u_Nm, &s->out, &k1);
    model_x y = advance(&s->x, half, &k1);
    evaluate_at(s, &y, &ev);
    model_derivative(s, &y, p_half, u_Nm, &ev, &k2);
    y = advance(&s->x, half, &k2);
    evaluate_at(s, &y, &ev);
    model_derivative(s, &y, p_half, u_Nm, &ev, &k3);
    y = advance(&s->x, dt, &k3);
    evaluate_at(s, &y, &ev);
    model_derivative(s, &y, p_end, u_Nm, &ev, &k4);

    const real_t sixth = dt / REAL_C(6.0);
    s->x.x1 += sixth * (k1.x1 + REAL_C(2.0) * (k2.x1 + k3.x1) + k4.x1);
    s->x.x2 += sixth * (k1.x2 + REAL_C(2.0) * (k2.x2 + k3.x2) + k4.x2);
    s->x.phi += sixth * (k1.phi + REAL_C(2.0) * (k2.phi + k3.phi) + k4.phi);
    s->x.phidot += sixth * (k1.phidot + REAL_C(2.0) * (k2.phidot + k3.phidot) + k4.phidot);
}

void model_step(model_state *s, real_t u_Nm)
{
    if (s->integrator == MODEL_INTEGRATOR_RK4) {
        step_rk4(s, u_Nm);
    } else {
        step_euler(s, u_Nm);
    }
    delay_line_push(&s->history, s->params->rig.l_ref_s * s->x.phidot);
    s->step++;
    evaluate_at(s, &s->x, &s->out);
}
