#include "shadow.h"

#include "rmath.h"

void shadow_init(shadow *s)
{
    s->active = false;
    s->fresh = false;
    s->fault = false;
}

void shadow_stop(shadow *s)
{
    s->active = false;
    s->fresh = false;
}

/* Time since the release, in control steps. */
static float release_age_steps(const model_state *s, float moved, float u_Nm, uint32_t fallback)
{
    model_x dx;
    model_derivative(s, &s->x, REAL_C(0.0), u_Nm, &s->out, &dx);
    const float a0 = dx.phidot;
    if (moved == 0.0f) {
        return 0.0f;
    }
    if (!(a0 * moved > 0.0f)) {
        return (float)fallback;
    }
    return rm_sqrt(2.0f * moved / a0) / s->k.dt;
}

int shadow_start(shadow *s, const model_params *p, double dt_s, float phi0, float phi_now,
                 uint32_t fallback_ticks, float u_Nm)
{
    s->params = *p;
    model_state *m = &s->model;
    phi0 -= p->effects.encoder_offset_rad;
    phi_now -= p->effects.encoder_offset_rad;
    int err = model_init(m, &s->params, dt_s, MODEL_INTEGRATOR_RK4, phi0);
    if (err == MODEL_OK) {
        err = model_measurement_init(&s->meas, &s->params.effects, dt_s, phi0);
    }
    if (err != MODEL_OK) {
        s->active = false;
        return err;
    }
    /* phi_now is what the encoder saw tau ago. */
    float age = release_age_steps(m, phi_now - phi0, u_Nm, fallback_ticks) +
                (float)((double)p->effects.measurement_delay_s / dt_s);
    if (!(age <= (float)SHADOW_MAX_CATCH_UP)) {
        age = (float)SHADOW_MAX_CATCH_UP;
    }
    const uint32_t steps = (uint32_t)age;
    const float fraction = (age - (float)steps) * m->k.dt;
    if (fraction > 0.0f) {
        model_x dx;
        model_derivative(m, &m->x, REAL_C(0.0), u_Nm, &m->out, &dx);
        m->x.phi += 0.5f * dx.phidot * fraction * fraction;
        m->x.phidot = dx.phidot * fraction;
        model_evaluate_prepared(&s->params, &m->k.aero, m->x.phi, m->x.phidot, m->x.x1, &m->out);
    }
    for (uint32_t i = 0u; i < steps; ++i) {
        model_step(m, u_Nm);
        model_measurement_push(&s->meas, m->x.phi);
    }
    s->active = true;
    s->fresh = true;
    s->fault = false;
    return MODEL_OK;
}

int shadow_skip(shadow *s, uint32_t ticks)
{
    if (ticks > SHADOW_MAX_CATCH_UP) {
        return SHADOW_ETOO_LONG;
    }
    /* Never fresh here: a start is followed by its own tick's update. */
    for (uint32_t i = 0u; s->active && i < ticks; ++i) {
        model_step(&s->model, REAL_C(0.0));
        model_measurement_push(&s->meas, s->model.x.phi);
    }
    return 0;
}

void shadow_update(shadow *s, bool have_measurement, float phi_meas, float u_prev_Nm,
                   tlm_record *out)
{
    out->phi_pred = 0.0f;
    out->xvb_r = 0.0f;
    out->xvb_l = 0.0f;
    out->cl = 0.0f;
    out->innovation = 0.0f;
    if (!s->active) {
        return;
    }
    if (s->fresh) {
        s->fresh = false;
    } else {
        model_step(&s->model, u_prev_Nm);
        model_measurement_push(&s->meas, s->model.x.phi);
    }
    const model_eval *ev = &s->model.out;
    if ((ev->flags & MODEL_FLAG_NONFINITE) != 0u || !rm_isfinite(s->model.x.phi)) {
        s->active = false;
        s->fault = true;
        return;
    }
    out->phi_pred = model_measurement_now(&s->meas);
    out->xvb_r = ev->xvb_r;
    out->xvb_l = ev->xvb_l;
    out->cl = ev->cl;
    if (have_measurement) {
        out->innovation = phi_meas - out->phi_pred;
    }
}
