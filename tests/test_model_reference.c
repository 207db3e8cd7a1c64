/*
 * The float32 model against MODEL.md's reference values and checkpoints,
 * against the independent double transcription in tests/support, and the
 * left/right symmetry of eq. (4).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "harness.h"
#include "model.h"
#include "support/reference_model.h"

static model_state state; /* large (the delay line): not on the stack */

static model_eval evaluate(const char *name, real_t phi, real_t phidot, real_t x1)
{
    static model_params p;
    model_eval ev;
    CHECK_EQ_INT(model_preset(name, &p), MODEL_OK);
    CHECK_EQ_INT(model_init(&state, &p, 0.001, MODEL_INTEGRATOR_EULER, 0.0f), MODEL_OK);
    model_evaluate(&p, state.k.tan_sigma, phi, phidot, x1, &ev);
    return ev;
}

/* MODEL.md, "Reference values": six decimals, float32 arithmetic. */
static void test_static_breakdown_reference_values(void)
{
    const double tol = 3e-6;
    model_eval ev = evaluate("poly5_ic1", 0.0f, 0.0f, 0.0f);
    CHECK_NEAR(ev.xs_r, 0.642233, tol);
    CHECK_NEAR(ev.xs_l, 0.642233, tol);
    ev = evaluate("poly5_ic1", 0.3f, 0.0f, 0.0f);
    CHECK_NEAR(ev.alpha_rad, 0.415856, tol);
    CHECK_NEAR(ev.xs_r, 0.111159, tol);
    CHECK_NEAR(ev.xs_l, 2.438318, tol);
    ev = evaluate("poly5_ic1", -0.5f, 0.0f, 0.0f);
    CHECK_NEAR(ev.xs_r, 3.359817, tol);
    CHECK_NEAR(ev.xs_l, -0.126239, tol);
}

/* Both branches of eqs. (17)/(18) against the independent transcription. */
static void test_static_breakdown_matches_independent(void)
{
    double worst = 0.0;
    for (int i = -140; i <= 140; ++i) {
        const double phi = 0.01 * i;
        double ref_r, ref_l;
        reference_static(phi, &ref_r, &ref_l);
        const model_eval ev = evaluate("poly5_ic1", (real_t)phi, 0.0f, 0.0f);
        const double err_r = fabs((double)ev.xs_r - ref_r) / (1.0 + fabs(ref_r));
        const double err_l = fabs((double)ev.xs_l - ref_l) / (1.0 + fabs(ref_l));
        worst = fmax(worst, fmax(err_r, err_l));
    }
    printf("static breakdown: float32 vs independent double, worst relative error %.2e\n", worst);
    CHECK(worst <= 1e-5);
}

static double max_checkpoint_error(const char *name, const double *expected)
{
    static model_params p;
    CHECK_EQ_INT(model_preset(name, &p), MODEL_OK);
    CHECK_EQ_INT(model_init(&state, &p, 0.0002, MODEL_INTEGRATOR_EULER, -1.12f), MODEL_OK);
    double worst = 0.0;
    for (int i = 0; i <= 30; ++i) {
        worst = fmax(worst, fabs((double)state.x.phi - expected[i]));
        for (int k = 0; k < 500; ++k) {
            model_step(&state, 0.0f);
        }
    }
    return worst;
}

/* MODEL.md, "Forward Euler, dt = 0.2 ms": phi at t = 0, 0.1, ..., 3.0 s. */
static void test_euler_checkpoints(void)
{
    static const double poly5_ic1[31] = {
        -1.1200, 0.7336,  0.0651,  -0.6597, 0.6440,  -0.2341, -0.1841, 0.3801,
        -0.3131, 0.0766,  0.1714,  -0.2078, 0.0283,  0.1273,  -0.1039, -0.0218,
        0.0862,  -0.0387, -0.0357, 0.0489,  -0.0053, -0.0306, 0.0223,  0.0075,
        -0.0200, 0.0070,  0.0096,  -0.0107, -0.0001, 0.0075,  -0.0045};
    static const double linear_ic1[31] = {
        -1.1200, 0.3262,  0.5762,  -0.6185, 0.0498,  0.3864,  -0.3325, -0.0116,
        0.2504,  -0.1538, -0.0872, 0.1543,  -0.0215, -0.0949, 0.0641,  0.0322,
        -0.0606, 0.0089,  0.0370,  -0.0251, -0.0126, 0.0236,  -0.0034, -0.0145,
        0.0097,  0.0050,  -0.0092, 0.0013,  0.0057,  -0.0038, -0.0020};
    const double e_poly = max_checkpoint_error("poly5_ic1", poly5_ic1);
    const double e_lin = max_checkpoint_error("linear_ic1", linear_ic1);
    printf("Euler 0.2 ms checkpoints: worst error poly5_ic1 %.2e rad, linear_ic1 %.2e rad\n",
           e_poly, e_lin);
    CHECK(e_poly <= 2e-3);
    CHECK(e_lin <= 2e-3);
}

/* Every step of float32 Euler at 0.2 ms against the independent double
 * Euler, for every preset from its paper release angle. */
static void test_euler_matches_independent_every_step(void)
{
    const char *names[] = {"linear_ic1", "linear_ic2", "poly5_ic1", "poly5_ic2"};
    const double phi0[] = {-1.12, -0.89, -1.12, -0.89};
    const size_t n = 15000;
    double *phi = malloc((n + 1) * sizeof *phi);
    double *phidot = malloc((n + 1) * sizeof *phidot);
    CHECK(phi != NULL && phidot != NULL);
    for (size_t j = 0; j < 4 && phi != NULL && phidot != NULL; ++j) {
        reference_preset ref;
        static model_params p;
        CHECK_EQ_INT(reference_preset_get(names[j], &ref), 0);
        CHECK_EQ_INT(reference_euler(&ref, phi0[j], 0.0002, n, phi, phidot), 0);
        CHECK_EQ_INT(model_preset(names[j], &p), MODEL_OK);
        CHECK_EQ_INT(model_init(&state, &p, 0.0002, MODEL_INTEGRATOR_EULER, (real_t)phi0[j]),
                     MODEL_OK);
        double worst = 0.0;
        for (size_t k = 0; k <= n; ++k) {
            worst = fmax(worst, fabs((double)state.x.phi - phi[k]));
            model_step(&state, 0.0f);
        }
        printf("%s: float32 model vs independent double Euler, worst %.2e rad over 3 s\n",
               names[j], worst);
        CHECK(worst <= 2e-3); /* issue 2's bound */
        CHECK(worst <= 1e-5); /* float32 rounding: 0.7-1.0e-6 rad measured */
    }
    free(phi);
    free(phidot);
}

/* Eq. (4): X_vbl(phi, phidot) = X_vbr(-phi, -phidot); the unsteady state
 * x1 is linear in the rate history, so it changes sign too. */
static void test_left_right_symmetry(void)
{
    double worst = 0.0;
    for (int i = -12; i <= 12; ++i) {
        for (int j = -6; j <= 6; ++j) {
            for (int m = -2; m <= 2; ++m) {
                const real_t phi = 0.1f * (real_t)i;
                const real_t phidot = 2.0f * (real_t)j;
                const real_t x1 = 0.0005f * (real_t)m;
                const model_eval a = evaluate("poly5_ic1", phi, phidot, x1);
                const model_eval b = evaluate("poly5_ic1", -phi, -phidot, -x1);
                worst = fmax(worst, fabs((double)(a.xvb_l - b.xvb_r)) /
                                        (1.0 + fabs((double)a.xvb_l)));
                worst = fmax(worst, fabs((double)(a.xvb_r - b.xvb_l)) /
                                        (1.0 + fabs((double)a.xvb_r)));
            }
        }
    }
    printf("symmetry eq. (4): worst relative mismatch %.2e\n", worst);
    CHECK(worst <= 1e-6);
}

/* With the symmetric coefficients only (e0 = 0), C_l is odd in the state. */
static void test_rolling_moment_is_odd(void)
{
    const double e0 = 0.0013e-5; /* poly5_ic1's e0 */
    for (int i = -10; i <= 10; ++i) {
        const real_t phi = 0.11f * (real_t)i;
        const model_eval a = evaluate("poly5_ic1", phi, 1.5f, 0.0002f);
        const model_eval b = evaluate("poly5_ic1", -phi, -1.5f, -0.0002f);
        CHECK_NEAR((double)a.cl - e0, -((double)b.cl - e0), 1e-6 * (1.0 + fabs((double)a.cl)));
    }
}

int main(void)
{
    RUN_TEST(test_static_breakdown_reference_values);
    RUN_TEST(test_static_breakdown_matches_independent);
    RUN_TEST(test_euler_checkpoints);
    RUN_TEST(test_euler_matches_independent_every_step);
    RUN_TEST(test_left_right_symmetry);
    RUN_TEST(test_rolling_moment_is_odd);
    return harness_finish("test_model_reference");
}
