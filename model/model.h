/*
 * The explicit state-delayed roll model of Gordon, Pakmehr and Rabbath
 * (J. Aircraft 46(5), 2009), as fixed by docs/model.md.
 *
 * States: x1, x2 (unsteady vortex term, J_u = a x1), phi, phidot.
 * Input: servo torque u (N m).
 *
 * Everything lives in caller-owned memory: model_params (const, validated
 * once) and model_state (the states, the constants derived from the
 * parameters, and the delay line of the reduced roll rate). No globals, no
 * heap, no recursion: the same source runs on the board and on the host.
 *
 * Context: every function here is reentrant on distinct states and may run
 * in the control interrupt (the only place on the board that uses the FPU).
 */
#ifndef MODEL_MODEL_H
#define MODEL_MODEL_H

#include <stdbool.h>
#include <stdint.h>

#include "delay_line.h"
#include "real.h"

/* Highest polynomial order N of eq. (47) and eq. (50). */
#define MODEL_MAX_ORDER 7u
/* e_0 .. e_{N+1}. */
#define MODEL_MAX_COEFFS (MODEL_MAX_ORDER + 2u)
/* Longest delay T accepted by validation, s. */
#define MODEL_T_MAX_S 0.25

/* Negative error codes of model_params_validate() and model_init(). */
enum model_error {
    MODEL_OK = 0,
    MODEL_ENONFINITE = -1,      /* a parameter is NaN or infinite */
    MODEL_ET_RANGE = -2,        /* T <= 0 or T > MODEL_T_MAX_S */
    MODEL_EDT = -3,             /* dt <= 0 or not finite */
    MODEL_EDT_DIVIDE = -4,      /* T / dt is not an integer to 1e-9 relative */
    MODEL_EDELAY_CAPACITY = -5, /* T / dt + 2 samples do not fit the delay line,
                                   or T / dt < 2 (the RK4 half-step needs two) */
    MODEL_EORDER = -6,          /* N outside 1 .. MODEL_MAX_ORDER */
    MODEL_EFORM = -7,           /* unknown C_l structure */
    MODEL_ERIG = -8,            /* a rig constant outside its physical range */
    MODEL_EENVELOPE = -9,       /* envelope min > max */
    MODEL_EEFFECT = -10,        /* an added effect breaks its rule in effects.def
                                   (a sign, or a floor: breakaway >= coulomb) */
    MODEL_EINTEGRATOR = -11,    /* unknown integrator */
    MODEL_EPRESET = -12,        /* unknown preset name */
};

/* Which rolling-moment structure e[] belongs to. */
typedef enum {
    /* eq. (47): C_l = e0 + e1 phi + sum_{i=1..N} e_{i+1} (X_vbl^i - X_vbr^i);
     * N = 1 is the linear structure of eq. (44). */
    MODEL_CL_VORTEX = 0,
    /* eq. (50): C_l = e0 + sum_{i=1..N} e_i phi^i. */
    MODEL_CL_STATIC = 1,
} model_cl_form;

typedef enum {
    MODEL_INTEGRATOR_EULER = 0, /* the paper's forward Euler */
    MODEL_INTEGRATOR_RK4 = 1,   /* classical RK4, delayed rate interpolated */
} model_integrator;

/* Default integrator: RK4 reaches one encoder count at 1 ms where Euler
 * needs far below the paper's 0.2 ms (docs/model-library.md, "Integrators"). */
#define MODEL_INTEGRATOR_DEFAULT MODEL_INTEGRATOR_RK4

/* Rig constants of Table 2, and the reduced-rate length (MODEL.md dev. 1). */
typedef struct {
    real_t lambda0_rad;  /* leading-edge sweep complement, rad */
    real_t sigma0_rad;   /* sting angle, rad */
    real_t dalpha_rad;   /* flow angularity correction, rad */
    real_t b_w_m;        /* moment reference length, m */
    real_t s_w_m2;       /* wing area, m^2 */
    real_t u_inf_mps;    /* free-stream speed, m/s */
    real_t rho_kgpm3;    /* air density, kg/m^3 */
    real_t I_w_kgm2;     /* roll inertia, kg m^2 */
    real_t f_c_kgm2ps;   /* viscous bearing friction, kg m^2/s */
    real_t l_ref_s;      /* p = l_ref phidot (reduced roll rate), s */
} model_rig;

/* Closed range of a breakdown location seen during identification. */
typedef struct {
    real_t min;
    real_t max;
} model_range;

/*
 * Effects the paper's model lacks, found by residual tracing (host-sim
 * trace): one real_t per row of effects.def, which says what each is
 * (effect_table.h gives the rows as data). All zero is the paper's model.
 * Torques add to the roll equation; the measurement effects change only
 * what the encoder reports.
 */
typedef struct {
#define MODEL_EFFECT(field, unit, kind, sign, q) real_t field;
#include "effects.def"
#undef MODEL_EFFECT
} model_effects;

typedef struct {
    model_rig rig;
    model_cl_form form;
    uint32_t order;                 /* N */
    double T_s;                     /* delay T, s: double so that T / dt can
                                       be checked to 1e-9 */
    real_t e[MODEL_MAX_COEFFS];     /* physical coefficients (MODEL.md dev. 2) */
    bool has_envelope;              /* envelope_r/l were identified */
    model_range envelope_r;         /* X_vbr range of the identification data */
    model_range envelope_l;         /* X_vbl range */
    model_effects effects;
} model_params;

/* Bits of model_eval.flags. */
#define MODEL_FLAG_ENVELOPE_R (1u << 0) /* X_vbr outside envelope_r */
#define MODEL_FLAG_ENVELOPE_L (1u << 1) /* X_vbl outside envelope_l */
#define MODEL_FLAG_NONFINITE  (1u << 2) /* a state or output is NaN/inf */

/* The aerodynamic evaluation at one state. */
typedef struct {
    real_t alpha_rad; /* eq. (7) */
    real_t d_rad;     /* sweep change, Lambda_r = lambda0 + d */
    real_t xs_r;      /* static breakdown locations, eqs. (12)-(18) */
    real_t xs_l;
    real_t xvb_r;     /* eq. (41) */
    real_t xvb_l;     /* eq. (42) */
    real_t cl;        /* eq. (47) or (50) */
    uint32_t flags;   /* MODEL_FLAG_* */
} model_eval;

/*
 * Constants of the aerodynamic evaluation that depend on the rig only,
 * derived once by model_aero_prepare(), so that an evaluation needs no
 * transcendental function of a constant (docs/performance.md).
 */
typedef struct {
    real_t tan_sigma;      /* tan(sigma0 - dalpha) */
    real_t a_sin_lambda0;  /* (1.1 / 5.11) sin, cos of lambda0: sin(Lambda), */
    real_t a_cos_lambda0;  /*   Lambda = lambda0 +- d, by angle addition */
    real_t gc_cos;         /* (0.8 / 5.11) cos(4 (lambda0 - Lambda_e)), eqs. (13)-(14) */
    real_t gc_sin;         /* (0.8 / 5.11) sin(4 (lambda0 - Lambda_e)) */
    real_t lambda_g;       /* lambda0 + 2.65/57.3, eq. (16) */
    real_t quasi_per_rate; /* 0.91 l_ref: k_q p = quasi_per_rate phidot / tan(alpha) */
    real_t fast_phi_max;   /* |phi| up to which the table sine and the
                              arctangent without reduction apply (rmath.h);
                              -1 when |tan_sigma| > RM_ATAN_SMALL_MAX */
} model_aero_consts;

/* Constants derived once from the parameters and dt by model_init(). */
typedef struct {
    real_t dt;         /* s */
    real_t c;          /* pi / T, 1/s */
    real_t Q;          /* q s_w b_w / I_w, 1/s^2 */
    real_t b;          /* f_c / I_w, 1/s */
    real_t inv_I_w;    /* 1 / I_w */
    real_t tan_sigma;  /* tan(sigma0 - dalpha) */
    uint32_t delay_steps; /* n = round(T / dt) */
    model_aero_consts aero; /* for model_evaluate_prepared() */
    bool has_effect_torque; /* a torque effect is non-zero */
    real_t l_ref;           /* params->rig.l_ref_s, one load nearer */
    bool plain_euler;       /* Euler without effect torques: model_step's
                               fast path */
    bool sticks;            /* effects.breakaway_Nm > 0: stick-slip */
} model_consts;

/* The four states, in the paper's order. */
typedef struct {
    real_t x1;
    real_t x2;
    real_t phi;    /* x3, rad */
    real_t phidot; /* x4, rad/s */
} model_x;

typedef struct {
    const model_params *params;
    model_consts k;
    model_integrator integrator;
    model_x x;
    bool stuck;               /* stick-slip holds the wing (effects.def) */
    uint32_t step;            /* steps taken since model_init */
    model_eval out;           /* evaluation at x (kept current by every call) */
    model_delay_line history; /* reduced rate p = l_ref phidot, one per step */
} model_state;

/* Table 2 constants with l_ref from the geometry (MODEL.md dev. 1). */
void model_rig_default(model_rig *rig);

/*
 * Fill *p with the preset called name: "linear_ic1", "linear_ic2",
 * "poly5_ic1", "poly5_ic2". Returns 0, or MODEL_EPRESET for an unknown name.
 */
int model_preset(const char *name, model_params *p);

/* Name of preset i (0 .. 3), or NULL past the last. */
const char *model_preset_name(uint32_t i);

/* Check p for use at step dt_s: 0 or a negative enum model_error. */
int model_params_validate(const model_params *p, double dt_s);

/*
 * Validate p (kept by pointer: it must outlive s), derive the constants, and
 * start the release: phi = phi0, at rest since t = -infinity, so the delay
 * line is zero and x1 = x2 = 0. Returns 0 or a negative enum model_error,
 * in which case *s is left unusable.
 */
int model_init(model_state *s, const model_params *p, double dt_s, model_integrator integrator,
               real_t phi0);

/*
 * model_init in two halves, for a caller that validates once and starts
 * often (the firmware: the main loop prepares, the control tick starts).
 * model_prepare validates p at dt_s and derives the constants into *k;
 * returns 0 or a negative enum model_error. model_start starts the
 * release from constants model_prepare made for p and the same
 * integrator, phi0 finite: no validation, no double-precision arithmetic.
 */
int model_prepare(model_consts *k, const model_params *p, double dt_s, model_integrator integrator);
void model_start(model_state *s, const model_params *p, const model_consts *k,
                   model_integrator integrator, real_t phi0);

/* Advance one step dt with servo torque u_Nm held over the step; s->out is
 * the evaluation at the new state. */
void model_step(model_state *s, real_t u_Nm);

/*
 * The aerodynamic evaluation at (phi, phidot, x1) for parameters p with
 * tan(sigma) = tan_sigma (model_consts): X_s, X_vb, C_l and the flags.
 */
void model_evaluate(const model_params *p, real_t tan_sigma, real_t phi, real_t phidot, real_t x1,
                    model_eval *out);

/* Derive the rig-only constants of the evaluation; tan_sigma as above. */
void model_aero_prepare(const model_params *p, real_t tan_sigma, model_aero_consts *aero);

/*
 * model_evaluate() with the constants prepared once: the same result, bit
 * for bit, without recomputing them. The cheap form for every step
 * (s->k.aero of an initialised model_state).
 */
void model_evaluate_prepared(const model_params *p, const model_aero_consts *aero, real_t phi,
                             real_t phidot, real_t x1, model_eval *out);

/* The torque of the added effects at (phi, phidot), N m. */
real_t model_effect_torque(const model_effects *fx, real_t phi, real_t phidot);

/*
 * The state derivative at x, with delayed reduced rate p_delayed = p(t - T),
 * servo torque u_Nm, and ev = model_evaluate() at x.
 */
void model_derivative(const model_state *s, const model_x *x, real_t p_delayed, real_t u_Nm,
                      const model_eval *ev, model_x *dx);

/*
 * Stick-slip (effects.breakaway_Nm > 0): true when the wing at rest at phi,
 * with C_l = cl there and servo torque u_Nm, is held: the other torques
 * within the breakaway (compared as accelerations).
 */
bool model_stick_holds(const model_state *s, real_t phi, real_t cl, real_t u_Nm);

/*
 * After a step from *before of a model with stick-slip: a stuck wing that
 * stays held (stays, from model_stick_holds before the step) is put back
 * at rest; a moving one whose rate passed through zero and that is held at
 * its new angle sticks there. Returns true when the rate was set to zero.
 * model_step uses it; so does a caller that integrates the step itself
 * (host-sim/ident/sim.c, with the sensitivities).
 */
bool model_stick_settle(model_state *s, const model_x *before, bool stays, real_t u_Nm);

/* p(t - T) at the start, middle and end of one integration step. */
typedef struct {
    real_t start;
    real_t half;
    real_t end;
} model_delayed_rates;

/*
 * The reduced rate midway between the delay-line samples of ages age and
 * age - 1 (2 <= age, age + 1 < MODEL_DELAY_CAPACITY), interpolated as
 * model_step's RK4 does for its half step: the history before the release
 * is at rest, and no stencil straddles the release.
 */
real_t model_delayed_rate_midpoint(const model_state *s, uint32_t age);

/*
 * One classical RK4 step of length h from x (ev = the evaluation at x) with
 * the delayed rates p and torque u_Nm held; *out may be x. model_step and
 * the look-ahead both integrate with it.
 */
void model_rk4_advance(const model_state *s, const model_x *x, const model_eval *ev, real_t h,
                       const model_delayed_rates *p, real_t u_Nm, model_x *out);

#endif
