#include "estimator.h"

#include "lookahead.h"
#include "rmath.h"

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
 * the delayed reduced rate comes from the history as model_step reads it.
 * Their equations are linear and need no aerodynamic evaluation: RK4 on
 * the two states alone, the same operations (and so the same bits) as
 * model_derivative()'s x1, x2 rows, without its calls. */
static void advance_vortex_states(estimator *e, float rate0, float rate1)
{
    model_state *s = &e->main;
    const uint32_t n = s->k.delay_steps;
    const model_delay_line *h = &s->history;
    const real_t c = s->k.c;
    const real_t l_ref = s->k.l_ref;
    const real_t r_half = REAL_C(0.5) * (rate0 + rate1);
    const real_t p_start = delay_line_at(h, n);
    const real_t p_half = model_delayed_rate_midpoint(s, n);
    const real_t p_end = delay_line_at(h, n - 1u);
    const real_t dt = s->k.dt;
    const real_t half = REAL_C(0.5) * dt;
    const real_t x1 = s->x.x1;
    const real_t x2 = s->x.x2;

    /* k_stage = (x1', x2') at the stage's state; x2' summed in
     * model_derivative's order. */
    const real_t k1_1 = c * x2;
    const real_t k1_2 = -c * x1 + l_ref * rate0 + p_start;
    const real_t y2_1 = x1 + half * k1_1, y2_2 = x2 + half * k1_2;
    const real_t k2_1 = c * y2_2;
    const real_t k2_2 = -c * y2_1 + l_ref * r_half + p_half;
    const real_t y3_1 = x1 + half * k2_1, y3_2 = x2 + half * k2_2;
    const real_t k3_1 = c * y3_2;
    const real_t k3_2 = -c * y3_1 + l_ref * r_half + p_half;
    const real_t y4_1 = x1 + dt * k3_1, y4_2 = x2 + dt * k3_2;
    const real_t k4_1 = c * y4_2;
    const real_t k4_2 = -c * y4_1 + l_ref * rate1 + p_end;

    const real_t sixth = dt / REAL_C(6.0);
    s->x.x1 = x1 + sixth * (k1_1 + REAL_C(2.0) * (k2_1 + k3_1) + k4_1);
    s->x.x2 = x2 + sixth * (k1_2 + REAL_C(2.0) * (k2_2 + k3_2) + k4_2);
}

void estimator_release_I(estimator *e, float phi0_rad, float phi_now_rad, float u_Nm)
{
    model_state *s = &e->main;
    const model_x rest = {REAL_C(0.0), REAL_C(0.0), phi0_rad, REAL_C(0.0)};
    model_eval at_rest;
    model_evaluate_prepared(s->params, &s->k.aero, phi0_rad, REAL_C(0.0), REAL_C(0.0), &at_rest);
    model_x dx;
    model_derivative(s, &rest, REAL_C(0.0), u_Nm, &at_rest, &dx);
    const float a0 = dx.phidot;
    const float moved = phi_now_rad - phi0_rad;
    if (!(a0 * moved > 0.0f)) {
        return; /* the model disagrees with the wing: the filter knows better */
    }
    const float tau = rm_sqrt(2.0f * moved / a0);
    if (!(tau <= (float)ESTIMATOR_MAX_RELEASE_AGE * e->dt)) {
        return; /* not the start of a release from rest */
    }
    /* Constant acceleration since the release (a0 changes by under 1 %
     * over the few ticks the detector takes); the vortex states from rest
     * driven by p = l_ref a0 t, the delayed rate still zero. */
    const float rate = a0 * tau;
    const float p_now = s->k.l_ref * rate;
    s->x.phi = phi_now_rad;
    s->x.phidot = rate;
    s->x.x2 = 0.5f * p_now * tau;
    s->x.x1 = s->k.c * p_now * tau * tau * (1.0f / 6.0f);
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
