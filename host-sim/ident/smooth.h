/*
 * Derivatives of a sampled, quantized angle by local polynomial fits
 * (Savitzky-Golay): a polynomial of degree SG_DEGREE fitted by least squares
 * over 2h+1 samples around each point, differentiated at the point. Near the
 * ends the window is shifted inward (same length), so no sample is invented.
 */
#ifndef HOST_SIM_IDENT_SMOOTH_H
#define HOST_SIM_IDENT_SMOOTH_H

#include <stddef.h>

#define SG_DEGREE 4u
#define SG_MAX_HALF 200u

/*
 * Smoothed value, first and second derivative of y[n] sampled at dt into
 * d0, d1, d2 (each may be NULL). Needs n >= 2h+1, 3 <= h <= SG_MAX_HALF.
 * Returns 0, or -1 (bad sizes or out of memory).
 */
int sg_derivatives(const double *y, size_t n, double dt, size_t half, double *d0, double *d1,
                   double *d2);

/*
 * Standard deviation of the interior second-derivative estimate per unit
 * white noise on y (the root of the sum of squared weights): the noise gain
 * used to choose h.
 */
double sg_second_derivative_gain(size_t half, double dt);

/*
 * The smallest half-width h in 3 .. SG_MAX_HALF whose second-derivative
 * noise, for white noise of standard deviation noise_sd on y, is at most
 * max_sd2; SG_MAX_HALF when none is.
 */
size_t sg_choose_half(double noise_sd, double max_sd2, double dt);

#endif
