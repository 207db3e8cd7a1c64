/* The candidate effects (candidates.h): one row of the table per effect. */
#include "ident/candidates.h"

#include "effect_table.h"

#include <math.h>
#include <string.h>

static void nonnegative(double *theta)
{
    theta[0] = theta[0] > 0.0 ? theta[0] : 0.0;
}

static void coulomb_apply(const double *theta, double stiction_band, model_effects *fx)
{
    fx->coulomb_Nm = (real_t)theta[0];
    fx->stiction_band_radps = (real_t)stiction_band;
}

static void coulomb_unit(size_t j, double stiction_band, model_effects *unit)
{
    (void)j;
    coulomb_apply((const double[]){1.0}, stiction_band, unit);
}

static void quadratic_apply(const double *theta, double stiction_band, model_effects *fx)
{
    (void)stiction_band;
    fx->quad_damping_Nms2 = (real_t)theta[0];
}

static void quadratic_unit(size_t j, double stiction_band, model_effects *unit)
{
    (void)j;
    quadratic_apply((const double[]){1.0}, stiction_band, unit);
}

/* -(A sin phi + B cos phi): linear in theta = (A, B), so the fit is smooth
 * through zero size, where the phase is undefined. */
static void imbalance_apply(const double *theta, double stiction_band, model_effects *fx)
{
    (void)stiction_band;
    fx->imbalance_Nm = (real_t)hypot(theta[0], theta[1]);
    fx->imbalance_phase_rad = (real_t)atan2(theta[1], theta[0]);
}

static void imbalance_unit(size_t j, double stiction_band, model_effects *unit)
{
    const double theta[2] = {j == 0u ? 1.0 : 0.0, j == 0u ? 0.0 : 1.0};
    imbalance_apply(theta, stiction_band, unit);
}

static void imbalance_values(const double *theta, const double *cov, double *value, double *se)
{
    const double A = theta[0], B = theta[1];
    const double r2 = A * A + B * B;
    const double r = sqrt(r2);
    value[0] = r;
    value[1] = atan2(B, A);
    if (!(r > 0.0)) {
        se[0] = se[1] = NAN;
        return;
    }
    /* Gradients of r and of the phase with respect to (A, B). */
    const double gr[2] = {A / r, B / r};
    const double gp[2] = {-B / r2, A / r2};
    double vr = 0.0, vp = 0.0;
    for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
            vr += gr[i] * cov[i * 2 + j] * gr[j];
            vp += gp[i] * cov[i * 2 + j] * gp[j];
        }
    }
    se[0] = sqrt(vr);
    se[1] = sqrt(vp);
}

static void offset_apply(const double *theta, double stiction_band, model_effects *fx)
{
    (void)stiction_band;
    fx->encoder_offset_rad = (real_t)theta[0];
}

/* measured = phi + delta: the wing was at measured - delta. */
static void offset_view(const double *theta, const ident_run *in, double *phi_buf, ident_run *out)
{
    *out = *in;
    for (size_t i = 0; i < in->n; ++i) {
        phi_buf[i] = in->phi[i] - theta[0];
    }
    out->phi = phi_buf;
}

static void delay_apply(const double *theta, double stiction_band, model_effects *fx)
{
    (void)stiction_band;
    fx->measurement_delay_s = (real_t)theta[0];
}

/* measured = phi(t - tau): the wing's angle at sample i is the measured one
 * at i + k, k the nearest whole number of samples; the servo torque moves
 * with it so that both stay at the wing's time. */
static void delay_view(const double *theta, const ident_run *in, double *phi_buf, ident_run *out)
{
    (void)phi_buf;
    *out = *in;
    const double k = floor(theta[0] / in->dt + 0.5);
    const size_t shift = k > 0.0 ? (size_t)k : 0u;
    out->phi += shift;
    out->u += shift;
    out->n -= shift < in->n ? shift : in->n;
}

/* Stick-slip: theta = (T_c, T_B), the running friction a pure sign. */
static void stick_apply(const double *theta, double stiction_band, model_effects *fx)
{
    (void)stiction_band;
    fx->coulomb_Nm = (real_t)theta[0];
    fx->stiction_band_radps = 0.0f;
    fx->breakaway_Nm = (real_t)theta[1];
}

/* T_c >= 0 and T_B >= T_c: a wing at rest holds at least what it meets moving. */
static void stick_project(double *theta)
{
    nonnegative(theta);
    theta[1] = theta[1] > theta[0] ? theta[1] : theta[0];
}

/* While moving, the running friction: the regressor of eq. (40). */
static void stick_unit(size_t j, double stiction_band, model_effects *unit)
{
    (void)j;
    (void)stiction_band;
    coulomb_apply((const double[]){1.0}, 0.0, unit);
}

static void stick_from_regressors(const double *coef, double *theta)
{
    theta[0] = coef[0];
    theta[1] = coef[0];
}

/* The running torque T_c is fitted by output error (ident/sim.c's
 * sensitivities hold a stuck wing's angle; the instants of sticking and
 * breaking away, which move with it, are left out); the breakaway is held,
 * its cost a staircase without a useful derivative (trace.c's scan_held).
 * Both start from trials: without a smooth Coulomb fit of the same step,
 * from the equation-error start, T_c at 1 to 2.5 times it (the pure-sign
 * regressor of eq. 40 sees the stuck intervals as friction at rest and
 * comes out low: 0.014 N m for a true 0.03), the breakaway from equal to
 * T_c (the wing sticks only where the torque at rest is within it) to three
 * times it; then the breakaway is scanned in the fitted model. */
#define STICK_SCALES 4u
#define STICK_RATIOS 4u

static void stick_trial(size_t k, double *theta)
{
    static const double scale[STICK_SCALES] = {1.0, 1.5, 2.0, 2.5};
    static const double ratio[STICK_RATIOS] = {1.0, 1.5, 2.0, 3.0};
    theta[0] *= scale[k / STICK_RATIOS];
    theta[1] = ratio[k % STICK_RATIOS] * theta[0];
}

/*
 * Plausible sizes. A bearing, an imbalance or a rate-squared damping torque
 * that rivals the aerodynamic torque (a tenth of its largest value) would
 * change the rig's motion at sight and is not a small added effect of the
 * paper's model: a fit that wants one is more likely trading it against the
 * e_i. An encoder zero off by more than 0.1 rad (5.7 deg) is seen by eye on
 * the wing; a logging delay beyond 25 ms means a broken logger, not a
 * property to model.
 */
#define TORQUE_SHARE_MAX 0.1

static const candidate_info library[CANDIDATE_COUNT] = {
    [CANDIDATE_COULOMB] = {
        .name = "coulomb_friction",
        .what = "constant bearing torque opposing the motion, -T_c sign(phi')",
        .n_params = 1u, .scale = {0.1, 0.0}, .value_name = {"coulomb_Nm", NULL},
        .plausibility = PLAUSIBLE_TORQUE_SHARE, .plausible = TORQUE_SHARE_MAX,
        .n_regressors = 1u, .apply = coulomb_apply, .project = nonnegative,
        .unit_torque = coulomb_unit,
    },
    [CANDIDATE_QUADRATIC] = {
        .name = "quadratic_damping",
        .what = "damping torque growing with the square of the rate, -c_2 phi'|phi'|",
        .n_params = 1u, .scale = {0.01, 0.0}, .value_name = {"quad_damping_Nms2", NULL},
        .plausibility = PLAUSIBLE_TORQUE_SHARE, .plausible = TORQUE_SHARE_MAX,
        .n_regressors = 1u, .apply = quadratic_apply, .project = nonnegative,
        .unit_torque = quadratic_unit,
    },
    [CANDIDATE_IMBALANCE] = {
        .name = "gravity_imbalance",
        .what = "off-axis centre of mass, -m g d sin(phi + phi_0)",
        .n_params = 2u, .scale = {0.1, 0.1},
        .value_name = {"imbalance_Nm", "imbalance_phase_rad"},
        .plausibility = PLAUSIBLE_TORQUE_SHARE, .plausible = TORQUE_SHARE_MAX,
        .n_regressors = 2u, .apply = imbalance_apply, .unit_torque = imbalance_unit,
        .values = imbalance_values,
    },
    [CANDIDATE_OFFSET] = {
        .name = "encoder_offset",
        .what = "the encoder's zero is off: measured = phi + delta",
        .n_params = 1u, .scale = {0.01, 0.0}, .value_name = {"encoder_offset_rad", NULL},
        .plausibility = PLAUSIBLE_ABS_VALUE, .plausible = 0.1,
        .grid_lo = -0.05, .grid_step = 0.0025, .grid_hi = 0.05,
        .apply = offset_apply, .view = offset_view,
    },
    [CANDIDATE_DELAY] = {
        .name = "measurement_delay",
        .what = "the angle arrives late: measured = phi(t - tau)",
        .n_params = 1u, .scale = {0.01, 0.0}, .value_name = {"measurement_delay_s", NULL},
        .plausibility = PLAUSIBLE_ABS_VALUE, .plausible = 0.025,
        .grid_lo = 0.0, .grid_step = 0.001, .grid_hi = 0.025,
        .apply = delay_apply, .project = nonnegative, .view = delay_view,
    },
    [CANDIDATE_STICK_SLIP] = {
        .name = "stick_slip_friction",
        .what = "bearing friction -T_c sign(phi') that holds the wing at a rate reversal while the "
                "other torques stay within the breakaway T_B",
        .n_params = 2u, .scale = {0.1, 0.1}, .value_name = {"coulomb_Nm", "breakaway_Nm"},
        .plausibility = PLAUSIBLE_TORQUE_SHARE, .plausible = TORQUE_SHARE_MAX,
        .n_regressors = 1u, .apply = stick_apply, .project = stick_project,
        .unit_torque = stick_unit,
        .from_regressors = stick_from_regressors, .held = {false, true},
        .n_trials = STICK_SCALES * STICK_RATIOS,
        .trial = stick_trial,
        /* The running torque the smooth Coulomb's; the breakaway scanned
         * from it to four times it (the trials' ratios reach three). */
        .overlap_start = {1.0, 2.0},
    },
};

const candidate_info *candidate_get(candidate_kind kind)
{
    return kind < CANDIDATE_COUNT ? &library[kind] : NULL;
}

candidate_kind candidate_by_name(const char *name)
{
    for (int k = 0; k < CANDIDATE_COUNT; ++k) {
        if (strcmp(name, library[k].name) == 0) {
            return (candidate_kind)k;
        }
    }
    return CANDIDATE_NONE;
}

void candidate_project(candidate_kind kind, double *theta)
{
    if (library[kind].project != NULL) {
        library[kind].project(theta);
    }
}

bool candidate_at_bound(candidate_kind kind, const double *theta)
{
    return library[kind].project != NULL && !(theta[0] > 0.0);
}

void candidate_apply(candidate_kind kind, const double *theta, double stiction_band,
                     model_effects *fx)
{
    double t[CANDIDATE_MAX_PARAMS] = {0.0, 0.0};
    memcpy(t, theta, library[kind].n_params * sizeof *t);
    candidate_project(kind, t);
    library[kind].apply(t, stiction_band, fx);
}

size_t candidate_value_count(candidate_kind kind)
{
    return kind < CANDIDATE_COUNT ? library[kind].n_params : 0u;
}

const char *candidate_value_name(candidate_kind kind, size_t i)
{
    return kind < CANDIDATE_COUNT && i < CANDIDATE_MAX_PARAMS ? library[kind].value_name[i] : NULL;
}

void candidate_values(candidate_kind kind, const double *theta, const double *cov, double *value,
                      double *se)
{
    const candidate_info *c = &library[kind];
    if (c->values != NULL) {
        c->values(theta, cov, value, se);
        return;
    }
    double t[CANDIDATE_MAX_PARAMS] = {0.0, 0.0};
    memcpy(t, theta, c->n_params * sizeof *t);
    candidate_project(kind, t);
    for (size_t j = 0; j < c->n_params; ++j) {
        value[j] = t[j];
        se[j] = sqrt(cov[j * c->n_params + j]);
    }
}

bool candidate_overlaps(candidate_kind a, candidate_kind b)
{
    const double unit[CANDIDATE_MAX_PARAMS] = {1.0, 1.0};
    model_effects fa, fb;
    memset(&fa, 0, sizeof fa);
    memset(&fb, 0, sizeof fb);
    candidate_apply(a, unit, 1.0, &fa);
    candidate_apply(b, unit, 1.0, &fb);
    for (size_t row = 0; row < MODEL_EFFECT_COUNT; ++row) {
        if (*model_effect_field(&fa, row) != 0.0f && *model_effect_field(&fb, row) != 0.0f) {
            return true;
        }
    }
    return false;
}
