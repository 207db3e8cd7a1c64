/*
 * The look-ahead of the FPU-less image: firmware/predictor.h's with the
 * q31 model. Each tick predicts phi(t + H) from the estimate
 * (estimator_q.h) with the torque about to be applied held, by RK4 at a
 * step of `stride` control steps, and files it; when tick t + H comes the
 * prediction matures and its error (measured minus predicted) is reported
 * in that tick's record.
 *
 * For H < T the delayed rate p(t + tau - T), 0 <= tau <= H, is already in
 * the estimate's history (model/lookahead.h): the tick copies the H + 3
 * samples the run reads into the record (lookahead_q_capture_T, a few
 * hundred instructions), and the run itself, H / stride RK4 steps, is the
 * main loop's (predictor_q_update), so that the control tick stays short
 * on the M3. The delayed rate at a step's middle is the model's
 * (model_delayed_rate_midpoint's rules: the four-point cubic, the
 * one-sided quadratic just after the history's start, zero before it).
 *
 * Context: lookahead_q_capture_T control tick (I); the rest main loop.
 * Integer only.
 */
#ifndef FIRMWARE_FIXED_PREDICTOR_Q_H
#define FIRMWARE_FIXED_PREDICTOR_Q_H

#include <stdbool.h>
#include <stdint.h>

#include "fixed/model_q.h"

/* The longest horizon, control steps (the window each record carries),
 * and the most RK4 steps a run may take: 10 (the default 50 ms at stride
 * 5) cost about as much as the M3's main loop can give each tick. */
#define PREDICTOR_Q_MAX_HORIZON 100u
#define PREDICTOR_Q_MAX_RK4_STEPS 10u
#define PREDICTOR_Q_WINDOW (PREDICTOR_Q_MAX_HORIZON + 3u)
/* Pending predictions, one per tick over the horizon. */
#define PREDICTOR_Q_RING 128u
_Static_assert((PREDICTOR_Q_RING & (PREDICTOR_Q_RING - 1u)) == 0u, "ring size: power of two");
_Static_assert(PREDICTOR_Q_RING > PREDICTOR_Q_MAX_HORIZON, "a prediction per tick of the horizon");

/* What one look-ahead starts from: the tick's estimate and its history. */
typedef struct {
    model_q_x x;
    q31_t cl_q29;            /* C_l at x */
    q31_t u_q24;             /* the torque held over the horizon */
    uint32_t step;           /* the estimate's steps since its start */
    uint32_t horizon_steps;  /* 0: no look-ahead this tick */
    uint32_t stride;
    q31_t p_q31[PREDICTOR_Q_WINDOW]; /* p_q31[d]: p at age delay_steps + 1 - d */
} lookahead_q_input;

typedef struct {
    uint32_t due_tick;
    q31_t phi_q28;
} pending_q;

typedef struct {
    uint32_t horizon_steps;
    uint32_t stride;
    pending_q ring[PREDICTOR_Q_RING];
    uint32_t head; /* next slot to fill */
    uint32_t count;
} predictor_q;

typedef struct {
    q31_t lookahead_q28;      /* phi(t + H) predicted this tick (0 with H = 0) */
    q31_t lookahead_err_q28;  /* measured - the prediction that matured this tick */
    bool matured;
} prediction_q;

/* Whether the look-ahead may run H steps ahead at this stride on a set
 * with delay_steps (H + 1 <= delay steps, H a multiple of the stride, at
 * most PREDICTOR_Q_MAX_HORIZON and PREDICTOR_Q_MAX_RK4_STEPS strides);
 * H = 0 (off) always may. */
bool predictor_q_fits(uint32_t horizon_steps, uint32_t stride, uint32_t delay_steps);

/* The tick's part: the estimate est, the torque u_q24 it applies, and the
 * history window, for a look-ahead of horizon_steps (checked by
 * predictor_q_fits on est's set). Context: control tick. */
void lookahead_q_capture_T(const model_q_state *est, q31_t u_q24, uint32_t horizon_steps,
                           uint32_t stride, lookahead_q_input *in);

/* phi(t + H) from in, on the constants k of the estimate's set. */
q31_t lookahead_q_run(const model_q_consts *k, const lookahead_q_input *in);

/* Empty, for this horizon and stride. */
void predictor_q_init(predictor_q *p, uint32_t horizon_steps, uint32_t stride);

/* One tick's record at index `tick`: mature the prediction due now against
 * phi_meas (with have_measurement), then run and file this tick's. A new
 * horizon or stride in `in` empties the ring first. */
void predictor_q_update(predictor_q *p, const model_q_consts *k, const lookahead_q_input *in,
                        uint32_t tick, bool have_measurement, q31_t phi_meas_q28,
                        prediction_q *out);

#endif
