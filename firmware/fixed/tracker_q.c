#include "tracker_q.h"

#include <math.h>

#include "fixed/model_q.h"

int tracker_q_gains_make(double dt_s, double bandwidth_radps, tracker_q_gains *g)
{
    const double w_dt = bandwidth_radps * dt_s;
    if (!(w_dt > 0.0 && w_dt < 2.0)) {
        return MODEL_Q_ERANGE;
    }
    const double r = exp(-w_dt);
    const bool ok = model_q_from_double(1.0 - r * r, 31, &g->alpha_q31) &&
                    model_q_scale_make((1.0 - r) * (1.0 - r) / dt_s, MODEL_Q_ANGLE_FRAC,
                                       MODEL_Q_RATE_FRAC, &g->beta_per_dt) &&
                    model_q_scale_make(dt_s, MODEL_Q_RATE_FRAC, MODEL_Q_ANGLE_FRAC, &g->dt);
    return ok ? 0 : MODEL_Q_ERANGE;
}

void tracker_q_init_T(tracker_q *t, const tracker_q_gains *g)
{
    t->g = *g;
    t->phi_q28 = 0;
    t->rate_q24 = 0;
    t->primed = false;
}

void tracker_q_update_T(tracker_q *t, bool accepted, q31_t phi_meas_q28)
{
    if (!t->primed) {
        if (accepted) {
            t->phi_q28 = phi_meas_q28;
            t->rate_q24 = 0;
            t->primed = true;
        }
        return;
    }
    const q31_t predicted = q_sat((q63_t)t->phi_q28 + q_scale_apply64(t->rate_q24, t->g.dt));
    if (!accepted) {
        t->phi_q28 = predicted;
        return;
    }
    t->phi_q28 = predicted;
    tracker_q_correct_I(&t->g, phi_meas_q28, &t->phi_q28, &t->rate_q24);
}

void tracker_q_correct_I(const tracker_q_gains *g, q31_t phi_meas_q28, q31_t *phi_q28,
                         q31_t *rate_q24)
{
    const q31_t residual = q_sat((q63_t)phi_meas_q28 - *phi_q28);
    *phi_q28 = q_sat((q63_t)*phi_q28 + q_mul(g->alpha_q31, residual, 31u));
    *rate_q24 = q_sat((q63_t)*rate_q24 + q_scale_apply64(residual, g->beta_per_dt));
}
