#include "predictor.h"

#include "lookahead.h"

void predictor_init(predictor *pr, uint32_t horizon_steps, uint32_t stride)
{
    pr->stride = stride;
    predictor_flush_T(pr, horizon_steps);
}

void predictor_flush_T(predictor *pr, uint32_t horizon_steps)
{
    pr->horizon_steps = horizon_steps;
    pr->ring_head = 0u;
    pr->ring_count = 0u;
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

void predictor_update_T(predictor *pr, const model_state *est, uint32_t tick, bool have_measurement,
                        float phi_meas, float u_next_Nm, prediction *out)
{
    out->lookahead = 0.0f;
    out->lookahead_err = 0.0f;
    out->lookahead_matured = false;

    mature_lookahead(pr, tick, have_measurement, phi_meas, out);

    model_x ahead;
    model_lookahead(est, &est->x, u_next_Nm, pr->horizon_steps, pr->stride, &ahead);
    /* In the encoder's terms, as it is compared: the estimate is of the
     * true angle (estimator.c takes the set's offset off each reading) and
     * lags it by the measurement delay, as the readings do, so H ahead of
     * it is what the encoder reads at t + H, plus the offset
     * (model/measurement.h). */
    out->lookahead = ahead.phi + est->params->effects.encoder_offset_rad;
    if (pr->ring_count < PREDICTOR_RING) {
        pending_prediction *slot = &pr->ring[pr->ring_head];
        slot->due_tick = tick + pr->horizon_steps;
        slot->phi_rad = out->lookahead;
        pr->ring_head = (pr->ring_head + 1u) & (PREDICTOR_RING - 1u);
        pr->ring_count++;
    }
}
