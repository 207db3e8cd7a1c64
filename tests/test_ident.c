/*
 * Identification numerics on synthetic releases: the equation-error fit
 * recovers T and the e_i of the presets from quantized angles, the
 * identification integrator is within an encoder count, output error
 * brings the simulated angle to the quantization floor, the measurement
 * effects, the candidates' parametrisation, and the residual statistics.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "ident/candidates.h"
#include "ident/eqerr.h"
#include "ident/outerr.h"
#include "ident/residual.h"
#include "ident/sim.h"
#include "ident/smooth.h"
#include "measurement.h"

#define PI 3.14159265358979323846
#define N_SAMPLES 3001u
#define DT 0.001
#define QUANTUM (2.0 * PI / 16384.0)

typedef struct {
    double phi[2][N_SAMPLES];
    double u[N_SAMPLES];
    ident_run runs[2];
} releases;

/* Two releases of preset p simulated at 0.1 ms, sampled at 1 kHz and
 * quantized to 16384 counts per revolution, like rollsim synth. */
static void make_releases(const model_params *p, releases *r)
{
    const double phi0[2] = {-1.12, 1.02};
    memset(r->u, 0, sizeof r->u);
    for (int k = 0; k < 2; ++k) {
        CHECK_EQ_INT(ident_simulate(p, phi0[k], NULL, N_SAMPLES, DT, 10u, r->phi[k]), 0);
        for (size_t i = 0; i < N_SAMPLES; ++i) {
            r->phi[k][i] = round(r->phi[k][i] / QUANTUM) * QUANTUM;
        }
        r->runs[k] = (ident_run){"synthetic", N_SAMPLES, DT, r->phi[k], r->u, QUANTUM};
    }
}

/* Equation error on the two releases: T, e and the fit itself. */
static void fit_preset(const char *name, model_params *truth, model_params *shape, ls_result *fit)
{
    static releases r;
    CHECK_EQ_INT(model_preset(name, truth), 0);
    make_releases(truth, &r);
    const size_t half = sg_choose_half(QUANTUM / sqrt(12.0), 5.0, DT);
    eqerr_signals sig[2];
    for (int k = 0; k < 2; ++k) {
        CHECK_EQ_INT(eqerr_prepare(&r.runs[k], half, 50u, &truth->rig, &sig[k]), 0);
    }
    *shape = *truth;
    memset(shape->e, 0, sizeof shape->e);
    eqerr_sweep_point sweep[200];
    size_t n_points = 0;
    CHECK_EQ_INT(eqerr_sweep(sig, 2, 0.05, 0.001, 0.2, shape, fit, sweep, 200, &n_points), 0);
    CHECK_EQ_INT(n_points, 151);
    /* Each T is the decimal of the grid, 0.05 + k 0.001 s written with
     * three decimals, not its sum's binary rounding (on main T = 0.107 was
     * 0.10700000000000001 and went so into params_after.txt). */
    for (size_t k = 0; k < n_points; ++k) {
        char text[16];
        snprintf(text, sizeof text, "%.3f", 0.05 + 0.001 * (double)k);
        if (!CHECK(sweep[k].T_s == strtod(text, NULL))) {
            fprintf(stderr, "  grid point %zu: %.17g\n", k, sweep[k].T_s);
            break;
        }
    }
    for (int k = 0; k < 2; ++k) {
        eqerr_signals_free(&sig[k]);
    }
}

static void check_coefficients(const model_params *truth, const ls_result *fit, double rel,
                               double abs_floor)
{
    for (size_t j = 0; j < fit->p; ++j) {
        const double want = (double)truth->e[j];
        CHECK_NEAR(fit->x[j], want, fmax(rel * fabs(want), abs_floor));
    }
}

/* T within 0.01 s and every e_i within rel of the table (or 1e-6 in C_l
 * where the table's value is zero to the fit's resolution, e0 of IC 1). */
static void check_preset(const char *name, double rel)
{
    model_params truth, shape;
    ls_result fit;
    fit_preset(name, &truth, &shape, &fit);
    CHECK_NEAR(shape.T_s, truth.T_s, 0.01);
    check_coefficients(&truth, &fit, rel, 1e-6);
    CHECK(fit.cond > 1.0 && fit.cond < 1e5);
    CHECK(shape.has_envelope && shape.envelope_r.max > shape.envelope_r.min);
}

static void test_eqerr_poly5_ic1(void) { check_preset("poly5_ic1", 0.10); }
static void test_eqerr_poly5_ic2(void) { check_preset("poly5_ic2", 0.10); }
static void test_eqerr_linear_ic1(void) { check_preset("linear_ic1", 0.01); }

/*
 * The unsteady state by recursion equals the trapezoidal convolution it
 * replaces, sum_{j=1..k-1} sin(pi j / k) phidot[i - j] dt l_ref, evaluated
 * here term by term, on a roll-rate trace with a release step, an
 * oscillation and decay; from the shortest window to one longer than the
 * run. Rounding grows like n ulp: 1e-12 of the largest |x1| is ~100 times
 * the observed error, and a wrong sign, rotation or window index gives an
 * error of the order of x1 itself.
 */
static void test_unsteady_recursion_equals_convolution(void)
{
    enum { N = 3001 };
    static double rate[N], x1[N];
    const double dt_l_ref = DT * 0.0031823115;
    for (size_t i = 0; i < N; ++i) {
        const double t = (double)i * DT;
        rate[i] = 4.0 * exp(-0.9 * t) * cos(2.0 * PI * 1.3 * t) + 0.3 * sin(2.0 * PI * 9.0 * t);
    }
    const size_t windows[] = {0u, 1u, 2u, 3u, 50u, 110u, 200u, N + 40u};
    for (size_t w = 0; w < sizeof windows / sizeof windows[0]; ++w) {
        const size_t k = windows[w];
        eqerr_unsteady_state(rate, N, dt_l_ref, k, x1);
        double worst = 0.0, largest = 0.0;
        for (size_t i = 0; i < N; ++i) {
            double direct = 0.0;
            for (size_t j = 1; j < k && j <= i; ++j) {
                direct += dt_l_ref * sin(PI * (double)j / (double)k) * rate[i - j];
            }
            worst = fmax(worst, fabs(x1[i] - direct));
            largest = fmax(largest, fabs(direct));
        }
        CHECK(worst <= 1e-12 * largest || (k < 2u && worst == 0.0));
        CHECK(k < 2u || largest > dt_l_ref);
    }
}

/* The identification simulates at the 1 ms log step: RK4 there must stay
 * within one encoder count of the 0.1 ms truth over the whole release. */
static void test_identification_step_within_one_count(void)
{
    model_params p;
    CHECK_EQ_INT(model_preset("poly5_ic1", &p), 0);
    static double fine[N_SAMPLES], coarse[N_SAMPLES];
    CHECK_EQ_INT(ident_simulate(&p, -1.12, NULL, N_SAMPLES, DT, 10u, fine), 0);
    CHECK_EQ_INT(ident_simulate(&p, -1.12, NULL, N_SAMPLES, DT, 1u, coarse), 0);
    double worst = 0.0;
    for (size_t i = 0; i < N_SAMPLES; ++i) {
        worst = fmax(worst, fabs(fine[i] - coarse[i]));
    }
    CHECK(worst < QUANTUM);
}

/* Output error from the equation-error fit reaches the quantization floor
 * q / sqrt(12) (within 30 %: the rest is the 1 ms integrator). */
static void test_output_error_reaches_floor(void)
{
    model_params truth, shape;
    ls_result fit;
    static releases r;
    fit_preset("poly5_ic1", &truth, &shape, &fit);
    make_releases(&truth, &r);
    oe_setup setup;
    memset(&setup, 0, sizeof setup);
    setup.start = shape;
    setup.substeps = 1u;
    for (size_t j = 0; j < fit.p; ++j) {
        setup.e_scale[j] = fmax(fabs(fit.x[j]), 1e-5 / (fit.colnorm[j] / sqrt(6000.0)));
    }
    oe_result before, after;
    setup.max_iterations = 0;
    CHECK_EQ_INT(oe_fit(&setup, r.runs, 2, &before), 0);
    setup.max_iterations = 20;
    CHECK_EQ_INT(oe_fit(&setup, r.runs, 2, &after), 0);
    const double rms_before = sqrt(before.sse / (double)before.n_samples);
    const double rms_after = sqrt(after.sse / (double)after.n_samples);
    CHECK(rms_after < rms_before);
    CHECK(rms_after < 1.3 * QUANTUM / sqrt(12.0));
}

static void test_measurement_delay_and_offset(void)
{
    model_effects fx;
    memset(&fx, 0, sizeof fx);
    fx.measurement_delay_s = 0.0025f;
    fx.encoder_offset_rad = 0.01f;
    model_measurement m;
    CHECK_EQ_INT(model_measurement_init(&m, &fx, 0.001, 0.5f), 0);
    /* Before the release the encoder sees the resting angle. */
    CHECK_NEAR(model_measurement_now(&m), 0.51, 1e-6);
    /* A ramp phi = i: the reading is i - 2.5 (delayed), plus the offset. */
    float y = 0.0f;
    for (int i = 1; i <= 10; ++i) {
        y = model_measurement_push(&m, (float)i);
    }
    CHECK_NEAR(y, 10.0 - 2.5 + 0.01, 1e-5);
    fx.measurement_delay_s = -0.001f;
    CHECK_EQ_INT(model_measurement_init(&m, &fx, 0.001, 0.0f), MODEL_EEFFECT);
    fx.measurement_delay_s = 1.0f;
    CHECK_EQ_INT(model_measurement_init(&m, &fx, 0.001, 0.0f), MODEL_EDELAY_CAPACITY);
}

static void test_imbalance_parametrisation(void)
{
    /* theta = (A, B): torque -(A sin phi + B cos phi) = -mgd sin(phi + phase). */
    const double theta[2] = {0.3, 0.4};
    model_effects fx;
    memset(&fx, 0, sizeof fx);
    candidate_apply(CANDIDATE_IMBALANCE, theta, 0.0, &fx);
    CHECK_NEAR(fx.imbalance_Nm, 0.5, 1e-6);
    const double phi = 0.7;
    CHECK_NEAR(model_effect_torque(&fx, (float)phi, 0.0f), -(0.3 * sin(phi) + 0.4 * cos(phi)),
               1e-6);
    const double cov[4] = {1e-4, 0.0, 0.0, 1e-4};
    double value[2], se[2];
    candidate_values(CANDIDATE_IMBALANCE, theta, cov, value, se);
    CHECK_NEAR(value[0], 0.5, 1e-12);
    CHECK_NEAR(value[1], atan2(0.4, 0.3), 1e-12);
    /* isotropic covariance: the size's error is the component error, the
     * phase's is that over the size */
    CHECK_NEAR(se[0], 0.01, 1e-12);
    CHECK_NEAR(se[1], 0.01 / 0.5, 1e-12);
    /* friction, damping and delay cannot be negative: the fit is projected */
    double t[2] = {-0.2, 0.0};
    candidate_project(CANDIDATE_COULOMB, t);
    CHECK(t[0] == 0.0 && candidate_at_bound(CANDIDATE_COULOMB, t));
    t[0] = -0.2;
    candidate_project(CANDIDATE_OFFSET, t);
    CHECK(t[0] == -0.2 && !candidate_at_bound(CANDIDATE_OFFSET, t));
    CHECK(candidate_by_name("measurement_delay") == CANDIDATE_DELAY);
    CHECK(candidate_by_name("nonsense") == CANDIDATE_NONE);
}

static void test_fft_matches_dft(void)
{
    enum { N = 64 };
    double re[N], im[N], x[N];
    for (int i = 0; i < N; ++i) {
        x[i] = sin(0.3 * i) + 0.2 * cos(1.7 * i) + (i % 5) * 0.01;
        re[i] = x[i];
        im[i] = 0.0;
    }
    resid_fft(re, im, N);
    for (int k = 0; k < N; ++k) {
        double dr = 0.0, di = 0.0;
        for (int i = 0; i < N; ++i) {
            dr += x[i] * cos(2.0 * PI * k * i / N);
            di -= x[i] * sin(2.0 * PI * k * i / N);
        }
        CHECK_NEAR(re[k], dr, 1e-10);
        CHECK_NEAR(im[k], di, 1e-10);
    }
}

/* A deterministic pseudo-random uniform sequence in (-0.5, 0.5). */
static double lcg(unsigned long *s)
{
    *s = *s * 6364136223846793005ul + 1442695040888963407ul;
    return (double)(*s >> 11) / 9007199254740992.0 - 0.5;
}

static void test_whiteness(void)
{
    enum { N = 4000 };
    static double white[N], tone[N];
    unsigned long s = 12345u;
    for (int i = 0; i < N; ++i) {
        white[i] = lcg(&s);
        tone[i] = sin(2.0 * PI * 7.0 * i * DT) + 0.1 * white[i];
    }
    resid_whiteness w;
    resid_whiteness_of(white, N, 50, 20, &w);
    CHECK_NEAR(w.band, 1.96 / sqrt((double)N), 1e-12);
    CHECK(w.lb_p_value > 0.01);
    CHECK(w.outside_band <= 8u);
    resid_whiteness_of(tone, N, 50, 20, &w);
    CHECK(w.lb_p_value < 1e-6);
    CHECK(w.outside_band > 40u);
}

static void test_spectrum_peak(void)
{
    enum { N = 3001 };
    static double x[2][N];
    unsigned long s = 99u;
    for (int k = 0; k < 2; ++k) {
        for (int i = 0; i < N; ++i) {
            x[k][i] = 1e-3 * sin(2.0 * PI * 7.3 * i * DT + k) + 1e-5 * lcg(&s);
        }
    }
    const double *rows[2] = {x[0], x[1]};
    const size_t lens[2] = {N, N};
    resid_spectrum sp;
    CHECK_EQ_INT(resid_spectrum_of(rows, lens, 2, DT, 1024, 0.5, &sp), 0);
    CHECK(sp.n_peaks >= 1u);
    CHECK_NEAR(sp.peak_hz[0], 7.3, 0.15);
    /* Parseval: the PSD integrates to the variance (Hann, 4x zero padding). */
    double power = 0.0;
    for (size_t k = 0; k < sp.n_freq; ++k) {
        power += sp.psd[k] * sp.df_hz;
    }
    CHECK_NEAR(power, 0.5e-6, 0.1e-6);
    resid_spectrum_free(&sp);
}

static void test_explained_share(void)
{
    enum { N = 500 };
    static double r[N], a[N], b[N];
    for (int i = 0; i < N; ++i) {
        a[i] = sin(0.05 * i);
        b[i] = cos(0.11 * i);
        r[i] = 2.0 * a[i];
    }
    const double *one[1] = {a};
    CHECK_NEAR(resid_explained(r, one, 1, N), 1.0, 1e-12);
    const double *other[1] = {b};
    CHECK(resid_explained(r, other, 1, N) < 0.1);
}

static void test_projection_is_orthogonal(void)
{
    enum { N = 800 };
    static double r[N], a[N], b[N], c[N];
    for (int i = 0; i < N; ++i) {
        a[i] = sin(0.05 * i);
        b[i] = 1.0 + 0.001 * i;
        c[i] = 0.3 * sin(0.9 * i);
        r[i] = 2.0 * a[i] - 3.0 * b[i] + c[i];
    }
    const double *cols[2] = {a, b};
    CHECK_EQ_INT(resid_project_off(r, cols, 2, N), 0);
    double ra = 0.0, rb = 0.0, left = 0.0, cc = 0.0;
    for (int i = 0; i < N; ++i) {
        ra += r[i] * a[i];
        rb += r[i] * b[i];
        left += r[i] * r[i];
        cc += c[i] * c[i];
    }
    CHECK(fabs(ra) < 1e-9 && fabs(rb) < 1e-9);
    /* c is nearly orthogonal to a and b: almost all of it stays. */
    CHECK_NEAR(left / cc, 1.0, 0.02);
}

static void test_peak_energy_is_the_line_power(void)
{
    enum { N = 6000 };
    static double x[N];
    for (int i = 0; i < N; ++i) {
        x[i] = 2e-3 * sin(2.0 * PI * 7.3 * i * DT) + 5e-4 * sin(2.0 * PI * 23.0 * i * DT + 1.0);
    }
    const double *rows[1] = {x};
    const size_t lens[1] = {N};
    resid_spectrum sp;
    CHECK_EQ_INT(resid_spectrum_of(rows, lens, 1, DT, 1024, 0.5, &sp), 0);
    /* A sine of amplitude A holds A^2 / 2; the lobes of Hann windowing hold
     * nearly all of it. */
    CHECK_NEAR(resid_peak_energy(&sp, 7.3) / 2e-6, 1.0, 0.1);
    CHECK_NEAR(resid_peak_energy(&sp, 23.0) / 1.25e-7, 1.0, 0.1);
    CHECK_NEAR(resid_spectrum_energy(&sp) / (2e-6 + 1.25e-7), 1.0, 0.1);
    resid_spectrum_free(&sp);
}

/* Standard normal by Box-Muller from the test's LCG. */
static double gauss(unsigned long *s)
{
    const double u1 = (lcg(s) + 0.5) * 0.999998 + 1e-6, u2 = lcg(s) + 0.5;
    return sqrt(-2.0 * log(u1)) * cos(2.0 * PI * u2);
}

static void test_correlation_time_of_ar1(void)
{
    enum { N = 20000 };
    static double x[N];
    unsigned long s = 7u;
    /* AR(1) with a = exp(-1/50): the autocorrelation a^k falls to 1/e at k = 50. */
    const double a = exp(-1.0 / 50.0);
    x[0] = 0.0;
    for (int i = 1; i < N; ++i) {
        x[i] = a * x[i - 1] + gauss(&s);
    }
    const size_t tau = resid_correlation_time(x, N);
    CHECK(tau >= 40u && tau <= 65u);
    for (int i = 0; i < N; ++i) {
        x[i] = gauss(&s);
    }
    CHECK(resid_correlation_time(x, N) <= 3u);
}

static void test_block_bootstrap_bound(void)
{
    enum { N = 4000 };
    static double w[N], c[N];
    unsigned long s = 11u;
    double mean_w = 0.0, mean_c = 0.0;
    const double a = exp(-1.0 / 100.0);
    c[0] = 0.0;
    for (int i = 0; i < N; ++i) {
        w[i] = 0.1 + gauss(&s);
        c[i] = (i > 0 ? a * c[i - 1] : 0.0) + sqrt(1.0 - a * a) * gauss(&s);
        mean_w += w[i] / N;
    }
    for (int i = 0; i < N; ++i) {
        c[i] += 0.1;
        mean_c += c[i] / N;
    }
    double *rw[1] = {w}, *rc[1] = {c};
    const size_t lens[1] = {N};
    /* White: the bound is the mean less 1.645 standard errors (1 / sqrt(N)). */
    const double lo_w = resid_bootstrap_mean_lo(rw, lens, 1, 1);
    CHECK_NEAR(mean_w - lo_w, 1.645 / sqrt((double)N), 0.25 * 1.645 / sqrt((double)N));
    /* Correlated over 100 samples: blocks of 200 see the real spread, about
     * sqrt(2 * 100) times wider than what blocks of one pretend. */
    const double spread_1 = mean_c - resid_bootstrap_mean_lo(rc, lens, 1, 1);
    const double spread_200 = mean_c - resid_bootstrap_mean_lo(rc, lens, 1, 200);
    CHECK(spread_200 > 5.0 * spread_1);
    CHECK(resid_bootstrap_mean_lo(rc, lens, 1, 200) < 0.0);
    CHECK(lo_w > 0.0);
}

static void test_candidate_table(void)
{
    for (int k = 0; k < CANDIDATE_COUNT; ++k) {
        const candidate_info *c = candidate_get((candidate_kind)k);
        CHECK(c->name != NULL && c->apply != NULL && c->n_params >= 1u &&
              c->n_params <= CANDIDATE_MAX_PARAMS && c->plausible > 0.0);
        CHECK(candidate_by_name(c->name) == (candidate_kind)k);
        for (size_t j = 0; j < c->n_params; ++j) {
            CHECK(candidate_value_name((candidate_kind)k, j) != NULL && c->scale[j] > 0.0);
        }
        /* Exactly one way into the equation-error start. */
        CHECK((c->unit_torque != NULL) != (c->view != NULL));
        CHECK(c->unit_torque == NULL || (c->n_regressors >= 1u && c->n_regressors <= c->n_params));
        CHECK(c->view == NULL || c->grid_step > 0.0);
    }
    /* Coulomb's regressor: -1 N m moving forward, outside the stiction band. */
    model_effects unit;
    memset(&unit, 0, sizeof unit);
    candidate_get(CANDIDATE_COULOMB)->unit_torque(0, 0.05, &unit);
    CHECK_NEAR(model_effect_torque(&unit, 0.3f, 1.0f), -1.0, 1e-6);
    /* The delay view: 3 ms at 1 kHz moves the angle and the torque 3 samples. */
    static double phi[10], u[10], buf[10];
    for (int i = 0; i < 10; ++i) {
        phi[i] = 0.1 * i;
        u[i] = -0.2 * i;
    }
    const ident_run run = {"r", 10, 0.001, phi, u, QUANTUM};
    ident_run view;
    candidate_get(CANDIDATE_DELAY)->view((const double[]){0.003}, &run, buf, &view);
    CHECK(view.n == 7u && view.phi[0] == phi[3] && view.u[0] == u[3]);
    candidate_get(CANDIDATE_OFFSET)->view((const double[]){0.02}, &run, buf, &view);
    CHECK(view.n == 10u && fabs(view.phi[4] - (phi[4] - 0.02)) < 1e-15 && view.u == u);
}

int main(void)
{
    RUN_TEST(test_unsteady_recursion_equals_convolution);
    RUN_TEST(test_eqerr_poly5_ic1);
    RUN_TEST(test_eqerr_poly5_ic2);
    RUN_TEST(test_eqerr_linear_ic1);
    RUN_TEST(test_identification_step_within_one_count);
    RUN_TEST(test_output_error_reaches_floor);
    RUN_TEST(test_measurement_delay_and_offset);
    RUN_TEST(test_imbalance_parametrisation);
    RUN_TEST(test_fft_matches_dft);
    RUN_TEST(test_whiteness);
    RUN_TEST(test_spectrum_peak);
    RUN_TEST(test_explained_share);
    RUN_TEST(test_projection_is_orthogonal);
    RUN_TEST(test_peak_energy_is_the_line_power);
    RUN_TEST(test_correlation_time_of_ar1);
    RUN_TEST(test_block_bootstrap_bound);
    RUN_TEST(test_candidate_table);
    return harness_finish("test_ident");
}
