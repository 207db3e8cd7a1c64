/* The paper's rolling moment in double (truth_aero.h). */
#include "truth_aero.h"

#include <math.h>
#include <string.h>

truth_wing truth_wing_table2(void)
{
    truth_wing w;
    memset(&w, 0, sizeof w);
    w.lambda0 = 0.436;
    w.sigma0 = 0.523;
    w.dalpha = 0.090;
    w.b_w = 0.933;
    w.s_w = 0.18;
    w.u_inf = 91.0;
    w.rho = 1.2;
    w.I_w = 0.0305;
    w.f_c = 0.124;
    return w;
}

int truth_wing_preset(truth_wing *w, const char *name)
{
    /* Tables 3 and 4 as printed, scaled by 1e-5 below (MODEL.md dev. 2). */
    static const struct {
        const char *name;
        double T_s;
        unsigned order;
        double e[TRUTH_MAX_ORDER + 2];
    } presets[] = {
        {"linear_ic1", 0.10, 1, {-0.0011, -874.6448, -94.7339}},
        {"linear_ic2", 0.10, 1, {-125.1045, -553.5100, -33.8574}},
        {"poly5_ic1", 0.11, 5, {0.0013, -832.4707, 44.9291, -176.9133, 53.6139, -6.8358, 0.2501}},
        {"poly5_ic2", 0.12, 5, {-67.1664, -823.8778, 9.5932, -113.1062, 28.7747, -1.2848, -0.2416}},
    };
    for (size_t i = 0; i < sizeof presets / sizeof presets[0]; ++i) {
        if (strcmp(presets[i].name, name) == 0) {
            w->T_s = presets[i].T_s;
            w->order = presets[i].order;
            memset(w->e, 0, sizeof w->e);
            for (unsigned k = 0; k < presets[i].order + 2u; ++k) {
                w->e[k] = presets[i].e[k] * 1e-5;
            }
            return 0;
        }
    }
    return -1;
}

double truth_wing_Q(const truth_wing *w)
{
    const double q = 0.5 * w->rho * w->u_inf * w->u_inf;
    return q * w->s_w * w->b_w / w->I_w;
}

double truth_wing_b(const truth_wing *w) { return w->f_c / w->I_w; }

double truth_wing_lref(const truth_wing *w)
{
    const double c_ref = sqrt(w->s_w / tan(w->lambda0));
    const double b_ref = 2.0 * tan(w->lambda0) * c_ref;
    return b_ref / (2.0 * w->u_inf);
}

/* Eqs. (12)-(18) for one side with sweep Lambda. */
static double breakdown_one_side(double alpha, double Lambda)
{
    const double deg = 1.0 / 57.3;
    const double A = 1.1 * sin(alpha) * sin(Lambda);
    const double B = 4.0 * A;
    const double Gc = 0.8 * cos(4.0 * (Lambda - 20.0 * deg));
    const double G = 5.11 * (Lambda + 2.65 * deg) * (alpha - 3.5 * deg);
    const double C0 = G - B + A;
    const double D = B * B + 4.0 * A * (C0 - Gc);
    const double root = sqrt(fabs(D));
    return D >= 0.0 ? (B - root) / (2.0 * A) : (B + root) / (2.0 * A);
}

truth_static truth_static_breakdown(const truth_wing *w, double phi)
{
    const double tan_sigma = tan(w->sigma0 - w->dalpha);
    truth_static s;
    s.alpha = atan(cos(phi) * tan_sigma);
    const double d = atan(tan_sigma * sin(phi));
    s.X_sr = breakdown_one_side(s.alpha, w->lambda0 + d);
    s.X_sl = breakdown_one_side(s.alpha, w->lambda0 - d);
    return s;
}

double truth_unsteady_gain(const truth_wing *w, double phi)
{
    return 1.65 / tan(truth_static_breakdown(w, phi).alpha);
}

double truth_roll_coefficient(const truth_wing *w, double phi, double p, double x1)
{
    const truth_static s = truth_static_breakdown(w, phi);
    const double kq = 0.91 / tan(s.alpha);
    const double a = 1.65 / tan(s.alpha);
    const double Xr = s.X_sr + s.X_sr * kq * p + a * x1;
    const double Xl = s.X_sl - s.X_sl * kq * p - a * x1;
    double cl = w->e[0] + w->e[1] * phi;
    double pr = 1.0, pl = 1.0;
    for (unsigned i = 1; i <= w->order; ++i) {
        pr *= Xr;
        pl *= Xl;
        cl += w->e[i + 1] * (pl - pr);
    }
    return cl;
}
