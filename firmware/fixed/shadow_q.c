#include "shadow_q.h"

#include "estimator_q.h"
#include "q_to_f32.h"
#include "rk4_q.h"

void shadow_q_init(shadow_q *s)
{
    s->active = false;
    s->fresh = false;
    s->fault = false;
    s->release_lag = 0u;
}

void shadow_q_stop(shadow_q *s)
{
    s->active = false;
    s->fresh = false;
}

/* Whole steps since the release, at most SHADOW_Q_MAX_CATCH_UP. */
static uint32_t release_age_steps(const model_q_state *m, uint32_t control_hz, q31_t moved_q28,
                                  q31_t u_q24, uint32_t fallback)
{
    if (moved_q28 == 0) {
        return 0u;
    }
    const q31_t dv0 = rk4_q_rate_increment_I(&m->k, m->x.phi_q28, 0, m->out.cl_q29, u_q24);
    uint32_t n_q8;
    uint32_t steps = fallback;
    if (estimator_q_release_age_I(dv0, moved_q28, control_hz, &n_q8)) {
        steps = (n_q8 + (1u << (ESTIMATOR_Q_AGE_FRAC - 1u))) >> ESTIMATOR_Q_AGE_FRAC;
    }
    return steps < SHADOW_Q_MAX_CATCH_UP ? steps : SHADOW_Q_MAX_CATCH_UP;
}

int shadow_q_start(shadow_q *s, const model_q_consts *k, uint32_t control_hz, q31_t phi0_q28,
                   q31_t phi_now_q28, uint32_t fallback_ticks, q31_t u_q24)
{
    model_q_state *m = &s->model;
    const int err = model_q_start(m, k, MODEL_INTEGRATOR_RK4, phi0_q28);
    if (err != MODEL_OK) {
        s->active = false;
        return err;
    }
    const uint32_t steps = release_age_steps(m, control_hz, q_sat((q63_t)phi_now_q28 - phi0_q28),
                                             u_q24, fallback_ticks);
    for (uint32_t i = 0u; i < steps; ++i) {
        model_q_step(m, u_q24);
    }
    s->release_lag = steps;
    s->active = true;
    s->fresh = true;
    s->fault = false;
    return MODEL_OK;
}

int shadow_q_skip(shadow_q *s, uint32_t ticks)
{
    if (ticks > SHADOW_Q_MAX_CATCH_UP) {
        return SHADOW_Q_ETOO_LONG;
    }
    /* Never fresh here: a start is followed by its own tick's update. */
    for (uint32_t i = 0u; s->active && i < ticks; ++i) {
        model_q_step(&s->model, 0);
    }
    return 0;
}

void shadow_q_update(shadow_q *s, bool have_measurement, q31_t phi_meas_q28, q31_t u_prev_q24,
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
        model_q_step(&s->model, u_prev_q24);
    }
    const model_q_eval *ev = &s->model.out;
    if ((ev->flags & MODEL_Q_FLAG_SATURATED) != 0u) {
        s->active = false;
        s->fault = true;
        return;
    }
    const q31_t phi_pred_q28 = s->model.x.phi_q28;
    out->phi_pred = q_to_f32_I(phi_pred_q28, MODEL_Q_ANGLE_FRAC);
    out->xvb_r = q_to_f32_I(ev->xvb_r_q27, MODEL_Q_X_FRAC);
    out->xvb_l = q_to_f32_I(ev->xvb_l_q27, MODEL_Q_X_FRAC);
    out->cl = q_to_f32_I(ev->cl_q29, MODEL_Q_CL_FRAC);
    if (have_measurement) {
        out->innovation = q_to_f32_I(q_sat((q63_t)phi_meas_q28 - phi_pred_q28), MODEL_Q_ANGLE_FRAC);
    }
}
