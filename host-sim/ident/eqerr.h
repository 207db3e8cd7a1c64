/*
 * Equation-error identification (the paper's section V): X_vb from the
 * measured angle through eqs. (2)-(3) with the reduced rate p = l_ref phidot
 * (MODEL.md deviation 1), the unsteady integral by trapezoidal quadrature
 * over the last T (evaluated by its recursion), C_l from eq. (40) with the
 * servo torque, the e_i by least squares at each T of a grid, and T where
 * the mean squared error is least.
 */
#ifndef HOST_SIM_IDENT_EQERR_H
#define HOST_SIM_IDENT_EQERR_H

#include <stddef.h>

#include "ident/linalg.h"
#include "ident/run.h"
#include "model.h"

#define EQERR_MAX_EXTRA 2u

/* Signals of one run that do not depend on T. */
typedef struct {
    const ident_run *run;
    double *phi;     /* smoothed angle */
    double *phidot;  /* rad/s */
    double *phiddot; /* rad/s^2 */
    double *cl;      /* eq. (40): (I_w phi'' + f_c phi' - u) / (q s_w b_w) */
    double *xvb0_r;  /* X_vbr and X_vbl without the unsteady term (x1 = 0) */
    double *xvb0_l;
    double *a_gain;  /* a = 1.65 / tan(alpha), eq. (23): X_vb moves by +-a x1 */
    size_t avg;      /* samples of the averaging window of the fit, 0: pointwise */
    size_t n_extra;  /* extra regressors appended after the e_i (candidate effects) */
    const double *extra[EQERR_MAX_EXTRA]; /* [n], in C_l units; owned by the caller */
} eqerr_signals;

/*
 * Derivatives with SG half-width `half` and C_l of run for rig. The fit
 * uses eq. (40) averaged over `avg` samples (eqerr.c says why), or
 * pointwise with phi'' when avg is 0. Returns 0 or -1.
 */
int eqerr_prepare(const ident_run *run, size_t half, size_t avg, const model_rig *rig,
                  eqerr_signals *sig);
void eqerr_signals_free(eqerr_signals *sig);

/* Recompute the T-independent part of X_vb after sig->phi was changed. */
void eqerr_refresh(eqerr_signals *sig, const model_rig *rig);

/*
 * x1[i] = dt_l_ref sum_{j=1..k-1} sin(pi j / k) phidot[i - j] (phidot = 0
 * before index 0): the unsteady state of eqs. (19-20) at T = k dt, by the
 * recursion of eq. (43) in O(n) (eqerr.c derives it). dt_l_ref = dt l_ref.
 */
void eqerr_unsteady_state(const double *phidot, size_t n, double dt_l_ref, size_t k, double *x1);

/* Number of e coefficients of a structure: N + 2 (vortex) or N + 1 (static). */
size_t eqerr_coeff_count(model_cl_form form, uint32_t order);

/*
 * Fit the e of `shape` (form, order, rig; T_s is the delay to use) over the
 * runs, with the extra regressors of sig (the same count in every run)
 * appended. On success fills fit (the e in fit->x, then the extra
 * coefficients) and writes the fitted e into
 * shape->e and the X_vb range seen into shape->envelope_* (has_envelope).
 * Returns 0 or a negative enum ls_error.
 */
int eqerr_fit(const eqerr_signals *sig, size_t n_runs, model_params *shape, ls_result *fit);

/*
 * Only the sum of squared errors of eqerr_fit at shape's T (a sweep point):
 * the same to about 1e-12 of itself, for a fraction of the work. x holds
 * the coefficients to start from (zeros will do; the solution at a nearby T
 * saves a pass over the rows) and gets the solution. shape->e is left
 * alone; shape's envelope is overwritten. Returns 0 or a negative enum
 * ls_error.
 */
int eqerr_sse(const eqerr_signals *sig, size_t n_runs, model_params *shape, double *x,
              double *sse);

/* C_l residual (measured minus fitted) of one run at shape's T and e, into
 * res[run->n]; returns the largest |residual|. */
double eqerr_residual(const eqerr_signals *sig, const model_params *shape, double *res);

/* One point of the T sweep. */
typedef struct {
    double T_s;
    double mse;  /* NAN when the fit failed at that T */
} eqerr_sweep_point;

/*
 * Sweep T over [t_min, t_max] in steps of t_step (each a whole number of
 * sample steps; the caller checks), store the curve in sweep[] (capacity
 * max_points; *n_points set) and leave the best fit in shape and fit.
 * Returns 0 or a negative enum ls_error.
 */
int eqerr_sweep(const eqerr_signals *sig, size_t n_runs, double t_min, double t_step, double t_max,
                model_params *shape, ls_result *fit, eqerr_sweep_point *sweep, size_t max_points,
                size_t *n_points);

#endif
