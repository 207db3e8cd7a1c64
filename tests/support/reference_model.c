#include "reference_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Table 2. */
static const double lambda0 = 0.436, sigma0 = 0.523, dalpha = 0.090, b_w = 0.933, s_w = 0.18,
                    u_inf = 91.0, rho = 1.2, I_w = 0.0305, f_c = 0.124;

int reference_preset_get(const char *name, reference_preset *p)
{
    static const struct {
        const char *name;
        int order;
        double T;
        double e[7];
    } table[] = {
        {"linear_ic1", 1, 0.10, {-0.0011, -874.6448, -94.7339}},
        {"linear_ic2", 1, 0.10, {-125.1045, -553.5100, -33.8574}},
        {"poly5_ic1", 5, 0.11, {0.0013, -832.4707, 44.9291, -176.9133, 53.6139, -6.8358, 0.2501}},
        {"poly5_ic2", 5, 0.12, {-67.1664, -823.8778, 9.5932, -113.1062, 28.7747, -1.2848, -0.2416}},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; ++i) {
        if (strcmp(name, table[i].name) == 0) {
            memset(p, 0, sizeof *p);
            p->order = table[i].order;
            p->T = table[i].T;
            for (int j = 0; j < table[i].order + 2; ++j) {
                p->e[j] = table[i].e[j] * 1e-5; /* MODEL.md, deviation 2 */
            }
            return 0;
        }
    }
    return -1;
}

static double breakdown(double alpha, double Lambda)
{
    const double A = 1.1 * sin(alpha) * sin(Lambda);
    const double B = 4.0 * A;
    const double Gc = 0.8 * cos(4.0 * (Lambda - 20.0 / 57.3));
    const double G = 5.11 * (Lambda + 2.65 / 57.3) * (alpha - 3.5 / 57.3);
    const double D = B * B + 4.0 * A * ((G - B + A) - Gc);
    if (D >= 0.0) {
        return (B - sqrt(D)) / (2.0 * A);
    }
    return (B + sqrt(-D)) / (2.0 * A);
}

static double sweep_change(double phi)
{
    return atan(tan(sigma0 - dalpha) * sin(phi));
}

static double incidence(double phi)
{
    return atan(cos(phi) * tan(sigma0 - dalpha));
}

void reference_static(double phi, double *xs_r, double *xs_l)
{
    *xs_r = breakdown(incidence(phi), lambda0 + sweep_change(phi));
    *xs_l = breakdown(incidence(phi), lambda0 - sweep_change(phi));
}

/* Eq. (47) at (f, rate = l_ref phidot, x1). */
static double rolling_moment(const reference_preset *p, double f, double rate, double x1)
{
    double xs_r, xs_l;
    reference_static(f, &xs_r, &xs_l);
    const double tan_alpha = tan(incidence(f));
    const double kq = 0.91 / tan_alpha, a = 1.65 / tan_alpha;
    const double xr = xs_r + xs_r * kq * rate + a * x1;
    const double xl = xs_l - xs_l * kq * rate - a * x1;
    double cl = p->e[0] + p->e[1] * f;
    for (int i = 1; i <= p->order; ++i) {
        cl += p->e[i + 1] * (pow(xl, i) - pow(xr, i));
    }
    return cl;
}

double reference_rest_torque(const reference_preset *p, double phi)
{
    const double Q = 0.5 * rho * u_inf * u_inf * s_w * b_w / I_w;
    return I_w * Q * rolling_moment(p, phi, 0.0, 0.0);
}

int reference_euler(const reference_preset *p, double phi0, double dt, size_t n, double *phi,
                    double *phidot)
{
    return reference_euler_friction(p, phi0, dt, n, 0.0, 0.0, phi, phidot, NULL, 0u, NULL);
}

static int sign_of(double v)
{
    return (v > 0.0) - (v < 0.0);
}

int reference_euler_friction(const reference_preset *p, double phi0, double dt, size_t n,
                             double coulomb_Nm, double breakaway_Nm, double *phi, double *phidot,
                             reference_reversal *reversals, size_t max_reversals,
                             size_t *n_reversals)
{
    const long delay = lround(p->T / dt);
    if (fabs(p->T / dt - (double)delay) > 1e-9 * (double)delay || delay < 1) {
        return -1;
    }
    const double tan_l0 = tan(lambda0);
    const double l_ref = tan_l0 * sqrt(s_w / tan_l0) / u_inf;
    const double Q = 0.5 * rho * u_inf * u_inf * s_w * b_w / I_w;
    const double b = f_c / I_w;
    const double c = acos(-1.0) / p->T;
    /* rate[k] is the reduced rate at step k; before release it is zero. */
    double *rate = calloc(n + 1, sizeof *rate);
    if (rate == NULL) {
        return -1;
    }
    double x1 = 0.0, x2 = 0.0;
    phi[0] = phi0;
    phidot[0] = 0.0;
    size_t found = 0;
    int stuck = breakaway_Nm > 0.0; /* at rest since before the release */
    for (size_t k = 0; k < n; ++k) {
        const double f = phi[k], w = phidot[k];
        rate[k] = l_ref * w;
        const double delayed = (long)k >= delay ? rate[k - (size_t)delay] : 0.0;
        const double cl = rolling_moment(p, f, rate[k], x1);
        if (stuck && fabs(I_w * Q * cl) > breakaway_Nm) {
            stuck = 0;
        }
        const double dx1 = c * x2;
        const double dx2 = -c * x1 + rate[k] + delayed;
        x1 += dt * dx1;
        x2 += dt * dx2;
        if (stuck) {
            phi[k + 1] = f;
            phidot[k + 1] = 0.0;
            continue;
        }
        phi[k + 1] = f + dt * w;
        phidot[k + 1] = w + dt * (Q * cl - b * w - coulomb_Nm * sign_of(w) / I_w);
        if (w != 0.0 && sign_of(phidot[k + 1]) != sign_of(w)) {
            /* the rate passed through zero: the torque on the wing at rest there */
            const double torque = I_w * Q * rolling_moment(p, phi[k + 1], 0.0, x1);
            stuck = breakaway_Nm > 0.0 && fabs(torque) <= breakaway_Nm;
            if (stuck) {
                phidot[k + 1] = 0.0;
            }
            if (found < max_reversals) {
                reversals[found].t_s = (double)(k + 1) * dt;
                reversals[found].phi_rad = phi[k + 1];
                reversals[found].torque_Nm = torque;
                reversals[found].stuck = stuck;
            }
            ++found;
        }
    }
    if (n_reversals != NULL) {
        *n_reversals = found;
    }
    free(rate);
    return 0;
}

/* The state derivative of eq. (43) with the delayed reduced rate given. */
static void rk4_derivative(const reference_preset *p, const reference_torques *fx, double c,
                           double l_ref, const double x[4], double delayed, double u, double dx[4])
{
    const double Q = 0.5 * rho * u_inf * u_inf * s_w * b_w / I_w;
    const double f = x[2], w = x[3], rate = l_ref * w;
    double xs_r, xs_l;
    reference_static(f, &xs_r, &xs_l);
    const double tan_alpha = tan(incidence(f));
    const double kq = 0.91 / tan_alpha, a = 1.65 / tan_alpha;
    const double xr = xs_r + xs_r * kq * rate + a * x[0];
    const double xl = xs_l - xs_l * kq * rate - a * x[0];
    double cl = p->e[0] + p->e[1] * f;
    for (int i = 1; i <= p->order; ++i) {
        cl += p->e[i + 1] * (pow(xl, i) - pow(xr, i));
    }
    const double torque = u - fx->quad_damping * w * fabs(w) -
                          fx->imbalance * sin(f + fx->imbalance_phase);
    dx[0] = c * x[1];
    dx[1] = -c * x[0] + rate + delayed;
    dx[2] = w;
    dx[3] = Q * cl - (f_c / I_w) * w + torque / I_w;
}

int reference_rk4(const reference_preset *p, const reference_torques *fx, double phi0, double h,
                  unsigned per_sample, const double *u, size_t n, double *phi)
{
    const long delay = lround(p->T / h);
    if (fabs(p->T / h - (double)delay) > 1e-9 * (double)delay || delay < 2 || n == 0u) {
        return -1;
    }
    const size_t steps = (n - 1u) * per_sample;
    double *rate = calloc(steps + 1u, sizeof *rate);
    if (rate == NULL) {
        return -1;
    }
    const double tan_l0 = tan(lambda0);
    const double l_ref = tan_l0 * sqrt(s_w / tan_l0) / u_inf;
    const double c = acos(-1.0) / p->T;
    double x[4] = {0.0, 0.0, phi0, 0.0};
    phi[0] = phi0;
    for (size_t k = 0; k < steps; ++k) {
        /* p(t - T) at the step's start, middle and end; zero before release. */
        const long at = (long)k - delay;
        const double d0 = at >= 0 ? rate[at] : 0.0;
        const double d1 = at + 1 >= 0 ? rate[at + 1] : 0.0;
        const double dm = 0.5 * (d0 + d1);
        const double torque = u != NULL ? u[k / per_sample] : 0.0;
        double k1[4], k2[4], k3[4], k4[4], y[4];
        rk4_derivative(p, fx, c, l_ref, x, d0, torque, k1);
        for (int i = 0; i < 4; ++i) {
            y[i] = x[i] + 0.5 * h * k1[i];
        }
        rk4_derivative(p, fx, c, l_ref, y, dm, torque, k2);
        for (int i = 0; i < 4; ++i) {
            y[i] = x[i] + 0.5 * h * k2[i];
        }
        rk4_derivative(p, fx, c, l_ref, y, dm, torque, k3);
        for (int i = 0; i < 4; ++i) {
            y[i] = x[i] + h * k3[i];
        }
        rk4_derivative(p, fx, c, l_ref, y, d1, torque, k4);
        for (int i = 0; i < 4; ++i) {
            x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        rate[k + 1u] = l_ref * x[3];
        if ((k + 1u) % per_sample == 0u) {
            phi[(k + 1u) / per_sample] = x[2];
        }
    }
    free(rate);
    return 0;
}
