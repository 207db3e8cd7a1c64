#include "predictor.h"

#include "lookahead.h"
#include "rmath.h"

void predictor_init(predictor *pr, uint32_t horizon_steps, uint32_t stride)
{
    pr->shadow_active = false;
    pr->shadow_fresh = false;
    pr->shadow_fault = false;
    pr->stride = stride;
    predictor_flush_I(pr, horizon_steps);
}

void predictor_flush_I(predictor *pr, uint32_t horizon_steps)
{
    pr->horizon_steps = horizon_steps;
    pr->ring_head = 0u;
    pr->ring_count = 0u;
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

int predictor_start_shadow_I(predictor *pr, const model_params *p, double dt_s, float phi0,
                             float phi_now, uint32_t fallback_ticks, float u_Nm)
{
    model_state *s = &pr->shadow;
    const int err = model_init(s, p, dt_s, MODEL_INTEGRATOR_RK4, phi0);
    if (err != MODEL_OK) {
        pr->shadow_active = false;
        return err;
    }
    float age = release_age_steps(s, phi_now - phi0, u_Nm, fallback_ticks);
    if (!(age <= (float)PREDICTOR_MAX_CATCH_UP)) {
        age = (float)PREDICTOR_MAX_CATCH_UP;
    }
    const uint32_t steps = (uint32_t)age;
    const float fraction = (age - (float)steps) * s->k.dt;
    if (fraction > 0.0f) {
        model_x dx;
        model_derivative(s, &s->x, REAL_C(0.0), u_Nm, &s->out, &dx);
        s->x.phi += 0.5f * dx.phidot * fraction * fraction;
        s->x.phidot = dx.phidot * fraction;
        model_evaluate_prepared(p, &s->k.aero, s->x.phi, s->x.phidot, s->x.x1, &s->out);
    }
    for (uint32_t i = 0u; i < steps; ++i) {
        model_step(s, u_Nm);
    }
    pr->shadow_active = true;
    pr->shadow_fresh = true;
    pr->shadow_fault = false;
    return MODEL_OK;
}

static void update_shadow(predictor *pr, bool have_measurement, float phi_meas, float u_prev_Nm,
                          prediction *out)
{
    if (!pr->shadow_active) {
        return;
    }
    if (pr->shadow_fresh) {
        pr->shadow_fresh = false;
    } else {
        model_step(&pr->shadow, u_prev_Nm);
    }
    const model_eval *ev = &pr->shadow.out;
    if ((ev->flags & MODEL_FLAG_NONFINITE) != 0u || !rm_isfinite(pr->shadow.x.phi)) {
        pr->shadow_active = false;
        pr->shadow_fault = true;
        return;
    }
    out->phi_pred = pr->shadow.x.phi;
    out->xvb_r = ev->xvb_r;
    out->xvb_l = ev->xvb_l;
    out->cl = ev->cl;
    if (have_measurement) {
        out->innovation = phi_meas - pr->shadow.x.phi;
    }
}

static void mature_lookahead(predictor *pr, uint32_t tick, bool have_measurement, float phi_meas,
                             prediction *out)
{
    while (pr->ring_count > 0u) {
        const uint32_t oldest = (pr->ring_head - pr->ring_count) & (PREDICTOR_RING - 1u);
        const pending_prediction *pp = &pr->ring[oldest];
        /* Due now or overdue (ticks only go forward; the difference is read
         * signed so that the tick counter may wrap). */
        if ((int32_t)(tick - pp->due_tick) < 0) {
            return;
        }
        if (pp->due_tick == tick && have_measurement) {
            out->lookahead_err = phi_meas - pp->phi_rad;
            out->lookahead_matured = true;
        }
        pr->ring_count--;
    }
}

void predictor_update_I(predictor *pr, const model_state *est, uint32_t tick, bool have_measurement,
                        float phi_meas, float u_prev_Nm, float u_next_Nm, prediction *out)
{
    out->phi_pred = 0.0f;
    out->xvb_r = 0.0f;
    out->xvb_l = 0.0f;
    out->cl = 0.0f;
    out->innovation = 0.0f;
    out->lookahead = 0.0f;
    out->lookahead_err = 0.0f;
    out->lookahead_matured = false;

    update_shadow(pr, have_measurement, phi_meas, u_prev_Nm, out);
    mature_lookahead(pr, tick, have_measurement, phi_meas, out);

    model_x ahead;
    model_lookahead(est, &est->x, u_next_Nm, pr->horizon_steps, pr->stride, &ahead);
    out->lookahead = ahead.phi;
    if (pr->ring_count < PREDICTOR_RING) {
        pending_prediction *slot = &pr->ring[pr->ring_head];
        slot->due_tick = tick + pr->horizon_steps;
        slot->phi_rad = ahead.phi;
        pr->ring_head = (pr->ring_head + 1u) & (PREDICTOR_RING - 1u);
        pr->ring_count++;
    }
}
