/* Savitzky-Golay derivatives (smooth.h). */
#include "ident/smooth.h"

#include <math.h>
#include <stdlib.h>

#include "ident/linalg.h"

#define NCOEF (SG_DEGREE + 1u)

/*
 * Weights w[0..2][j], j over the window of width = 2h+1, that give the
 * value, first and second derivative at window sample `at` (in the scaled
 * abscissa s = (j - at) / h, so the fit is well conditioned).
 */
static int window_weights(size_t half, size_t at, double dt, double *w0, double *w1, double *w2)
{
    const size_t width = 2u * half + 1u;
    double *V = malloc(width * NCOEF * sizeof *V);
    double *pinv = malloc(width * NCOEF * sizeof *pinv);
    int err = (V == NULL || pinv == NULL) ? -1 : 0;
    if (err == 0) {
        for (size_t j = 0; j < width; ++j) {
            const double s = ((double)j - (double)at) / (double)half;
            double pw = 1.0;
            for (size_t k = 0; k < NCOEF; ++k) {
                V[j * NCOEF + k] = pw;
                pw *= s;
            }
        }
        err = ls_pseudo_inverse(V, width, NCOEF, pinv) == LS_OK ? 0 : -1;
    }
    if (err == 0) {
        /* At s = 0 the polynomial's value and derivatives are its first
         * three coefficients (times 1, 1/(h dt), 2/(h dt)^2). */
        const double step = (double)half * dt;
        for (size_t j = 0; j < width; ++j) {
            w0[j] = pinv[0 * width + j];
            w1[j] = pinv[1 * width + j] / step;
            w2[j] = 2.0 * pinv[2 * width + j] / (step * step);
        }
    }
    free(V);
    free(pinv);
    return err;
}

static double apply(const double *w, const double *y, size_t width)
{
    double s = 0.0;
    for (size_t j = 0; j < width; ++j) {
        s += w[j] * y[j];
    }
    return s;
}

int sg_derivatives(const double *y, size_t n, double dt, size_t half, double *d0, double *d1,
                   double *d2)
{
    if (half < 3u || half > SG_MAX_HALF || n < 2u * half + 1u || !(dt > 0.0)) {
        return -1;
    }
    const size_t width = 2u * half + 1u;
    double *w = malloc(3u * width * sizeof *w);
    if (w == NULL) {
        return -1;
    }
    double *w0 = w, *w1 = w + width, *w2 = w + 2u * width;
    int err = window_weights(half, half, dt, w0, w1, w2);
    for (size_t i = half; err == 0 && i + half < n; ++i) {
        const double *seg = y + i - half;
        if (d0) d0[i] = apply(w0, seg, width);
        if (d1) d1[i] = apply(w1, seg, width);
        if (d2) d2[i] = apply(w2, seg, width);
    }
    /* Edges: the first and last width samples, evaluated off-centre. */
    for (size_t at = 0; err == 0 && at < half; ++at) {
        err = window_weights(half, at, dt, w0, w1, w2);
        const size_t lo = at;
        if (err == 0) {
            if (d0) d0[lo] = apply(w0, y, width);
            if (d1) d1[lo] = apply(w1, y, width);
            if (d2) d2[lo] = apply(w2, y, width);
            err = window_weights(half, width - 1u - at, dt, w0, w1, w2);
        }
        if (err == 0) {
            const size_t hi = n - 1u - at;
            const double *seg = y + n - width;
            if (d0) d0[hi] = apply(w0, seg, width);
            if (d1) d1[hi] = apply(w1, seg, width);
            if (d2) d2[hi] = apply(w2, seg, width);
        }
    }
    free(w);
    return err;
}

double sg_second_derivative_gain(size_t half, double dt)
{
    const size_t width = 2u * half + 1u;
    double *w = malloc(3u * width * sizeof *w);
    double gain = NAN;
    if (w != NULL && window_weights(half, half, dt, w, w + width, w + 2u * width) == 0) {
        gain = sqrt(apply(w + 2u * width, w + 2u * width, width));
    }
    free(w);
    return gain;
}

size_t sg_choose_half(double noise_sd, double max_sd2, double dt)
{
    /* The gain falls monotonically with h: bisect for the first h that meets the bound. */
    size_t lo = 3u, hi = SG_MAX_HALF;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2u;
        if (noise_sd * sg_second_derivative_gain(mid, dt) <= max_sd2) {
            hi = mid;
        } else {
            lo = mid + 1u;
        }
    }
    return lo;
}
