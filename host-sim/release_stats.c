/* Equilibria, period and peaks of a release response. */
#include "release_stats.h"

#include <math.h>
#include <stdlib.h>

/* phidot' at rest at phi, with the state's own constants. */
static double rest_acceleration(const model_state *s, double phi)
{
    model_eval ev;
    const real_t angle = (real_t)phi;
    model_evaluate(s->params, s->k.tan_sigma, angle, REAL_C(0.0), REAL_C(0.0), &ev);
    const real_t torque = model_effect_torque(&s->params->effects, angle, REAL_C(0.0));
    return (double)s->k.Q * (double)ev.cl + (double)torque * (double)s->k.inv_I_w;
}

int release_equilibria(const model_params *p, double lo, double hi, release_root *roots, int max)
{
    model_state *s = malloc(sizeof *s);
    if (s == NULL) {
        return 0;
    }
    /* Any valid step gives the constants; T / 100 divides T. */
    const int rc = model_init(s, p, p->T_s / 100.0, MODEL_INTEGRATOR_RK4, REAL_C(0.0));
    if (rc != MODEL_OK) {
        free(s);
        return rc;
    }
    const double grid = 1e-3;
    const size_t cells = (size_t)ceil((hi - lo) / grid);
    int found = 0;
    double a = lo, fa = rest_acceleration(s, a);
    for (size_t i = 1; i <= cells && found < max; ++i) {
        const double b = fmin(lo + (double)i * grid, hi);
        const double fb = rest_acceleration(s, b);
        if ((fa <= 0.0) != (fb <= 0.0)) {
            double x0 = a, x1 = b, f0 = fa;
            for (int k = 0; k < 60; ++k) {
                const double mid = 0.5 * (x0 + x1);
                const double fm = rest_acceleration(s, mid);
                if ((fm <= 0.0) == (f0 <= 0.0)) {
                    x0 = mid;
                    f0 = fm;
                } else {
                    x1 = mid;
                }
            }
            roots[found].phi_rad = 0.5 * (x0 + x1);
            roots[found].slope_per_rad = (fb - fa) / (b - a);
            ++found;
        }
        a = b;
        fa = fb;
    }
    free(s);
    return found;
}

void release_tail(const double *t, const double *phi, size_t n, double t_from, double *mean,
                  double *swing)
{
    double sum = 0.0;
    size_t count = 0;
    for (size_t i = 0; i < n; ++i) {
        if (t[i] >= t_from) {
            sum += phi[i];
            ++count;
        }
    }
    *mean = count > 0 ? sum / (double)count : (double)NAN;
    *swing = 0.0;
    for (size_t i = 0; i < n; ++i) {
        if (t[i] >= t_from) {
            *swing = fmax(*swing, fabs(phi[i] - *mean));
        }
    }
}

double release_period(const double *t, const double *phi, size_t n, double phi_ref,
                      size_t *crossings)
{
    double first = NAN, last = NAN;
    size_t count = 0;
    for (size_t i = 1; i < n; ++i) {
        const double a = phi[i - 1] - phi_ref, b = phi[i] - phi_ref;
        if ((a < 0.0 && b >= 0.0) || (a >= 0.0 && b < 0.0)) {
            const double tc = t[i - 1] + (t[i] - t[i - 1]) * a / (a - b);
            if (count == 0) {
                first = tc;
            }
            last = tc;
            ++count;
        }
    }
    *crossings = count;
    return count >= 3 ? 2.0 * (last - first) / (double)(count - 1) : (double)NAN;
}

size_t release_peaks(const double *t, const double *phi, size_t n, double *peak_t,
                     double *peak_phi, size_t max)
{
    size_t found = 0;
    for (size_t i = 1; i + 1 < n && found < max; ++i) {
        const int maximum = phi[i] > phi[i - 1] && phi[i] >= phi[i + 1];
        const int minimum = phi[i] < phi[i - 1] && phi[i] <= phi[i + 1];
        if (maximum || minimum) {
            peak_t[found] = t[i];
            peak_phi[found] = phi[i];
            ++found;
        }
    }
    return found;
}
