#include "estimator.h"

#include "lookahead.h"

int estimator_init(estimator *e, const model_params *p, double dt_s, float bandwidth_radps)
{
    const int err = model_init(&e->main, p, dt_s, MODEL_INTEGRATOR_RK4, REAL_C(0.0));
    if (err != MODEL_OK) {
        return err;
    }
    /* Double pole at z = exp(-w dt): (z - r)^2 = z^2 - (2 - alpha - beta) z
     * + (1 - alpha) gives alpha = 1 - r^2, beta = (1 - r)^2. exp() from its
     * series: w dt is small and libm is not linked into the firmware. */
    const float x = bandwidth_radps * (float)dt_s;
    float r = 1.0f;
    float term = 1.0f;
    for (int k = 1; k <= 12; ++k) {
        term *= -x / (float)k;
        r += term;
    }
    e->alpha = 1.0f - r * r;
    e->beta = (1.0f - r) * (1.0f - r);
    e->dt = (float)dt_s;
    e->primed = false;
    return MODEL_OK;
}

/* x1, x2 over one tick with the rate going linearly from rate0 to rate1;
 * the delayed reduced rate comes from the history as model_step reads it. */
static void advance_vortex_states(estimator *e, float rate0, float rate1)
{
    model_state *s = &e->main;
    const uint32_t n = s->k.delay_steps;
    const model_delay_line *h = &s->history;
    const real_t p_start = delay_line_at(h, n);
    const real_t p_end = delay_line_at(h, n - 1u);
    const real_t p_half = model_delayed_rate_midpoint(s, n);
    const real_t rate_half = REAL_C(0.5) * (rate0 + rate1);
    const real_t dt = s->k.dt;
    const real_t half = REAL_C(0.5) * dt;
    model_x k1, k2, k3, k4;

    model_x y = s->x;
    y.phidot = rate0;
    model_derivative(s, &y, p_start, REAL_C(0.0), &s->out, &k1);
    y.x1 = s->x.x1 + half * k1.x1;
    y.x2 = s->x.x2 + half * k1.x2;
    y.phidot = rate_half;
    model_derivative(s, &y, p_half, REAL_C(0.0), &s->out, &k2);
    y.x1 = s->x.x1 + half * k2.x1;
    y.x2 = s->x.x2 + half * k2.x2;
    model_derivative(s, &y, p_half, REAL_C(0.0), &s->out, &k3);
    y.x1 = s->x.x1 + dt * k3.x1;
    y.x2 = s->x.x2 + dt * k3.x2;
    y.phidot = rate1;
    model_derivative(s, &y, p_end, REAL_C(0.0), &s->out, &k4);

    const real_t sixth = dt / REAL_C(6.0);
    s->x.x1 += sixth * (k1.x1 + REAL_C(2.0) * (k2.x1 + k3.x1) + k4.x1);
    s->x.x2 += sixth * (k1.x2 + REAL_C(2.0) * (k2.x2 + k3.x2) + k4.x2);
}

void estimator_adopt_I(estimator *e, const model_x *x)
{
    model_state *s = &e->main;
    s->x = *x;
    model_evaluate_prepared(s->params, &s->k.aero, s->x.phi, s->x.phidot, s->x.x1, &s->out);
}

void estimator_update_I(estimator *e, bool have_measurement, float phi_meas_rad, float u_Nm,
                        bool free)
{
    model_state *s = &e->main;
    if (!e->primed) {
        if (!have_measurement) {
            return;
        }
        e->primed = true;
        s->x.phi = phi_meas_rad;
        s->x.phidot = 0.0f;
        model_evaluate_prepared(s->params, &s->k.aero, s->x.phi, s->x.phidot, s->x.x1, &s->out);
        return;
    }
    /* Predict with the model's acceleration at the estimate (constant over
     * the tick), then correct with the encoder. */
    float accel = 0.0f;
    if (free) {
        model_x dx;
        model_derivative(s, &s->x, delay_line_at(&s->history, s->k.delay_steps), u_Nm, &s->out,
                         &dx);
        accel = dx.phidot;
    }
    const float dt = e->dt;
    const float rate0 = s->x.phidot;
    float phi = s->x.phi + dt * rate0 + 0.5f * dt * dt * accel;
    float rate = rate0 + dt * accel;
    if (have_measurement) {
        const float residual = phi_meas_rad - phi;
        phi += e->alpha * residual;
        rate += e->beta / dt * residual;
    }
    advance_vortex_states(e, rate0, rate);
    s->x.phi = phi;
    s->x.phidot = rate;
    delay_line_push(&s->history, s->params->rig.l_ref_s * rate);
    s->step++;
    model_evaluate_prepared(s->params, &s->k.aero, s->x.phi, s->x.phidot, s->x.x1, &s->out);
}
