/*
 * T by the output-error fit (host-sim/ident/outerr.c) on rig logs the model
 * library did not make: the independent transcription of the model
 * (tests/support/reference_model.c) integrated by RK4 at 0.1 ms, ten times
 * finer than the 1 ms log, the angle quantized to the rig's 16384 counts
 * per revolution. Free releases and servo-excited runs (a random telegraph
 * of the servo torque), T 0.08 and 0.12 s (the cases, where the
 * equation-error sweep came out low), and an imbalance torque that the fit
 * must be given as a candidate.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "ident/fit.h"
#include "support/reference_model.h"

#define DT 0.001
#define FINE 10u
#define N_SAMPLES 3001u
#define MAX_RUNS 3u
#define QUANTUM (2.0 * 3.14159265358979323846 / 16384.0)
/* The fitted T must be this close to the truth, s (the issue asks 0.01). */
#define T_TOL 0.003

typedef struct {
    double phi[MAX_RUNS][N_SAMPLES];
    double u[MAX_RUNS][N_SAMPLES];
    ident_run runs[MAX_RUNS];
} logs;

/* A random telegraph of +-amplitude, switching every 0.1 .. 0.4 s. */
static void telegraph(double amplitude, unsigned seed, double *u)
{
    unsigned state = seed * 2654435761u + 1u;
    double level = amplitude;
    size_t next = 0;
    for (size_t i = 0; i < N_SAMPLES; ++i) {
        if (i == next) {
            state = state * 1664525u + 1013904223u;
            next = i + 100u + (state >> 8) % 300u;
            level = -level;
        }
        u[i] = amplitude > 0.0 ? level : 0.0;
    }
}

static void make_logs(const char *preset, double T, const reference_torques *fx,
                      const double *phi0, double servo_Nm, size_t n_runs, logs *L)
{
    reference_preset p;
    CHECK_EQ_INT(reference_preset_get(preset, &p), 0);
    p.T = T;
    for (size_t r = 0; r < n_runs; ++r) {
        telegraph(servo_Nm, (unsigned)r + 1u, L->u[r]);
        CHECK_EQ_INT(reference_rk4(&p, fx, phi0[r], DT / FINE, FINE, L->u[r], N_SAMPLES, L->phi[r]),
                     0);
        for (size_t i = 0; i < N_SAMPLES; ++i) {
            L->phi[r][i] = QUANTUM * floor(L->phi[r][i] / QUANTUM + 0.5);
        }
        L->runs[r] = (ident_run){"reference", N_SAMPLES, DT, L->phi[r], L->u[r], QUANTUM};
    }
}

static ident_fit_result res;

static void identify(const logs *L, size_t n_runs, uint32_t order)
{
    model_rig rig;
    model_rig_default(&rig);
    ident_options o;
    ident_options_default(&o);
    o.order = order;
    char err[IDENT_ERR_LEN] = "";
    const int status = ident_fit(L->runs, n_runs, &rig, &o, &res, err);
    if (status != 0) {
        printf("  ident_fit: %s\n", err);
    }
    CHECK_EQ_INT(status, 0);
    CHECK(res.refined);
}

static void check_T(const char *what, double T_true, const oe_result *oe)
{
    printf("  %s: true T %.3f s, equation error %.3f s, output error %.4f s in [%.4f, %.4f]%s%s\n",
           what, T_true, res.eq.T_s, oe->T_s, oe->T_lo_s, oe->T_hi_s,
           oe->T_warning != NULL ? ", warning: " : "", oe->T_warning != NULL ? oe->T_warning : "");
    CHECK(fabs(oe->T_s - T_true) <= T_TOL);
    /* The interval is the profile's, from the residual's own noise: it must
     * hold the truth, and be narrower than the tolerance asked for. */
    CHECK(oe->T_lo_s <= T_true && T_true <= oe->T_hi_s);
    CHECK(oe->T_hi_s - oe->T_lo_s < 0.01);
    CHECK(oe->T_warning == NULL);
}

static void test_free_releases(void)
{
    static logs L;
    const reference_torques none = {0.0, 0.0, 0.0};
    const double phi0[MAX_RUNS] = {-1.1, 0.9, -0.6};
    make_logs("poly5_ic1", 0.08, &none, phi0, 0.0, MAX_RUNS, &L);
    identify(&L, MAX_RUNS, 5u);
    check_T("free, poly5, T 0.08", 0.08, &res.oe);
    /* A range that leaves the truth out: the minimum on its edge, and said. */
    oe_setup setup;
    ident_oe_setup(&res, &res.eq, &setup);
    setup.T_min_s = 0.09;
    setup.start.T_s = 0.1;
    static oe_result edge;
    CHECK_EQ_INT(oe_fit(&setup, L.runs, MAX_RUNS, &edge), 0);
    printf("  T range 0.09 .. 0.2 s: %.4f s, warning: %s\n", edge.T_s,
           edge.T_warning != NULL ? edge.T_warning : "none");
    CHECK(fabs(edge.T_s - 0.09) < 1e-9);
    CHECK(edge.T_warning != NULL);
    make_logs("poly5_ic2", 0.12, &none, phi0, 0.0, MAX_RUNS, &L);
    identify(&L, MAX_RUNS, 5u);
    check_T("free, poly5, T 0.12", 0.12, &res.oe);
}

static void test_servo_excited(void)
{
    static logs L;
    const reference_torques none = {0.0, 0.0, 0.0};
    const double phi0[MAX_RUNS] = {0.0, 0.3, -0.3};
    make_logs("poly5_ic1", 0.08, &none, phi0, 1.5, MAX_RUNS, &L);
    identify(&L, MAX_RUNS, 5u);
    check_T("servo, poly5, T 0.08", 0.08, &res.oe);
    make_logs("linear_ic1", 0.12, &none, phi0, 1.5, MAX_RUNS, &L);
    identify(&L, MAX_RUNS, 1u);
    check_T("servo, linear, T 0.12", 0.12, &res.oe);
}

/* An imbalance torque in the data: with the right candidate in the fit, T
 * is found again. */
static void test_with_effect(void)
{
    static logs L;
    const reference_torques imbalance = {0.0, 0.4, 0.3};
    const double phi0[MAX_RUNS] = {-1.0, 0.8, -0.5};
    make_logs("poly5_ic1", 0.10, &imbalance, phi0, 0.0, MAX_RUNS, &L);
    identify(&L, MAX_RUNS, 5u);
    printf("  imbalance, no candidate: output error T %.4f s in [%.4f, %.4f]\n", res.oe.T_s,
           res.oe.T_lo_s, res.oe.T_hi_s);
    oe_setup setup;
    ident_oe_setup(&res, &res.eq, &setup);
    const double start[CANDIDATE_MAX_PARAMS] = {0.0, 0.0};
    CHECK_EQ_INT(oe_add_candidate(&setup, CANDIDATE_IMBALANCE, start), 0);
    static oe_result oe;
    CHECK_EQ_INT(oe_fit(&setup, L.runs, MAX_RUNS, &oe), 0);
    const size_t at = oe.candidate_at[0];
    double value[CANDIDATE_MAX_PARAMS], se[CANDIDATE_MAX_PARAMS];
    const double cov[4] = {oe.cov[at * oe.n_theta + at], oe.cov[at * oe.n_theta + at + 1u],
                           oe.cov[(at + 1u) * oe.n_theta + at],
                           oe.cov[(at + 1u) * oe.n_theta + at + 1u]};
    candidate_values(CANDIDATE_IMBALANCE, oe.theta + at, cov, value, se);
    printf("  imbalance %.3f +- %.3f N m at %.3f +- %.3f rad (true 0.4 at 0.3)\n", value[0], se[0],
           value[1], se[1]);
    check_T("imbalance, with the candidate, T 0.10", 0.10, &oe);
    /* The imbalance trades against e0 and e1 (B cos phi against the C_l
     * offset, A sin phi against the linear stiffness): along that
     * near-collinear direction its size comes out 0.43 .. 0.46 N m, several
     * of its white-noise standard errors (0.016) off, at 2, 4 and 8 RK4
     * steps per sample alike. How far to trust a size is residual tracing's
     * question; here it must be the right effect, roughly, for T to be
     * right: within 20 % and 0.1 rad. */
    CHECK(fabs(value[0] - 0.4) < 0.08);
    CHECK(fabs(value[1] - 0.3) < 0.1);

    /* The same with the cos phi part held at its truth: out of theta, kept. */
    setup.candidate_start[0][1] = 0.4 * sin(0.3);
    setup.candidate_held[0][1] = true;
    static oe_result held;
    CHECK_EQ_INT(oe_fit(&setup, L.runs, MAX_RUNS, &held), 0);
    CHECK_EQ_INT((int)held.n_theta, (int)oe.n_theta - 1);
    const model_effects *fx = &held.params.effects;
    CHECK_NEAR((double)fx->imbalance_Nm * sin((double)fx->imbalance_phase_rad), 0.4 * sin(0.3),
               1e-6);
    printf("  held B: A %.3f (true %.3f), T %.4f s\n", held.theta[held.candidate_at[0]],
           0.4 * cos(0.3), held.T_s);
    CHECK(fabs(held.T_s - 0.10) <= T_TOL);
}

int main(void)
{
    RUN_TEST(test_free_releases);
    RUN_TEST(test_servo_excited);
    RUN_TEST(test_with_effect);
    return harness_finish("test_oe_T");
}
