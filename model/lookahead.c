#include "lookahead.h"

int model_lookahead_check(const model_state *s, uint32_t horizon_steps, uint32_t stride)
{
    if (stride == 0u || horizon_steps % stride != 0u) {
        return MODEL_LOOKAHEAD_ESTRIDE;
    }
    if (horizon_steps == 0u || horizon_steps + 1u > s->k.delay_steps) {
        return MODEL_LOOKAHEAD_EHORIZON;
    }
    return MODEL_LOOKAHEAD_OK;
}

real_t model_delay_midpoint(const model_delay_line *h, uint32_t age)
{
    return (REAL_C(9.0) * (delay_line_at(h, age) + delay_line_at(h, age - 1u)) -
            delay_line_at(h, age + 1u) - delay_line_at(h, age - 2u)) *
           REAL_C(0.0625);
}

static model_x advance(const model_x *x, real_t h, const model_x *dx)
{
    const model_x y = {x->x1 + h * dx->x1, x->x2 + h * dx->x2, x->phi + h * dx->phi,
                       x->phidot + h * dx->phidot};
    return y;
}

static void derivative_at(const model_state *s, const model_x *x, real_t p_delayed, real_t u_Nm,
                          model_x *dx)
{
    model_eval ev;
    model_evaluate(s->params, s->k.tan_sigma, x->phi, x->phidot, x->x1, &ev);
    model_derivative(s, x, p_delayed, u_Nm, &ev, dx);
}

void model_lookahead(const model_state *s, const model_x *x0, real_t u_Nm, uint32_t horizon_steps,
                     uint32_t stride, model_x *x_end)
{
    const model_delay_line *hist = &s->history;
    const real_t h = s->k.dt * (real_t)stride;
    const real_t half = REAL_C(0.5) * h;
    const real_t sixth = h / REAL_C(6.0);
    model_x x = *x0;
    /* Age of p(t + tau - T) at the start of each step. */
    uint32_t age = s->k.delay_steps;
    for (uint32_t done = 0u; done < horizon_steps; done += stride) {
        const real_t p_start = delay_line_at(hist, age);
        const real_t p_end = delay_line_at(hist, age - stride);
        const real_t p_half = (stride % 2u == 0u) ? delay_line_at(hist, age - stride / 2u)
                                                  : model_delay_midpoint(hist, age - stride / 2u);
        model_x k1, k2, k3, k4;
        derivative_at(s, &x, p_start, u_Nm, &k1);
        model_x y = advance(&x, half, &k1);
        derivative_at(s, &y, p_half, u_Nm, &k2);
        y = advance(&x, half, &k2);
        derivative_at(s, &y, p_half, u_Nm, &k3);
        y = advance(&x, h, &k3);
        derivative_at(s, &y, p_end, u_Nm, &k4);
        x.x1 += sixth * (k1.x1 + REAL_C(2.0) * (k2.x1 + k3.x1) + k4.x1);
        x.x2 += sixth * (k1.x2 + REAL_C(2.0) * (k2.x2 + k3.x2) + k4.x2);
        x.phi += sixth * (k1.phi + REAL_C(2.0) * (k2.phi + k3.phi) + k4.phi);
        x.phidot += sixth * (k1.phidot + REAL_C(2.0) * (k2.phidot + k3.phidot) + k4.phidot);
        age -= stride;
    }
    *x_end = x;
}
