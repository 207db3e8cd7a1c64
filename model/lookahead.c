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

void model_lookahead(const model_state *s, const model_x *x0, real_t u_Nm, uint32_t horizon_steps,
                     uint32_t stride, model_x *x_end)
{
    const real_t h = s->k.dt * (real_t)stride;
    model_x x = *x0;
    model_eval ev;
    /* Age of p(t + tau - T) at the start of each step. */
    uint32_t age = s->k.delay_steps;
    for (uint32_t done = 0u; done < horizon_steps; done += stride) {
        const model_delayed_rates p = {
            model_delayed_rate(s, age),
            (stride % 2u == 0u) ? model_delayed_rate(s, age - stride / 2u)
                                : model_delayed_rate_midpoint(s, age - stride / 2u),
            model_delayed_rate(s, age - stride)};
        model_evaluate_prepared(s->params, &s->k.aero, x.phi, x.phidot, x.x1, &ev);
        model_rk4_advance(s, &x, &ev, h, &p, u_Nm, &x);
        age -= stride;
    }
    *x_end = x;
}
