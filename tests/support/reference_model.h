/*
 * An independent transcription of docs/model.md in double precision with
 * the C library's functions, written apart from model/ and sharing none of
 * its code: the yardstick that the model library and rollsim are held to.
 * Forward Euler, as in MODEL.md's checkpoints; and a fine-step RK4 with a
 * servo torque and physical extra torques, for identification tests that
 * need data the model library did not make.
 */
#ifndef TESTS_REFERENCE_MODEL_H
#define TESTS_REFERENCE_MODEL_H

#include <stddef.h>

typedef struct {
    int order;        /* N of eq. (47) */
    double T;         /* s */
    double e[9];      /* physical coefficients */
} reference_preset;

/* The presets of MODEL.md by name; 0, or -1 for an unknown name. */
int reference_preset_get(const char *name, reference_preset *p);

/* Static breakdown locations at phi (eqs. 7-18). */
void reference_static(double phi, double *xs_r, double *xs_l);

/* Forward Euler from rest at phi0 with step dt over n steps: phi[k] and
 * phidot[k] for k = 0..n (n + 1 values each). 0, or -1 when T/dt is not
 * an integer or memory runs out. */
int reference_euler(const reference_preset *p, double phi0, double dt, size_t n, double *phi,
                    double *phidot);

/* The aerodynamic torque on the wing at rest at phi after a release from
 * rest (x1 = 0), N m. */
double reference_rest_torque(const reference_preset *p, double phi);

/* A rate reversal of reference_euler_friction: when and where, the
 * torque on the wing at rest there, and whether it stuck. */
typedef struct {
    double t_s;
    double phi_rad;
    double torque_Nm;
    int stuck;
} reference_reversal;

/*
 * reference_euler with bearing friction: -coulomb_Nm sign(phidot) while
 * moving; stick-slip with breakaway_Nm > 0 (docs/model.md): a rate that
 * passes through zero stops there when the torque on the wing at rest is
 * within the breakaway, and the wing stays (x1, x2 move on) until it is
 * exceeded. The first max_reversals reversals into reversals[] (may be
 * NULL), their count into *n_reversals (may be NULL).
 */
int reference_euler_friction(const reference_preset *p, double phi0, double dt, size_t n,
                             double coulomb_Nm, double breakaway_Nm, double *phi, double *phidot,
                             reference_reversal *reversals, size_t max_reversals,
                             size_t *n_reversals);

/* Extra torques of reference_rk4, as physics (N m, N m s^2). */
typedef struct {
    double quad_damping;  /* -c2 phidot |phidot| */
    double imbalance;     /* -m g d sin(phi + phase) */
    double imbalance_phase;
} reference_torques;

/*
 * Classical RK4 from rest at phi0 with step h over `per_sample` steps per
 * sample for n samples (phi[i] at t = i h per_sample), servo torque u[i]
 * (N m, may be NULL) held over sample i, the delayed rate linearly
 * interpolated between steps at the half step. T / h must be a whole
 * number >= 2. 0, or -1 when T / h is not whole or memory runs out.
 */
int reference_rk4(const reference_preset *p, const reference_torques *fx, double phi0, double h,
                  unsigned per_sample, const double *u, size_t n, double *phi);

#endif
