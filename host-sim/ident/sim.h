/*
 * One release simulated with the model library (RK4, effects and the
 * measurement side included), sampled like the rig log: the value the
 * encoder would report at t = i dt, before quantization; and the same
 * simulation with its forward sensitivities (the derivative of every
 * sample with respect to chosen parameters), for the output-error fit.
 */
#ifndef HOST_SIM_IDENT_SIM_H
#define HOST_SIM_IDENT_SIM_H

#include <stddef.h>

#include "model.h"

/* The state left finite range (the parameters drive the model unstable). */
#define IDENT_SIM_EDIVERGED (-20)
/* Out of memory. */
#define IDENT_SIM_ENOMEM (-21)
/* A sensitivity the simulation cannot take (index out of range, too many). */
#define IDENT_SIM_ESENS (-22)

/*
 * Simulate n samples at step dt from a release at true angle phi0 with
 * servo torque u[i] held over [i dt, (i+1) dt) (u may be NULL: zero), using
 * `substeps` RK4 steps per sample. measured[i] gets the encoder's view.
 * Returns 0, a negative enum model_error from initialisation,
 * IDENT_SIM_ENOMEM, or IDENT_SIM_EDIVERGED (the rest of measured[] is then NAN).
 */
int ident_simulate(const model_params *p, double phi0, const double *u, size_t n, double dt,
                   unsigned substeps, double *measured);

/* What a sensitivity is taken with respect to: a field of model_params. */
typedef enum {
    IDENT_SENS_E = 0,         /* e[index] */
    IDENT_SENS_T,             /* T, as a continuous delay (the delayed rate's slope) */
    IDENT_SENS_COULOMB,       /* effects.coulomb_Nm, the stiction band held */
    IDENT_SENS_QUADRATIC,     /* effects.quad_damping_Nms2 */
    IDENT_SENS_IMBALANCE_SIN, /* A of the imbalance torque -(A sin phi + B cos phi) */
    IDENT_SENS_IMBALANCE_COS, /* B of it */
    IDENT_SENS_OFFSET,        /* effects.encoder_offset_rad; phi0 moves with it (below) */
    IDENT_SENS_DELAY,         /* effects.measurement_delay_s */
    IDENT_SENS_RELEASE,       /* the release angle phi0 itself */
} ident_sens_kind;

typedef struct {
    ident_sens_kind kind;
    unsigned index; /* the coefficient of IDENT_SENS_E */
} ident_sens_param;

#define IDENT_SENS_MAX 16u

/*
 * ident_simulate() (the same samples, bit for bit) and sens[i * n_wrt + k] =
 * d measured[i] / d wrt[k], by the forward sensitivity equations integrated
 * with the simulation's own RK4 stages (exact for the discrete simulation but
 * for d C_l / d phi, a central difference of the model's evaluation, and for
 * T, whose slope is taken from the delay line). The release angle is taken
 * as phi0 = (measured angle at release) - offset, so an IDENT_SENS_OFFSET
 * column includes the moved start. Returns the errors of ident_simulate(),
 * or IDENT_SIM_ESENS.
 */
int ident_simulate_sens(const model_params *p, double phi0, const double *u, size_t n, double dt,
                        unsigned substeps, const ident_sens_param *wrt, size_t n_wrt,
                        double *measured, double *sens);

/* Model steps taken by ident_simulate() and by ident_simulate_sens() since
 * the process started: the cost of an identification in a figure that does
 * not depend on the machine (make bench prints it for rollsim trace). */
typedef struct {
    unsigned long long plain;
    unsigned long long sens;
} ident_sim_tally;

ident_sim_tally ident_sim_steps(void);

#endif
