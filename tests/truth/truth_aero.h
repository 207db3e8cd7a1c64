/*
 * The paper's rolling moment (Gordon, Pakmehr, Rabbath 2009), transcribed
 * in double from /work/shared/MODEL.md and the paper for the independent
 * truth generator. Shares no code with model/: the suite that scores
 * rollsim trace must not inherit the project's own mistakes.
 */
#ifndef TRUTH_AERO_H
#define TRUTH_AERO_H

#define TRUTH_MAX_ORDER 5

/* Table 2 of the paper and the presets' coefficients (MODEL.md). */
typedef struct {
    double lambda0, sigma0, dalpha;  /* rad */
    double b_w, s_w, u_inf, rho;     /* -, m^2, m/s, kg/m^3 */
    double I_w, f_c;                 /* kg m^2, kg m^2/s */
    unsigned order;                  /* N of eq. (47) */
    double e[TRUTH_MAX_ORDER + 2];   /* e0 .. e_{N+1}, physical (x 1e-5) */
    double T_s;                      /* the vortex delay T */
} truth_wing;

/* Table 2 constants; order 0 and no coefficients. */
truth_wing truth_wing_table2(void);

/* Fills w->order, w->e and w->T_s from a MODEL.md preset name; returns 0,
 * or -1 for an unknown name. */
int truth_wing_preset(truth_wing *w, const char *name);

/* Q = q s_w b_w / I_w (s^-2) and b = f_c / I_w (s^-1). */
double truth_wing_Q(const truth_wing *w);
double truth_wing_b(const truth_wing *w);

/* l_ref = b_ref / (2 u_inf), b_ref = 2 tan(lambda0) sqrt(s_w / tan(lambda0)). */
double truth_wing_lref(const truth_wing *w);

/* Static breakdown locations at roll angle phi (eqs. 7-18), and alpha. */
typedef struct {
    double alpha, X_sr, X_sl;
} truth_static;
truth_static truth_static_breakdown(const truth_wing *w, double phi);

/* C_l of eq. (47) at roll angle phi, reduced roll rate p = l_ref phidot and
 * unsteady state x1. */
double truth_roll_coefficient(const truth_wing *w, double phi, double p, double x1);

/* a(t) = 1.65 / tan(alpha) at phi (eq. 24). */
double truth_unsteady_gain(const truth_wing *w, double phi);

#endif
