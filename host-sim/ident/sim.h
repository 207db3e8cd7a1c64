/*
 * One release simulated with the model library (RK4, effects and the
 * measurement side included), sampled like the rig log: the value the
 * encoder would report at t = i dt, before quantization.
 */
#ifndef HOST_SIM_IDENT_SIM_H
#define HOST_SIM_IDENT_SIM_H

#include <stddef.h>

#include "model.h"

/* The state left finite range (the parameters drive the model unstable). */
#define IDENT_SIM_EDIVERGED (-20)
/* Out of memory. */
#define IDENT_SIM_ENOMEM (-21)

/*
 * Simulate n samples at step dt from a release at true angle phi0 with
 * servo torque u[i] held over [i dt, (i+1) dt) (u may be NULL: zero), using
 * `substeps` RK4 steps per sample. measured[i] gets the encoder's view.
 * Returns 0, a negative enum model_error from initialisation,
 * IDENT_SIM_ENOMEM, or IDENT_SIM_EDIVERGED (the rest of measured[] is then NAN).
 */
int ident_simulate(const model_params *p, double phi0, const double *u, size_t n, double dt,
                   unsigned substeps, double *measured);

#endif
