/*
 * What a release response shows: the model's static equilibria, the mean
 * and residual swing at the end of a run, the oscillation period and the
 * first peaks. rollsim demo tabulates them against the paper.
 */
#ifndef HOST_SIM_RELEASE_STATS_H
#define HOST_SIM_RELEASE_STATS_H

#include <stddef.h>

#include "model.h"

#define RELEASE_MAX_ROOTS 16

typedef struct {
    double phi_rad;
    double slope_per_rad; /* d(phidot')/dphi there: < 0 restores (stable) */
} release_root;

/*
 * The static equilibria in [lo, hi]: x1 = x2 = phidot = 0, u = 0 and
 * Q C_l(phi) + (added-effect torque) / I_w = 0, evaluated by the model's
 * own model_evaluate and model_effect_torque. Sign changes on a 1 mrad grid,
 * refined by bisection. Returns the number found (at most max), or a
 * negative enum model_error when p is invalid.
 */
int release_equilibria(const model_params *p, double lo, double hi, release_root *roots, int max);

/* Mean and largest |phi - mean| over the samples with t >= t_from. */
void release_tail(const double *t, const double *phi, size_t n, double t_from, double *mean,
                  double *swing);

/*
 * Period from the crossings of phi = phi_ref (linear interpolation between
 * samples): twice the mean spacing of successive crossings. NAN with fewer
 * than three crossings. *crossings gets their number.
 */
double release_period(const double *t, const double *phi, size_t n, double phi_ref,
                      size_t *crossings);

/* The first max local extrema of phi after t = 0 (samples, not
 * interpolated); returns how many were found. */
size_t release_peaks(const double *t, const double *phi, size_t n, double *peak_t,
                     double *peak_phi, size_t max);

#endif
