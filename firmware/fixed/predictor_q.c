#include "predictor_q.h"

#include "rk4_q.h"

bool predictor_q_fits(uint32_t horizon_steps, uint32_t stride, uint32_t delay_steps)
{
    if (horizon_steps == 0u) {
        return true;
    }
    return stride != 0u && horizon_steps % stride == 0u &&
           horizon_steps <= PREDICTOR_Q_MAX_HORIZON &&
           horizon_steps / stride <= PREDICTOR_Q_MAX_RK4_STEPS && horizon_steps + 1u <= delay_steps;
}

void lookahead_q_capture_T(const model_q_state *est, q31_t u_q24, uint32_t horizon_steps,
                           uint32_t stride, lookahead_q_input *in)
{
    in->x = est->x;
    in->cl_q29 = est->out.cl_q29;
    in->u_q24 = u_q24;
    in->step = est->step;
    in->horizon_steps = horizon_steps;
    in->stride = stride;
    if (horizon_steps == 0u) {
        return;
    }
    const uint32_t oldest = est->k.delay_steps + 1u;
    for (uint32_t d = 0u; d < horizon_steps + 3u; ++d) {
        in->p_q31[d] = model_q_history_at(est, oldest - d);
    }
}

/* p at `age` in the window (p_q31[d] is age delay_steps + 1 - d). */
static q31_t window_at(const lookahead_q_input *in, uint32_t n, uint32_t age)
{
    return in->p_q31[n + 1u - age];
}

/* `fraction` (Q0.31) of the way from age to age + 1, as the model's
 * delay line reads T between samples. */
static q31_t window_between(const lookahead_q_input *in, uint32_t n, uint32_t age, q31_t fraction)
{
    const q63_t newer = window_at(in, n, age);
    const q63_t older = window_at(in, n, age + 1u);
    return q_sat(newer + q_round_shift((older - newer) * fraction, 31u));
}

/* model_delayed_rate at age + f. */
static q31_t delayed(const lookahead_q_input *in, uint32_t n, q31_t f, uint32_t age)
{
    return f == 0 ? window_at(in, n, age) : window_between(in, n, age, f);
}

/* model_delayed_rate_midpoint at age: half a step older than age - 1 (f
 * = 0: the four-point cubic, the one-sided quadratic just after the
 * history's start, zero before it; f > 0: linear). */
static q31_t midpoint(const lookahead_q_input *in, uint32_t n, q31_t f, uint32_t age)
{
    const q31_t half = (q31_t)1 << 30;
    if (f != 0) {
        return f < half ? window_between(in, n, age - 1u, f + half)
                        : window_between(in, n, age, f - half);
    }
    if (in->step < age) {
        return 0;
    }
    const q63_t p_age = window_at(in, n, age), p_next = window_at(in, n, age - 1u);
    const q63_t p_after = window_at(in, n, age - 2u);
    if (in->step == age) {
        return q_sat(q_round_shift(3 * p_age + 6 * p_next - p_after, 3u));
    }
    return q_sat(q_round_shift(9 * (p_age + p_next) - window_at(in, n, age + 1u) - p_after, 4u));
}

/* dx stride, saturated: stride dt f(y) from dt f(y). */
static q31_t times(q31_t dx, uint32_t stride)
{
    q31_t y;
    if (__builtin_mul_overflow(dx, (q31_t)stride, &y)) {
        return dx < 0 ? INT32_MIN : INT32_MAX;
    }
    return y;
}

/* stride dt f(y) */
static void stage(const model_q_consts *k, const model_q_x *y, q31_t cl_q29, q31_t p_q31,
                  q31_t u_q24, uint32_t stride, q31_t out[4])
{
    model_q_x dx;
    rk4_q_increment_I(k, y, p_q31, u_q24, cl_q29, &dx);
    out[0] = times(dx.x1_q34, stride);
    out[1] = times(dx.x2_q34, stride);
    out[2] = times(dx.phi_q28, stride);
    out[3] = times(dx.phidot_q24, stride);
}

static model_q_x shifted(const model_q_x *x, const q31_t k[4], bool half)
{
    if (half) {
        return (model_q_x){rk4_q_half_I(x->x1_q34, k[0]), rk4_q_half_I(x->x2_q34, k[1]),
                           rk4_q_half_I(x->phi_q28, k[2]), rk4_q_half_I(x->phidot_q24, k[3])};
    }
    return (model_q_x){q_sat((q63_t)x->x1_q34 + k[0]), q_sat((q63_t)x->x2_q34 + k[1]),
                       q_sat((q63_t)x->phi_q28 + k[2]), q_sat((q63_t)x->phidot_q24 + k[3])};
}

q31_t lookahead_q_run(const model_q_consts *k, const lookahead_q_input *in)
{
    const uint32_t s = in->stride;
    const uint32_t n = k->delay_steps;
    model_q_x x = in->x;
    q31_t cl = in->cl_q29;
    model_q_eval ev;
    const q31_t f = k->delay_fraction_q31;
    /* Age of p(t + tau - T) at the start of each step, as model_lookahead. */
    uint32_t age = n;
    for (uint32_t done = 0u; done < in->horizon_steps; done += s, age -= s) {
        const q31_t p_start = delayed(in, n, f, age);
        const q31_t p_end = delayed(in, n, f, age - s);
        const q31_t p_half =
            s % 2u == 0u ? delayed(in, n, f, age - s / 2u) : midpoint(in, n, f, age - s / 2u);
        if (done != 0u) {
            model_q_evaluate(k, x.phi_q28, x.phidot_q24, x.x1_q34, &ev);
            cl = ev.cl_q29;
        }
        q31_t k1[4], k2[4], k3[4], k4[4];
        stage(k, &x, cl, p_start, in->u_q24, s, k1);
        model_q_x y = shifted(&x, k1, true);
        model_q_evaluate(k, y.phi_q28, y.phidot_q24, y.x1_q34, &ev);
        stage(k, &y, ev.cl_q29, p_half, in->u_q24, s, k2);
        y = shifted(&x, k2, true);
        model_q_evaluate(k, y.phi_q28, y.phidot_q24, y.x1_q34, &ev);
        stage(k, &y, ev.cl_q29, p_half, in->u_q24, s, k3);
        y = shifted(&x, k3, false);
        model_q_evaluate(k, y.phi_q28, y.phidot_q24, y.x1_q34, &ev);
        stage(k, &y, ev.cl_q29, p_end, in->u_q24, s, k4);
        const q31_t c1[4] = {k1[0], k2[0], k3[0], k4[0]}, c2[4] = {k1[1], k2[1], k3[1], k4[1]};
        const q31_t c3[4] = {k1[2], k2[2], k3[2], k4[2]}, c4[4] = {k1[3], k2[3], k3[3], k4[3]};
        x = (model_q_x){rk4_q_sum_I(x.x1_q34, c1), rk4_q_sum_I(x.x2_q34, c2),
                        rk4_q_sum_I(x.phi_q28, c3), rk4_q_sum_I(x.phidot_q24, c4)};
    }
    return x.phi_q28;
}

void predictor_q_init(predictor_q *p, uint32_t horizon_steps, uint32_t stride)
{
    p->horizon_steps = horizon_steps;
    p->stride = stride;
    p->head = 0u;
    p->count = 0u;
}

static void mature(predictor_q *p, uint32_t tick, bool have_measurement, q31_t phi_meas_q28,
                   prediction_q *out)
{
    while (p->count > 0u) {
        const pending_q *pp = &p->ring[(p->head - p->count) & (PREDICTOR_Q_RING - 1u)];
        /* Due now or overdue (read signed: the tick counter may wrap). */
        if ((int32_t)(tick - pp->due_tick) < 0) {
            return;
        }
        if (pp->due_tick == tick && have_measurement) {
            out->lookahead_err_q28 = q_sat((q63_t)phi_meas_q28 - pp->phi_q28);
            out->matured = true;
        }
        p->count--;
    }
}

void predictor_q_update(predictor_q *p, const model_q_consts *k, const lookahead_q_input *in,
                        uint32_t tick, bool have_measurement, q31_t phi_meas_q28, prediction_q *out)
{
    *out = (prediction_q){0, 0, false};
    if (in->horizon_steps != p->horizon_steps || in->stride != p->stride) {
        predictor_q_init(p, in->horizon_steps, in->stride);
    }
    mature(p, tick, have_measurement, phi_meas_q28, out);
    if (in->horizon_steps == 0u) {
        return;
    }
    out->lookahead_q28 = lookahead_q_run(k, in);
    if (p->count < PREDICTOR_Q_RING) {
        pending_q *slot = &p->ring[p->head];
        slot->due_tick = tick + p->horizon_steps;
        slot->phi_q28 = out->lookahead_q28;
        p->head = (p->head + 1u) & (PREDICTOR_Q_RING - 1u);
        p->count++;
    }
}
