/* Release statistics on signals with known answers, and the model error
 * names every code needs in messages. */
#include <math.h>
#include <string.h>

#include "harness.h"
#include "model.h"
#include "model_errors.h"
#include "release_stats.h"

static const double pi = 3.14159265358979323846;

enum { N = 4001 };
static double t[N], phi[N];

/* eq + A cos(2 pi t / P) sampled at 1 ms */
static void cosine(double eq, double amplitude, double period, double decay)
{
    for (int i = 0; i < N; ++i) {
        t[i] = 0.001 * i;
        phi[i] = eq + amplitude * exp(-t[i] / decay) * cos(2.0 * pi * t[i] / period);
    }
}

static void test_period_and_crossings(void)
{
    cosine(-0.05, 0.8, 0.3, 1e9);
    size_t crossings;
    const double period = release_period(t, phi, N, -0.05, &crossings);
    CHECK_EQ_INT(crossings, 27); /* t = 0.075 + 0.15 k, k = 0 .. 26 */
    CHECK_NEAR(period, 0.3, 1e-5);
    cosine(0.0, 1.0, 0.5, 0.8); /* damping does not move the crossings */
    CHECK_NEAR(release_period(t, phi, N, 0.0, &crossings), 0.5, 1e-5);
    cosine(0.0, 1.0, 10.0, 1e9); /* one crossing at 2.5 s: no period */
    CHECK(isnan(release_period(t, phi, N, 0.0, &crossings)));
    CHECK_EQ_INT(crossings, 1);
}

static void test_peaks(void)
{
    cosine(0.1, -1.0, 0.4, 1e9); /* minimum at t = 0, first extremum at 0.2 s */
    double pt[5], pv[5];
    CHECK_EQ_INT(release_peaks(t, phi, N, pt, pv, 5), 5);
    for (int k = 0; k < 5; ++k) {
        CHECK_NEAR(pt[k], 0.2 * (k + 1), 1e-9);
        CHECK_NEAR(pv[k], k % 2 == 0 ? 1.1 : -0.9, 1e-8);
    }
}

static void test_tail(void)
{
    cosine(0.25, 0.01, 0.5, 1e9); /* the last 0.5 s: one whole period */
    double mean, swing;
    release_tail(t, phi, N, 3.5, &mean, &swing);
    CHECK_NEAR(mean, 0.25, 0.01 / 500.0);
    CHECK_NEAR(swing, 0.01, 0.01 / 250.0); /* the mean of 501 samples is off by 1/501 of it */
}

/* C_l = e1 phi + e3 phi^3 with e1 = -0.01, e3 = 0.01: rest points at
 * 0 (restoring) and +-1 (unstable). */
static void test_equilibria_of_a_static_cubic(void)
{
    model_params p;
    memset(&p, 0, sizeof p);
    model_rig_default(&p.rig);
    p.form = MODEL_CL_STATIC;
    p.order = 3;
    p.T_s = 0.1;
    p.e[1] = -0.01f;
    p.e[3] = 0.01f;
    release_root roots[RELEASE_MAX_ROOTS];
    const int n = release_equilibria(&p, -1.5, 1.5, roots, RELEASE_MAX_ROOTS);
    CHECK_EQ_INT(n, 3);
    if (n == 3) {
        CHECK_NEAR(roots[0].phi_rad, -1.0, 1e-6);
        CHECK_NEAR(roots[1].phi_rad, 0.0, 1e-6);
        CHECK_NEAR(roots[2].phi_rad, 1.0, 1e-6);
        CHECK(roots[0].slope_per_rad > 0.0 && roots[1].slope_per_rad < 0.0 &&
              roots[2].slope_per_rad > 0.0);
    }
    p.T_s = -1.0;
    CHECK_EQ_INT(release_equilibria(&p, -1.5, 1.5, roots, RELEASE_MAX_ROOTS), MODEL_ET_RANGE);
}

static void test_error_names(void)
{
    for (int code = MODEL_OK; code >= MODEL_EPRESET; --code) {
        if (code == -4) {
            continue; /* retired (model.h) */
        }
        const char *name = model_error_name(code);
        CHECK(strncmp(name, "MODEL_", 6) == 0 && strcmp(name, "MODEL_E?") != 0);
        CHECK(strlen(model_error_text(code)) > 5);
        for (int other = code + 1; other <= MODEL_OK; ++other) {
            CHECK(strcmp(name, model_error_name(other)) != 0);
        }
    }
    CHECK(strcmp(model_error_name(MODEL_EDELAY_CAPACITY), "MODEL_EDELAY_CAPACITY") == 0);
    CHECK(strcmp(model_error_name(-4), "MODEL_E?") == 0);
    CHECK(strcmp(model_error_name(-99), "MODEL_E?") == 0);
}

int main(void)
{
    RUN_TEST(test_period_and_crossings);
    RUN_TEST(test_peaks);
    RUN_TEST(test_tail);
    RUN_TEST(test_equilibria_of_a_static_cubic);
    RUN_TEST(test_error_names);
    return harness_finish("test_release_stats");
}
