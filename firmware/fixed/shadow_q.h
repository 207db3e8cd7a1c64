/*
 * Shadow mode of the FPU-less image: firmware/shadow.h with the q31
 * model. From a release (detected, or commanded) the model runs beside
 * the wing, started at the measured release angle at rest and driven by
 * the same servo torque; each tick it gives the predicted angle, both
 * breakdown locations, C_l and the innovation (measured minus predicted).
 * It runs in the main loop, one step per tick record (tick_ring.h), in
 * tick order, before the record is framed: a release's catch-up costs up
 * to SHADOW_Q_MAX_CATCH_UP RK4 steps, which the control tick does not pay.
 *
 * Dating a detected release (estimator_q_release_age_I): released from rest
 * the wing leaves phi0 as a0 t^2 / 2 (a0 from the model at phi0 with the
 * torque applied), so the angle moved dates the start, to whole steps;
 * when a0 does not point the way the wing went, the detector's ticks out
 * of the rest band. The shadow starts at rest at phi0 that many steps ago
 * and is brought to now at once.
 *
 * Context: main loop (integer only all the same).
 */
#ifndef FIRMWARE_FIXED_SHADOW_Q_H
#define FIRMWARE_FIXED_SHADOW_Q_H

#include <stdbool.h>
#include <stdint.h>

#include "fixed/model_q.h"
#include "telemetry.h"

#define SHADOW_Q_MAX_CATCH_UP 50u

typedef struct {
    model_q_state model;
    bool active;
    bool fresh;           /* started this tick: already at this tick's time */
    bool fault;           /* saturated and stopped */
    uint32_t release_lag; /* steps the last start was dated back */
} shadow_q;

/* Idle, no fault. */
void shadow_q_init(shadow_q *s);

/* Idle; a fault stays reported. */
void shadow_q_stop(shadow_q *s);

/*
 * Start: released from rest at phi0_q28, the wing is at phi_now_q28
 * (phi_now == phi0: released now); fallback_ticks dates the release when
 * the model cannot; torque u_q24 since. Returns 0 or MODEL_EINTEGRATOR
 * (the shadow stays idle).
 */
int shadow_q_start(shadow_q *s, const model_q_consts *k, uint32_t control_hz, q31_t phi0_q28,
                   q31_t phi_now_q28, uint32_t fallback_ticks, q31_t u_q24);

/* Step over `ticks` lost ticks with no torque (a free roll), when active.
 * Returns 0, or SHADOW_Q_ETOO_LONG (nothing done) beyond
 * SHADOW_Q_MAX_CATCH_UP ticks. */
#define SHADOW_Q_ETOO_LONG (-1)
int shadow_q_skip(shadow_q *s, uint32_t ticks);

/*
 * One tick: step over the period just ended with the torque u_prev_q24
 * applied in it, and set out's phi_pred, xvb_r, xvb_l, cl and, with
 * have_measurement, the innovation phi_meas - phi_pred (all 0 while
 * idle). A saturated state stops it with fault.
 */
void shadow_q_update(shadow_q *s, bool have_measurement, q31_t phi_meas_q28, q31_t u_prev_q24,
                     tlm_record *out);

#endif
