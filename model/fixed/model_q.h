/*
 * The roll model of model.h in fixed point, for cores without an FPU
 * (Cortex-M3, M0+): the same equations, integrators and delay-line
 * semantics as model/aero.c and model/dynamics.c, in integer arithmetic.
 *
 * Selected at build time: a firmware for an FPU-less part links
 * the sources of model/fixed/ and calls model_q_* where the M4F build calls model_*.
 * The names differ because the state's numbers do (q31_t, not real_t), so
 * the host can link both and compare them. Everything that does not depend
 * on the number format is shared, not copied: the parameters stay a
 * model_params (float, from model/params.c: presets, parameter files,
 * identification), validated by model_params_validate(), and converted
 * once, at model_q_init(), into the constants below. Only init touches
 * floating point (soft-float on the M3); model_q_step and model_q_evaluate
 * are integer-only (tests/test_fixed_m3.sh checks the M3 call graph).
 *
 * Q formats (CMSIS-DSP names: q31_t in Qm.n, name suffix _qN = N
 * fractional bits; "in:out" for a load-time q_scale constant):
 *
 *   quantity                        format      range           LSB
 *   phi, alpha, d (outputs)         Q3.28       +-8 rad         3.7e-9 rad
 *   alpha, d, tangents (inside)     Q1.30       +-2             9.3e-10
 *   phidot                          Q7.24       +-128 rad/s     6.0e-8 rad/s
 *   x1, x2                               +-0.125         5.8e-11
 *   p = l_ref phidot, delay line    Q0.31       +-1             4.7e-10
 *   u, effect torques               Q7.24       +-128 N m       6.0e-8 N m
 *   sin, cos, cos alpha, cos d      Q1.30       +-2             9.3e-10
 *   1/tan(alpha)                    Q7.24       +-128
 *   k_q p                           Q4.27       +-16
 *   A, G, Gc, V over 5.11           q63_t Q61   +-4
 *   X_s, X_vb                       Q4.27       +-16            7.5e-9
 *   C_l Horner levels, sum          chosen at load (model_q_cl)
 *   C_l                             Q2.29       +-4             1.9e-9
 *   increments dt f(x) (RK4 k_i)    the format of their state
 *
 * Dynamic range of the rolling moment. The fifth-order C_l sums terms
 * e_{i+1} X^i of up to 0.3 (X_vbr reaches 7 at phi = -1.12) that cancel
 * to C_l ~ 0.01. Horner's level of X^k is kept five bits finer than the
 * level below it, and the finest format chosen at load in which no level
 * can overflow for any |X| < 16; the first level, whose rounding would
 * dominate, is 64 bits wide (model_q_cl).
 *
 * Dynamic range of X_s. With B = 4A the quadratic (17)/(18) reduces
 * exactly to X_s = 2 - sign(V) sqrt(|V| / |A|), V = G + A - Gc (D = 4 A V):
 * no cancellation between B and sqrt(|D|), no division of a difference
 * by a small A (Lambda_r -> 0 at phi = -1.1, where X_sr ~ 6.7). V and A
 * are kept in 64 bits, normalised, and X_s = |V| / sqrt(|V| |A|) rounded
 * once into Q4.27. Near V = 0 (X_s = 2, the branch point of eqs. 17/18)
 * the root of the rounding of V shows: about 5e-5 in X_s, over a few
 * steps per crossing.
 *
 * Supported domain: the validated parameters with tan(sigma) < 2 and each
 * converted constant inside its format (else MODEL_Q_ERANGE at init), and
 * states inside the table's ranges. A value that leaves its format is
 * saturated, never wrapped, and flagged MODEL_Q_FLAG_SATURATED (the bit of
 * MODEL_FLAG_NONFINITE: what a float result would be, a saturated one is).
 *
 * Per evaluation (model/fixed/aero_q.c, docs/fixed-point.md): with the
 * rig's geometry table (model_q_geometry_make) seven interpolations, two
 * reciprocal square roots and one reciprocal; without it one sincos (of
 * phi), two atans, four reciprocal square roots and one reciprocal; all
 * from tables and one Newton step (qmath.h); no division.
 *
 * Context: as model.h; reentrant on distinct states, no FPU needed, so the
 * control interrupt may call model_q_step without saving FPU state.
 */
#ifndef MODEL_FIXED_MODEL_Q_H
#define MODEL_FIXED_MODEL_Q_H

#include <stdbool.h>
#include <stdint.h>

#include "model.h"
#include "qformat.h"

/* Delay-line capacity in samples, a power of two: T = 0.25 s at 0.5 ms
 * needs 502, so the M3 board default fits in 4 kB of RAM. */
#ifndef MODEL_Q_DELAY_CAPACITY
#define MODEL_Q_DELAY_CAPACITY 1024u
#endif
_Static_assert((MODEL_Q_DELAY_CAPACITY & (MODEL_Q_DELAY_CAPACITY - 1u)) == 0u,
               "MODEL_Q_DELAY_CAPACITY must be a power of two");

/* A valid parameter set whose fixed-point constant does not fit its format
 * (table above); beside enum model_error. */
#define MODEL_Q_ERANGE (-32)
/* A non-zero effect the fixed-point model does not have (Q_NONE in
 * model/effects.def): refused rather than dropped. */
#define MODEL_Q_EUNSUPPORTED (-33)

/* Fractional bits of the API's formats. */
#define MODEL_Q_ANGLE_FRAC 28  /* phi, alpha, d: Q3.28 */
#define MODEL_Q_RATE_FRAC 24   /* phidot: Q7.24 */
#define MODEL_Q_VORTEX_FRAC 34 /* x1, x2 */
#define MODEL_Q_P_FRAC 31      /* reduced rate p */
#define MODEL_Q_TORQUE_FRAC 24 /* u: Q7.24 N m */
#define MODEL_Q_X_FRAC 27      /* X_s, X_vb: Q4.27 */
#define MODEL_Q_CL_FRAC 29     /* C_l: Q2.29 */

/* Bits of model_q_eval.flags: MODEL_FLAG_ENVELOPE_R/L as in model.h, and */
#define MODEL_Q_FLAG_SATURATED MODEL_FLAG_NONFINITE

typedef struct {
    q31_t alpha_q28;
    q31_t d_q28;
    q31_t xs_r_q27;
    q31_t xs_l_q27;
    q31_t xvb_r_q27;
    q31_t xvb_l_q27;
    q31_t cl_q29;
    uint32_t flags;
} model_q_eval;

typedef struct {
    q31_t x1_q34;
    q31_t x2_q34;
    q31_t phi_q28;
    q31_t phidot_q24;
} model_q_x;

typedef struct {
    q31_t sample_q31[MODEL_Q_DELAY_CAPACITY];
    uint32_t newest;
} model_q_delay_line;

/* The added effects (model_effects) converted, each as the q column of its
 * row of model/effects.def says; a zero factor (mantissa 0) is skipped. */
typedef struct {
    q_scale coulomb;       /* direction Q1.30 -> torque Q7.24 */
    q31_t band_q24;        /* stiction band; 0: a pure sign */
    q_scale inv_band;      /* phidot Q7.24 -> direction Q1.30 */
    q_scale quad;          /* phidot Q7.24 -> c_2 phidot Q7.24 */
    q_scale imbalance;     /* sin Q1.30 -> torque Q7.24 */
    q31_t imbalance_phase_q28; /* reduced to [-pi, pi] */
    q_scale breakaway;     /* stick-slip: 1 in Q1.30 -> torque Q7.24 */
} model_q_effects;

/*
 * The rig-only constants of the evaluation, as model_aero_prepare: eqs.
 * (12)-(16) all divided by 5.11 (X_s depends only on V / A), so that G
 * needs no multiplication.
 */
typedef struct {
    q31_t tan_sigma_q30;          /* |tan(sigma)| < 2 */
    q31_t lambda_g_q30;           /* lambda0 + 2.65/57.3 */
    q31_t a_sin_q31, a_cos_q33;   /* (1.1/5.11) sin(lambda0), cos(lambda0) */
    q31_t gc_cos_q31, gc_sin_q31; /* (0.8/5.11) cos, sin of 4 (lambda0 - Lambda_e) */
} model_q_aero;

/*
 * C_l = e0 (+ e1 phi) + x h(x) (left minus right), h by Horner: x is X_vb
 * (Q4.27) or, in the static form, phi (Q3.28). The level of the
 * coefficient of x^k is in Q(F + (32 - x_frac)(k - 1)), F the largest
 * with which no level can overflow for any x of the format; the sum is at
 * 2^-(F + x_frac), `shift` bits above C_l's Q2.29.
 */
typedef struct {
    model_cl_form form;
    uint32_t order;
    q63_t e0;                          /* e0 and half an LSB of C_l */
    q31_t e1;                          /* vortex form: times phi Q3.28 */
    q63_t first;                       /* coefficient of x^1 at 2^-(F + 32) */
    q31_t horner[MODEL_MAX_ORDER - 1]; /* coefficient of x^(i + 2) */
    uint32_t shift;
} model_q_cl;

/*
 * One row of dt f(x): sum_i m[i] v_i at 2^-shift, the terms as listed
 * (unused ones zero), with `round` = 2^(shift - 1) added once.
 */
typedef struct {
    q31_t m[3];
    uint32_t shift;
    q63_t round;
} model_q_row;

/* A row's sum (its rounding included), shifted down; from a shift of 32
 * on it cannot leave 32 bits, at 31 it is the high word and one bit. */
static inline q31_t model_q_row_value(const model_q_row *row, q63_t sum)
{
    if (row->shift >= 32u) {
        return (q31_t)(sum >> 32) >> (row->shift - 32u);
    }
    if (row->shift == 31u) {
        const q31_t high = (q31_t)(sum >> 32);
        if (high >= (1 << 30) || high < -(1 << 30)) {
            return high < 0 ? INT32_MIN : INT32_MAX;
        }
        return (q31_t)(((uint32_t)high << 1) | ((uint32_t)sum >> 31));
    }
    return q_sat(sum >> row->shift);
}

/* A one-term row applied to x. */
static inline q31_t model_q_row_apply1(const model_q_row *row, q31_t x)
{
    return model_q_row_value(row, q_mla64(row->round, x, row->m[0]));
}

/*
 * The rig's geometry as a function of phi alone, on the 512-point grid of
 * the sine table (node j at phi = 2 pi j / 512 in entry j + 2, two nodes
 * of wrap-around at each end): d, tan(alpha), and the right side's V (with
 * its slope per node) and A of model_q.h; the left side's are the right's
 * at -phi, alpha(phi) is -d(phi - pi/2). model_q_evaluate interpolates
 * them (V by the cubic Hermite of its values and slopes at the two nodes
 * around phi, the others by the cubic through the four nodes around phi)
 * instead of computing them (one sine/cosine pair, two atans, two
 * reciprocal square roots and some 25 products). Made by
 * model_q_geometry_make: 10,320 bytes, caller-owned.
 */
#define MODEL_Q_GEOMETRY_NODES 512u
#define MODEL_Q_GEOMETRY_ENTRIES (MODEL_Q_GEOMETRY_NODES + 4u)
typedef struct {
    q31_t d_q30;
    q31_t tan_alpha_q30;
    q31_t v_q31;       /* V_r, |V| < 1 */
    q31_t v_slope_q31; /* dV_r/dphi times the node spacing 2 pi/512 */
    q31_t a_q33;       /* A_r, |A| < 1/4 */
} model_q_geometry_node;

typedef struct {
    model_q_geometry_node entry[MODEL_Q_GEOMETRY_ENTRIES];
} model_q_geometry;

/* Everything derived from model_params and dt, converted once. */
typedef struct {
    model_q_aero aero;
    /* the table of the rig's geometry (model_q_geometry_make), or NULL:
     * model_q_evaluate computes it */
    const model_q_geometry *geometry;
    model_q_row lref;           /* phidot Q7.24 -> p Q0.31 */
    model_q_row quasi_per_rate; /* phidot Q7.24 -> 0.91 p Q0.31 (k_q p tan alpha) */
    model_q_cl cl;
    bool has_envelope;
    q31_t envelope_r_min_q27, envelope_r_max_q27;
    q31_t envelope_l_min_q27, envelope_l_max_q27;
    /* dynamics: each row of eq. (43) times dt, giving increments dt f(x) */
    model_q_row dt_x1;     /* x2 Q-3.34 -> dx1 */
    model_q_row dt_x2;     /* -x1, phidot Q7.24, p(t - T) Q0.31 -> dx2 */
    model_q_row dt_phi;    /* phidot -> dphi Q3.28 */
    model_q_row dt_phidot; /* C_l Q2.29, phidot, torque Q7.24 -> dphidot Q7.24 */
    /* the stick-slip test and the firmware's release dating: */
    q_scale dt_Q;          /* C_l Q2.29 -> phidot Q7.24: dt q s_w b_w / I_w */
    q_scale dt_inv_I;      /* torque Q7.24 -> phidot Q7.24: dt / I_w */
    bool effect_torque;    /* a TORQUE effect is non-zero: else model_q_effect_torque is 0 */
    uint32_t delay_steps;     /* T / dt = n + f (model_delay_split) */
    q31_t delay_fraction_q31; /* f in Q0.31 */
    model_q_effects effects;
} model_q_consts;

typedef struct {
    model_q_consts k;
    model_integrator integrator;
    model_q_x x;
    bool stuck;                /* stick-slip holds the wing (effects.def) */
    uint32_t step;             /* steps since model_q_init */
    model_q_eval out;          /* evaluation at x */
    model_q_delay_line history; /* p = l_ref phidot in Q0.31, one per step */
} model_q_state;

/*
 * Validate p (model_params_validate) and convert it for step dt_s into *k.
 * Returns 0, a negative enum model_error, MODEL_Q_ERANGE, or
 * MODEL_Q_EUNSUPPORTED. Uses floating point: call it at load time, not in
 * the control path.
 */
int model_q_consts_make(const model_params *p, double dt_s, model_q_consts *k);

/*
 * As model_init: convert p (not kept: the constants are copied into *s),
 * and start the release from rest at phi0_rad. Returns 0, a negative enum
 * model_error, MODEL_Q_ERANGE (phi0 outside Q3.28 too), or
 * MODEL_Q_EUNSUPPORTED; on error *s is
 * unusable. Uses floating point (load time).
 */
int model_q_init(model_q_state *s, const model_params *p, double dt_s,
                 model_integrator integrator, real_t phi0_rad);

/*
 * Start a release from rest at phi0_q28 with the constants *k (already
 * converted, e.g. by model_q_consts_make at load): history zero,
 * x1 = x2 = phidot = 0, s->out evaluated. Integer only, so the control
 * tick may start a shadow model without floating point. Returns 0 or
 * MODEL_EINTEGRATOR.
 */
int model_q_start(model_q_state *s, const model_q_consts *k, model_integrator integrator,
                  q31_t phi0_q28);

/* p(t - T) in Q0.31 at the start, middle and end of the step model_q_step
 * takes next, as its RK4 reads them (T between samples: linear). */
typedef struct {
    q31_t start_q31;
    q31_t half_q31;
    q31_t end_q31;
} model_q_delayed;
model_q_delayed model_q_delayed_rates(const model_q_state *s);

/* Advance one step dt with servo torque u_q24 (N m, Q7.24) held over the
 * step; s->out is the evaluation at the new state. Integer only. */
void model_q_step(model_q_state *s, q31_t u_q24);

/* The end of a step integrated elsewhere, on the delayed rates above (the
 * firmware's estimator): the state becomes *x, its reduced rate goes into
 * the history, the step is counted and s->out is the evaluation at x;
 * model_q_step ends so. Integer only. */
void model_q_step_to(model_q_state *s, const model_q_x *x);

/* The reduced rate p in the history `age` steps ago (0: the newest, at
 * the state's time), age < MODEL_Q_DELAY_CAPACITY: the samples a
 * look-ahead from the state reads (the firmware's predictor_q.h). Integer
 * only. */
q31_t model_q_history_at(const model_q_state *s, uint32_t age);

/*
 * Load-time conversions for code that keeps its own fixed-point constants
 * beside the model's (the rounding and range rules of model_q_consts_make):
 * value in Q(31-frac).frac, rounded to nearest, false when it does not fit
 * (*out saturated); and the q_scale multiplying a value with in_frac
 * fractional bits by `value` into out_frac fractional bits, false when
 * its mantissa cannot fit. Floating point: load time only.
 */
bool model_q_from_double(double value, int frac, q31_t *out);
bool model_q_scale_make(double value, int in_frac, int out_frac, q_scale *c);

/*
 * Tabulate the geometry of k's rig into *g (integer only, as many
 * operations as 516 evaluations) and attach it: k->geometry = g, copied
 * with *k by model_q_start, so *g must outlive every state started from
 * *k and must not change under them. Returns 0, or MODEL_Q_ERANGE (a
 * value outside its format in the table: k->geometry stays NULL, the
 * evaluation computes the geometry).
 */
int model_q_geometry_make(model_q_consts *k, model_q_geometry *g);

/* The aerodynamic evaluation at (phi, phidot, x1), as model_evaluate. */
void model_q_evaluate(const model_q_consts *k, q31_t phi_q28, q31_t phidot_q24, q31_t x1_q34,
                      model_q_eval *out);

/* C_l alone at (phi, phidot, x1): model_q_evaluate's cl_q29, the same
 * bits, without the other outputs and the flags (what an RK4 stage needs). */
q31_t model_q_rolling_moment(const model_q_consts *k, q31_t phi_q28, q31_t phidot_q24,
                             q31_t x1_q34);

/* The torque of the added effects at (phi, phidot), N m in Q7.24. */
q31_t model_q_effect_torque(const model_q_effects *fx, q31_t phi_q28, q31_t phidot_q24);

/* Stick-slip, as model_step: at the start of a release from rest the wing
 * is stuck when it can stick at all. Integer only. */
void model_q_stick_start(model_q_state *s);

/*
 * Stick-slip after model_q_step's integration from *before (s->out still
 * the evaluation there) with u_q24 held: a wing stuck and held gets phi and
 * phidot back; a rate that passed through zero sticks where the wing is
 * held. Integer only.
 */
void model_q_stick_slip(model_q_state *s, const model_q_x *before, q31_t u_q24);

#endif
