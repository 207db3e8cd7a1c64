/*
 * Shadow mode: from a release (detected, or commanded) the model runs in
 * parallel with the wing, started at the measured release angle at rest,
 * and driven by the same servo torque. Each tick it gives the predicted
 * angle, both breakdown locations, C_l, and the innovation (measured minus
 * predicted). It runs in the main loop, one step per tick record
 * (tick_ring.h), in tick order, before the record is framed: a 1 ms RK4
 * step costs about 1,100 instructions, and a release's catch-up up to 50 of
 * them, which the control tick does not pay.
 *
 * A release is detected a few ticks after the wing began to move. Released
 * from rest, the wing leaves phi0 as a0 tau^2 / 2, with a0 the model's
 * acceleration at rest at phi0; the angle moved since, |phi - phi0|, then
 * dates the release: tau = sqrt(2 |phi - phi0| / |a0|), to a fraction of a
 * tick (the detection offset is 8 counts or more, so half a count of
 * quantization is at most 3 % of it, 1.5 % of tau). The shadow starts at
 * rest at phi0 at t - tau and is brought to now: the fraction of a tick
 * from the second-order start phi0 + a0 s^2 / 2, then whole model steps
 * (at most SHADOW_MAX_CATCH_UP). When a0 does not point the way the wing
 * went (the model disagrees), the detector's count of ticks out of the
 * band is used instead.
 *
 * With the set's measurement effects (model/measurement.h: the encoder
 * reads phi(t - tau) + delta) the shadow compares like with like: it starts
 * at the true angles (measured minus delta), dates the release tau earlier
 * than the encoder shows it, and its phi_pred is the model's angle as the
 * encoder would read it, so the innovation is measured minus that.
 *
 * Context: main loop.
 */
#ifndef FIRMWARE_SHADOW_H
#define FIRMWARE_SHADOW_H

#include <stdbool.h>
#include <stdint.h>

#include "measurement.h"
#include "model.h"
#include "telemetry.h"

#define SHADOW_MAX_CATCH_UP 50u

typedef struct {
    model_params params;  /* its own copy: main may rewrite the app's slots */
    model_state model;
    model_measurement meas; /* the model's angle as the encoder would read it */
    bool active;
    bool fresh;           /* started this tick: already at this tick's time */
    bool fault;           /* went non-finite and stopped */
} shadow;

/* Idle, no fault. */
void shadow_init(shadow *s);

/* Idle; a fault stays reported. */
void shadow_stop(shadow *s);

/*
 * Start: released from rest at phi0 (held until then), the wing is at
 * phi_now; fallback_ticks dates the release when the model cannot. Torque
 * u_Nm since. Use phi_now == phi0 for "released now". Returns 0 or a
 * negative enum model_error (the shadow stays idle).
 */
int shadow_start(shadow *s, const model_params *p, double dt_s, float phi0, float phi_now,
                 uint32_t fallback_ticks, float u_Nm);

/*
 * Step over `ticks` lost ticks with no torque (a free roll), when active;
 * the next shadow_update checks the state. Returns 0, or SHADOW_ETOO_LONG
 * (nothing done) beyond SHADOW_MAX_CATCH_UP ticks.
 */
#define SHADOW_ETOO_LONG (-1)
int shadow_skip(shadow *s, uint32_t ticks);

/*
 * One tick: step over the period just ended with the torque u_prev_Nm
 * applied in it (not in the tick it started), and set out's phi_pred,
 * xvb_r, xvb_l, cl and, with have_measurement, the innovation
 * phi_meas - phi_pred (all 0 while idle). A non-finite state stops it with
 * fault.
 */
void shadow_update(shadow *s, bool have_measurement, float phi_meas, float u_prev_Nm,
                   tlm_record *out);

#endif
