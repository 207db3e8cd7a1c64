#include "estimator.h"

#include "lookahead.h"
#include "rmath.h"

/* One classical RK4 step of dt of the vortex states' equations,
 * x1' = c x2, x2' = -c x1 + q(t), from in = (x1, x2, q at the step's
 * start, middle and end) to out = (x1, x2). */
static void rk4_vortex(real_t c, real_t dt, const real_t in[VORTEX_INPUTS], real_t out[2])
{
    const real_t half = REAL_C(0.5) * dt;
    const real_t x1 = in[0], x2 = in[1];
    const real_t k1_1 = c * x2;
    const real_t k1_2 = -c * x1 + in[2];
    const real_t k2_1 = c * (x2 + half * k1_2);
    const real_t k2_2 = -c * (x1 + half * k1_1) + in[3];
    const real_t k3_1 = c * (x2 + half * k2_2);
    const real_t k3_2 = -c * (x1 + half * k2_1) + in[3];
    const real_t k4_1 = c * (x2 + dt * k3_2);
    const real_t k4_2 = -c * (x1 + dt * k3_1) + in[4];
    const real_t sixth = dt / REAL_C(6.0);
    out[0] = x1 + sixth * (k1_1 + REAL_C(2.0) * (k2_1 + k3_1) + k4_1);
    out[1] = x2 + sixth * (k1_2 + REAL_C(2.0) * (k2_2 + k3_2) + k4_2);
}

/* The step is linear in its inputs: its matrix, column by column. */
static void prepare_vortex_map(estimator *e)
{
    for (unsigned j = 0u; j < VORTEX_INPUTS; ++j) {
        real_t in[VORTEX_INPUTS] = {REAL_C(0.0)};
        in[j] = REAL_C(1.0);
        real_t column[2];
        rk4_vortex(e->main.k.c, e->main.k.dt, in, column);
        e->vortex_map[0][j] = column[0];
        e->vortex_map[1][j] = column[1];
    }
}

int estimator_prepare(model_consts *k, const model_params *p, double dt_s)
{
    return model_prepare(k, p, dt_s, MODEL_INTEGRATOR_RK4);
}

void estimator_start_T(estimator *e, const model_params *p, const model_consts *k,
                       float bandwidth_radps)
{
    model_start(&e->main, p, k, MODEL_INTEGRATOR_RK4, REAL_C(0.0));
    /* Double pole at z = exp(-w dt): (z - r)^2 = z^2 - (2 - alpha - beta) z
     * + (1 - alpha) gives alpha = 1 - r^2, beta = (1 - r)^2. exp() from its
     * series: w dt is small and libm is not linked into the firmware. */
    const float dt = (float)k->dt;
    const float x = bandwidth_radps * dt;
    float r = 1.0f;
    float term = 1.0f;
    for (int i = 1; i <= 12; ++i) {
        term *= -x / (float)i;
        r += term;
    }
    e->alpha = 1.0f - r * r;
    e->beta = (1.0f - r) * (1.0f - r);
    e->dt = dt;
    e->beta_per_dt = e->beta / e->dt;
    e->primed = false;
    e->held_seen = false;
    prepare_vortex_map(e);
}

int estimator_init(estimator *e, const model_params *p, double dt_s, float bandwidth_radps)
{
    model_consts k;
    const int err = estimator_prepare(&k, p, dt_s);
    if (err == MODEL_OK) {
        estimator_start_T(e, p, &k, bandwidth_radps);
    }
    return err;
}

/* model_derivative()'s roll row, eq. (43), in its order (the same bits),
 * without the three rows the filter does not use. */
static real_t roll_acceleration(const model_state *s, real_t phi, real_t phidot, real_t cl,
                                real_t u_Nm)
{
    const model_consts *k = &s->k;
    const real_t torque =
        k->has_effect_torque ? u_Nm + model_effect_torque(&s->params->effects, phi, phidot) : u_Nm;
    return k->Q * cl - k->b * phidot + torque * k->inv_I_w;
}

/* x1, x2 over one tick with the rate going linearly from rate0 to rate1;
 * the delayed reduced rate comes from the history as model_step reads it.
 * The equations are linear and need no aerodynamic evaluation: their RK4
 * step is the matrix prepared at init. */
static void advance_vortex_states(estimator *e, float rate0, float rate1)
{
    model_state *s = &e->main;
    const uint32_t n = s->k.delay_steps;
    const model_delay_line *h = &s->history;
    const real_t l_ref = s->k.l_ref;
    const real_t in[VORTEX_INPUTS] = {
        s->x.x1,
        s->x.x2,
        l_ref * rate0 + delay_line_at(h, n),
        l_ref * (REAL_C(0.5) * (rate0 + rate1)) + model_delayed_rate_midpoint(s, n),
        l_ref * rate1 + delay_line_at(h, n - 1u),
    };
    real_t out[2];
    for (unsigned i = 0u; i < 2u; ++i) {
        const real_t *m = e->vortex_map[i];
        out[i] = m[0] * in[0] + m[1] * in[1] + m[2] * in[2] + m[3] * in[3] + m[4] * in[4];
    }
    s->x.x1 = out[0];
    s->x.x2 = out[1];
}

void estimator_release_T(estimator *e, float phi0_rad, float phi_now_rad, float u_Nm)
{
    model_state *s = &e->main;
    /* The estimate is of the true angle: the encoder reads it plus the
     * set's offset (model/measurement.h). */
    phi0_rad -= s->params->effects.encoder_offset_rad;
    phi_now_rad -= s->params->effects.encoder_offset_rad;
    /* C_l at rest: the evaluation at the held estimate, if the wing was
     * held a moment ago (within the rest band of phi0, at rate zero). */
    real_t cl_rest = e->held_cl;
    if (!e->held_seen || s->step - e->held_step > ESTIMATOR_MAX_RELEASE_AGE) {
        model_eval at_rest;
        model_evaluate_prepared(s->params, &s->k.aero, phi0_rad, REAL_C(0.0), REAL_C(0.0),
                                &at_rest);
        cl_rest = at_rest.cl;
    }
    const float a0 = roll_acceleration(s, phi0_rad, REAL_C(0.0), cl_rest, u_Nm);
    const float moved = phi_now_rad - phi0_rad;
    if (!(a0 * moved > 0.0f)) {
        return; /* the model disagrees with the wing: the filter knows better */
    }
    const float tau = rm_sqrt(2.0f * moved / a0);
    if (!(tau <= (float)ESTIMATOR_MAX_RELEASE_AGE * e->dt)) {
        return; /* not the start of a release from rest */
    }
    /* Constant acceleration over the few ticks the detector takes (on the
     * model's own releases the rate comes out within about 2 % of the
     * model's: tests/test_fw_predictor.c); the vortex states from rest
     * driven by p = l_ref a0 t, the delayed rate still zero. */
    const float rate = a0 * tau;
    const float p_now = s->k.l_ref * rate;
    s->x.phi = phi_now_rad;
    s->x.phidot = rate;
    s->x.x2 = 0.5f * p_now * tau;
    s->x.x1 = s->k.c * p_now * tau * tau * (1.0f / 6.0f);
    model_evaluate_prepared(s->params, &s->k.aero, s->x.phi, s->x.phidot, s->x.x1, &s->out);
}

void estimator_update_T(estimator *e, bool have_measurement, float phi_meas_rad, float u_Nm,
                        bool free)
{
    model_state *s = &e->main;
    phi_meas_rad -= s->params->effects.encoder_offset_rad;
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
        accel = roll_acceleration(s, s->x.phi, s->x.phidot, s->out.cl, u_Nm);
    }
    const float dt = e->dt;
    const float rate0 = s->x.phidot;
    float phi = s->x.phi + dt * rate0 + 0.5f * dt * dt * accel;
    float rate = rate0 + dt * accel;
    if (have_measurement) {
        const float residual = phi_meas_rad - phi;
        phi += e->alpha * residual;
        rate += e->beta_per_dt * residual;
    }
    advance_vortex_states(e, rate0, rate);
    s->x.phi = phi;
    s->x.phidot = rate;
    delay_line_push(&s->history, s->params->rig.l_ref_s * rate);
    s->step++;
    model_evaluate_prepared(s->params, &s->k.aero, s->x.phi, s->x.phidot, s->x.x1, &s->out);
    if (!free) {
        e->held_cl = s->out.cl;
        e->held_step = s->step;
        e->held_seen = true;
    }
}
