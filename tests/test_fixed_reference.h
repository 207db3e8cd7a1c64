/*
 * The float64 model as a reference for the fixed-point tests. The
 * functions are compiled with -DMODEL_REAL_DOUBLE (test_fixed_model_F64_SRCS),
 * hence their _f64 suffix; the interface uses only plain C types, so the
 * test itself can include model.h in float.
 */
#ifndef TESTS_TEST_FIXED_REFERENCE_H
#define TESTS_TEST_FIXED_REFERENCE_H

#include <stdint.h>

#include "effect_table.h"

/* A parameter set: a preset with optional changes. */
typedef struct {
    const char *preset;
    int static_form;    /* 1: eq. (50) with e0 .. e3 below instead of the preset's */
    double static_e[4];
    double effects[MODEL_EFFECT_COUNT]; /* by row of model/effects.def */
    /* 1: the rig constants (model_rig's order) and e[] below instead of the
     * preset's, e.g. the float values the fixed-point model converts, so
     * that a comparison sees the arithmetic and not the parameters' rounding */
    int given;
    double rig[10];
    double e[9];
} fixed_ref_case;

/* Run the float64 model from phi0 for `steps` steps of dt (integrator as
 * model_integrator), u = 0, recording phi, X_vbr, X_vbl after each step.
 * Returns model_init's result. */
int fixed_ref_trajectory_f64(const fixed_ref_case *c, double dt_s, int integrator, double phi0,
                             uint32_t steps, double *phi, double *xvb_r, double *xvb_l);

/* model_evaluate at (phi, phidot, x1): alpha, X_sr, X_sl, X_vbr, X_vbl, C_l. */
void fixed_ref_evaluate_f64(const fixed_ref_case *c, double phi, double phidot, double x1,
                            double out[6]);

/* The float64 model as a plant under torque: start from rest at phi0
 * (model_init's result), then one step of dt with torque_Nm held,
 * returning the new phi. Uses the same state as fixed_ref_trajectory. */
int fixed_ref_plant_start_f64(const fixed_ref_case *c, double dt_s, double phi0);
double fixed_ref_plant_step_f64(double torque_Nm);
/* The plant's state now: x1, x2, phi, phidot. */
void fixed_ref_plant_state_f64(double x[4]);

#endif
