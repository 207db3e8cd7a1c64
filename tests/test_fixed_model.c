/*
 * The fixed-point model (model/fixed/) against the float64 model: from
 * every preset's release angle over 3 s at the firmware's 1 ms step, the
 * roll angle within 2 encoder counts and X_vb within 1e-3 (issue 7); the
 * evaluation against MODEL.md's reference values; validation shared with
 * the float model; saturation instead of overflow at the edges.
 */
#include <math.h>
#include <stdio.h>

#include "fixed/model_q.h"
#include "harness.h"
#include "test_fixed_reference.h"

#define DT_S 1e-3
#define STEPS 3000u /* 3 s */
/* Two counts of the 16384-count encoder, rad. */
#define PHI_TOL (2.0 * 2.0 * 3.14159265358979323846 / 16384.0)
#define XVB_TOL 1e-3

static model_q_state fixed;
/* The second pass runs every test with the geometry tabulated
 * (model_q_geometry_make) instead of computed. */
static bool tabulated;
static model_q_geometry geometry;

static void attach_geometry(model_q_consts *k)
{
    if (tabulated) {
        CHECK_EQ_INT(model_q_geometry_make(k, &geometry), MODEL_OK);
        CHECK(k->geometry == &geometry);
    }
}
static double ref_phi[STEPS], ref_xvb_r[STEPS], ref_xvb_l[STEPS];

static double from_q(q31_t x, int frac)
{
    return ldexp((double)x, -frac);
}

static void make_params(const fixed_ref_case *c, model_params *p)
{
    CHECK_EQ_INT(model_preset(c->preset, p), MODEL_OK);
    if (c->static_form) {
        p->form = MODEL_CL_STATIC;
        p->order = 3u;
        for (int i = 0; i < 4; ++i) {
            p->e[i] = (float)c->static_e[i];
        }
    }
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        *model_effect_field(&p->effects, i) = (float)c->effects[i];
    }
}

/* Largest deviation of the fixed-point run from the float64 run. */
typedef struct {
    double phi, xvb;
    uint32_t flags;
} deviation;

static deviation compare_runs(const fixed_ref_case *c, model_integrator integrator, double phi0)
{
    deviation dev = {0.0, 0.0, 0u};
    model_params p;
    make_params(c, &p);
    CHECK_EQ_INT(fixed_ref_trajectory_f64(c, DT_S, (int)integrator, phi0, STEPS, ref_phi,
                                          ref_xvb_r, ref_xvb_l),
                 MODEL_OK);
    CHECK_EQ_INT(model_q_init(&fixed, &p, DT_S, integrator, (float)phi0), MODEL_OK);
    attach_geometry(&fixed.k);
    for (uint32_t i = 0u; i < STEPS; ++i) {
        model_q_step(&fixed, 0);
        const double dphi = fabs(from_q(fixed.x.phi_q28, MODEL_Q_ANGLE_FRAC) - ref_phi[i]);
        const double dr = fabs(from_q(fixed.out.xvb_r_q27, MODEL_Q_X_FRAC) - ref_xvb_r[i]);
        const double dl = fabs(from_q(fixed.out.xvb_l_q27, MODEL_Q_X_FRAC) - ref_xvb_l[i]);
        dev.phi = dphi > dev.phi ? dphi : dev.phi;
        dev.xvb = dr > dev.xvb ? dr : dev.xvb;
        dev.xvb = dl > dev.xvb ? dl : dev.xvb;
        dev.flags |= fixed.out.flags;
    }
    printf("%s%-10s %s phi0 %+.2f: max |dphi| %.3g rad (%.3f counts), max |dX_vb| %.3g\n",
           tabulated ? "table " : "", c->preset, integrator == MODEL_INTEGRATOR_RK4 ? "RK4  " : "Euler", phi0, dev.phi,
           dev.phi * 16384.0 / (2.0 * 3.14159265358979323846), dev.xvb);
    return dev;
}

/* The release angles of the issue: -1.12 for the IC 1 presets, -0.89 for IC 2. */
static const struct {
    const char *preset;
    double phi0;
} releases[] = {
    {"linear_ic1", -1.12}, {"poly5_ic1", -1.12}, {"linear_ic2", -0.89}, {"poly5_ic2", -0.89}};

static void check_release(const fixed_ref_case *c, model_integrator integrator, double phi0)
{
    const deviation dev = compare_runs(c, integrator, phi0);
    CHECK(dev.phi <= PHI_TOL);
    CHECK(dev.xvb <= XVB_TOL);
    CHECK_EQ_INT(dev.flags, 0u);
}

static void test_presets_rk4_within_two_counts(void)
{
    for (unsigned i = 0u; i < sizeof releases / sizeof releases[0]; ++i) {
        const fixed_ref_case c = {.preset = releases[i].preset};
        check_release(&c, MODEL_INTEGRATOR_RK4, releases[i].phi0);
    }
}

static void test_presets_euler_within_two_counts(void)
{
    for (unsigned i = 0u; i < sizeof releases / sizeof releases[0]; ++i) {
        const fixed_ref_case c = {.preset = releases[i].preset};
        check_release(&c, MODEL_INTEGRATOR_EULER, releases[i].phi0);
    }
}

/* Released from the other side too: the model is not symmetric about 0
 * for the IC 2 presets (e0 != 0). */
static void test_presets_positive_release(void)
{
    for (unsigned i = 0u; i < sizeof releases / sizeof releases[0]; ++i) {
        const fixed_ref_case c = {.preset = releases[i].preset};
        check_release(&c, MODEL_INTEGRATOR_RK4, -releases[i].phi0);
    }
}

static void test_effects_within_two_counts(void)
{
    const fixed_ref_case c = {.preset = "poly5_ic1",
                              .effects = {[MODEL_EFFECT_ROW_coulomb_Nm] = 0.002,
                                          [MODEL_EFFECT_ROW_stiction_band_radps] = 0.05,
                                          [MODEL_EFFECT_ROW_quad_damping_Nms2] = 0.0004,
                                          [MODEL_EFFECT_ROW_imbalance_Nm] = 0.01,
                                          [MODEL_EFFECT_ROW_imbalance_phase_rad] = 7.0}};
    check_release(&c, MODEL_INTEGRATOR_RK4, -1.12);
}

/* Stick-slip: from -0.3 rad the wing sticks at 0.786 s (tests/test_stick_slip.c)
 * and stays; both integrators follow the float64 model through it. */
static void test_stick_slip_within_two_counts(void)
{
    const fixed_ref_case c = {.preset = "poly5_ic1",
                              .effects = {[MODEL_EFFECT_ROW_coulomb_Nm] = 0.1,
                                          [MODEL_EFFECT_ROW_breakaway_Nm] = 0.4}};
    check_release(&c, MODEL_INTEGRATOR_RK4, -0.3);
    CHECK(fixed.stuck);
    check_release(&c, MODEL_INTEGRATOR_EULER, -0.3);
    CHECK(fixed.stuck);
}

static void test_static_form_within_two_counts(void)
{
    const fixed_ref_case c = {
        .preset = "linear_ic1", .static_form = 1, .static_e = {1e-4, -9e-3, 2e-4, 1.5e-3}};
    check_release(&c, MODEL_INTEGRATOR_RK4, -1.0);
}

/* The constants of a preset at the 1 ms step. */
static void preset_consts(const char *preset, model_q_consts *k)
{
    model_params p;
    CHECK_EQ_INT(model_preset(preset, &p), MODEL_OK);
    CHECK_EQ_INT(model_q_consts_make(&p, DT_S, k), MODEL_OK);
    attach_geometry(k);
}

/* MODEL.md, "Reference values". */
static void test_evaluate_reference_values(void)
{
    model_q_consts k;
    model_q_eval ev;
    preset_consts("poly5_ic1", &k);
    model_q_evaluate(&k, 0, 0, 0, &ev);
    CHECK_NEAR(from_q(ev.xs_r_q27, 27), 0.642233, 2e-6);
    CHECK_NEAR(from_q(ev.xs_l_q27, 27), 0.642233, 2e-6);
    model_q_evaluate(&k, Q_LIT(0.3, 28), 0, 0, &ev);
    CHECK_NEAR(from_q(ev.alpha_q28, 28), 0.415856, 2e-6);
    CHECK_NEAR(from_q(ev.xs_r_q27, 27), 0.111159, 2e-6);
    CHECK_NEAR(from_q(ev.xs_l_q27, 27), 2.438318, 2e-6);
    model_q_evaluate(&k, Q_LIT(-0.5, 28), 0, 0, &ev);
    CHECK_NEAR(from_q(ev.xs_r_q27, 27), 3.359817, 2e-6);
    CHECK_NEAR(from_q(ev.xs_l_q27, 27), -0.126239, 2e-6);
}

/*
 * The float64 reference with the float parameters the fixed-point model
 * converts, and those constants in *k: a comparison then sees the
 * arithmetic, not the parameters' rounding.
 */
static fixed_ref_case float_params_case(const char *preset, model_q_consts *k)
{
    fixed_ref_case c = {.preset = preset, .given = 1};
    model_params p;
    make_params(&c, &p);
    const model_rig *r = &p.rig;
    const float rig[] = {r->lambda0_rad, r->sigma0_rad, r->dalpha_rad, r->b_w_m, r->s_w_m2,
                         r->u_inf_mps, r->rho_kgpm3, r->I_w_kgm2, r->f_c_kgm2ps, r->l_ref_s};
    for (int i = 0; i < 10; ++i) {
        c.rig[i] = (double)rig[i];
    }
    for (unsigned i = 0u; i < MODEL_MAX_COEFFS; ++i) {
        c.e[i] = (double)p.e[i];
    }
    CHECK_EQ_INT(model_q_consts_make(&p, DT_S, k), MODEL_OK);
    attach_geometry(k);
    return c;
}

/*
 * The evaluation over the flight envelope (|phi| <= 1.15, |phidot| <= 25,
 * |x1| <= 5e-3) against model_evaluate in double with the same (float)
 * parameters. The bounds are what the formats allow (model_q.h): angles
 * to about one Q3.28 LSB (4e-9); X to 5e-7, that angle error times
 * dX_s/dLambda ~ 100 where Lambda_r falls to 0.03 rad (phi = -1.15),
 * except near the branch point V = 0, where X_s has an infinite slope in V
 * and the rounding of V shows as its square root (1e-4 there); C_l to 2e-8.
 */
static void test_evaluate_against_float64(void)
{
    model_q_consts k;
    const fixed_ref_case c = float_params_case("poly5_ic1", &k);
    double worst_alpha = 0.0, worst_x = 0.0, worst_cl = 0.0;
    for (int i = -115; i <= 115; ++i) {
        for (int j = -2; j <= 2; ++j) {
            const double phi = 0.01 * i + 0.0013;
            const double phidot = 12.5 * j;
            const double x1 = 2.5e-3 * j;
            const q31_t phi_q = (q31_t)lround(ldexp(phi, 28));
            const q31_t phidot_q = (q31_t)lround(ldexp(phidot, 24));
            const q31_t x1_q = (q31_t)lround(ldexp(x1, 34));
            double ref[6];
            fixed_ref_evaluate_f64(&c, from_q(phi_q, 28), from_q(phidot_q, 24), from_q(x1_q, 34),
                                   ref);
            model_q_eval ev;
            model_q_evaluate(&k, phi_q, phidot_q, x1_q, &ev);
            const double da = fabs(from_q(ev.alpha_q28, 28) - ref[0]);
            const double dx = fmax(fabs(from_q(ev.xvb_r_q27, 27) - ref[3]),
                                   fabs(from_q(ev.xvb_l_q27, 27) - ref[4]));
            const double dcl = fabs(from_q(ev.cl_q29, 29) - ref[5]);
            const int near_branch = fabs(ref[1] - 2.0) < 0.05 || fabs(ref[2] - 2.0) < 0.05;
            worst_alpha = fmax(worst_alpha, da);
            worst_x = near_branch ? worst_x : fmax(worst_x, dx);
            worst_cl = near_branch ? worst_cl : fmax(worst_cl, dcl);
            CHECK_EQ_INT(ev.flags, 0u);
        }
    }
    printf("%sevaluate: worst |dalpha| %.3g, |dX_vb| %.3g, |dC_l| %.3g\n", tabulated ? "table " : "", worst_alpha, worst_x,
           worst_cl);
    CHECK(worst_alpha <= 2e-8);
    CHECK(worst_x <= 5e-7);
    CHECK(worst_cl <= 2e-8);
}

/*
 * Around the branch point of eqs. (17)/(18), X_s = 2 (V = 0, phi = -0.245
 * on the right side), X_s has an infinite slope in V: the rounding of V
 * (about 1e-9) shows as its square root over |A| ~ 0.1: 1e-4 measured.
 */
static void test_evaluate_at_branch_point(void)
{
    model_q_consts k;
    const fixed_ref_case c = float_params_case("poly5_ic1", &k);
    double lo = -0.3, hi = -0.2, ref[6];
    for (int i = 0; i < 60; ++i) { /* X_sr rises through 2 as phi falls */
        const double mid = 0.5 * (lo + hi);
        fixed_ref_evaluate_f64(&c, mid, 0.0, 0.0, ref);
        *(ref[1] > 2.0 ? &lo : &hi) = mid;
    }
    double worst = 0.0;
    for (int i = -200; i <= 200; ++i) {
        const q31_t phi_q = (q31_t)lround(ldexp(lo, 28)) + i;
        fixed_ref_evaluate_f64(&c, from_q(phi_q, 28), 0.0, 0.0, ref);
        model_q_eval ev;
        model_q_evaluate(&k, phi_q, 0, 0, &ev);
        worst = fmax(worst, fabs(from_q(ev.xs_r_q27, 27) - ref[1]));
    }
    printf("%sevaluate: worst |dX_s| %.3g within 200 LSB of the branch point phi = %.6f\n",
           tabulated ? "table " : "", worst, lo);
    CHECK(worst <= 3e-4);
}

/* The float model's validation, unchanged, and the fixed model's own
 * range checks. */
static void test_validation_shared(void)
{
    model_params p;
    CHECK_EQ_INT(model_preset("poly5_ic2", &p), MODEL_OK);
    CHECK_EQ_INT(model_q_init(&fixed, &p, 0.07, MODEL_INTEGRATOR_RK4, 0.0f), MODEL_EDELAY_CAPACITY);
    CHECK_EQ_INT(model_q_init(&fixed, &p, -1.0, MODEL_INTEGRATOR_RK4, 0.0f), MODEL_EDT);
    CHECK_EQ_INT(model_q_init(&fixed, &p, DT_S, (model_integrator)7, 0.0f), MODEL_EINTEGRATOR);
    CHECK_EQ_INT(model_q_init(&fixed, &p, DT_S, MODEL_INTEGRATOR_RK4, NAN), MODEL_ENONFINITE);
    CHECK_EQ_INT(model_q_init(&fixed, &p, DT_S, MODEL_INTEGRATOR_RK4, 9.0f), MODEL_Q_ERANGE);
    /* 0.12 s at 0.1 ms is 1200 samples: the float line holds them, the
     * fixed-point line (MODEL_Q_DELAY_CAPACITY) does not. */
    CHECK_EQ_INT(model_q_init(&fixed, &p, 1e-4, MODEL_INTEGRATOR_RK4, 0.0f),
                 1200u + 2u > MODEL_Q_DELAY_CAPACITY ? MODEL_EDELAY_CAPACITY : MODEL_OK);
    p.T_s = 0.0;
    CHECK_EQ_INT(model_q_init(&fixed, &p, DT_S, MODEL_INTEGRATOR_RK4, 0.0f), MODEL_ET_RANGE);
    CHECK_EQ_INT(model_preset("poly5_ic2", &p), MODEL_OK);
    p.rig.sigma0_rad = 1.55f; /* tan(sigma) = 13 does not fit Q3.28 */
    CHECK_EQ_INT(model_q_init(&fixed, &p, DT_S, MODEL_INTEGRATOR_RK4, 0.0f), MODEL_Q_ERANGE);
    CHECK_EQ_INT(model_preset("poly5_ic2", &p), MODEL_OK);
    p.e[3] = 1e9f; /* a coefficient beyond any 64-bit sum */
    CHECK_EQ_INT(model_q_init(&fixed, &p, DT_S, MODEL_INTEGRATOR_RK4, 0.0f), MODEL_Q_ERANGE);
}

/* Beyond the formats: saturated and flagged, never wrapped (UBSan checks
 * the arithmetic on the asan build). */
static void test_saturation_flagged(void)
{
    model_params p;
    model_q_consts k;
    model_q_eval ev;
    preset_consts("poly5_ic1", &k);
    CHECK_EQ_INT(model_preset("poly5_ic1", &p), MODEL_OK);
    /* phi = pi/2: tan(alpha) = 0, k_q and a infinite */
    model_q_evaluate(&k, Q_LIT(1.5707963267948966, 28), Q_LIT(20.0, 24), Q_LIT(0.01, 34), &ev);
    CHECK((ev.flags & MODEL_Q_FLAG_SATURATED) != 0u);
    /* phi = -1.5: X_sr = 35 leaves Q4.27 */
    model_q_evaluate(&k, Q_LIT(-1.5, 28), 0, 0, &ev);
    CHECK((ev.flags & MODEL_Q_FLAG_SATURATED) != 0u);
    CHECK_EQ_INT(ev.xs_r_q27, INT32_MAX);
    const q31_t extremes[] = {INT32_MIN, -1, 0, 1, INT32_MAX};
    for (unsigned i = 0u; i < 5u; ++i) {
        for (unsigned j = 0u; j < 5u; ++j) {
            model_q_evaluate(&k, extremes[i], extremes[j], extremes[(i + j) % 5u], &ev);
            CHECK(ev.cl_q29 >= INT32_MIN && ev.cl_q29 <= INT32_MAX);
        }
    }
    /* a full step from the edge of the state formats */
    CHECK_EQ_INT(model_q_init(&fixed, &p, DT_S, MODEL_INTEGRATOR_RK4, 1.5f), MODEL_OK);
    attach_geometry(&fixed.k);
    fixed.x.phidot_q24 = INT32_MAX;
    fixed.x.x1_q34 = INT32_MIN;
    model_q_step(&fixed, INT32_MAX);
    CHECK((fixed.out.flags & MODEL_Q_FLAG_SATURATED) != 0u);
}

static void test_envelope_flags(void)
{
    model_params p;
    model_q_consts k;
    model_q_eval ev;
    CHECK_EQ_INT(model_preset("poly5_ic1", &p), MODEL_OK);
    p.has_envelope = true;
    p.envelope_r = (model_range){-1.0f, 5.0f};
    p.envelope_l = (model_range){-1.0f, 5.0f};
    CHECK_EQ_INT(model_q_consts_make(&p, DT_S, &k), MODEL_OK);
    attach_geometry(&k);
    model_q_evaluate(&k, 0, 0, 0, &ev);
    CHECK_EQ_INT(ev.flags, 0u);
    model_q_evaluate(&k, Q_LIT(-1.1, 28), 0, 0, &ev); /* X_sr = 6.43 */
    CHECK_EQ_INT(ev.flags, MODEL_FLAG_ENVELOPE_R);
    model_q_evaluate(&k, Q_LIT(1.1, 28), 0, 0, &ev);
    CHECK_EQ_INT(ev.flags, MODEL_FLAG_ENVELOPE_L);
}

static void run_tests(void)
{
    RUN_TEST(test_presets_rk4_within_two_counts);
    RUN_TEST(test_presets_euler_within_two_counts);
    RUN_TEST(test_presets_positive_release);
    RUN_TEST(test_effects_within_two_counts);
    RUN_TEST(test_stick_slip_within_two_counts);
    RUN_TEST(test_static_form_within_two_counts);
    RUN_TEST(test_evaluate_reference_values);
    RUN_TEST(test_evaluate_against_float64);
    RUN_TEST(test_evaluate_at_branch_point);
    RUN_TEST(test_validation_shared);
    RUN_TEST(test_saturation_flagged);
    RUN_TEST(test_envelope_flags);
}

int main(void)
{
    run_tests();
    tabulated = true;
    run_tests();
    return harness_finish("test_fixed_model");
}
