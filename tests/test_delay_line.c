/* Delay-line semantics: the delayed value is exactly the one stored
 * T/dt steps earlier, across the wrap of the ring; a delay between samples
 * against an exact delay (an analytic signal, and the model at a step that
 * divides T), in float and in fixed point. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fixed/model_q.h"
#include "harness.h"
#include "model.h"
#include "support/delay_run.h"

#define PI 3.14159265358979323846
/* One count of the rig's 16384-count encoder, rad. */
#define COUNT_RAD (2.0 * PI / 16384.0)
#define BOARD_DT 1e-3
#define FINE_DT 1e-4 /* 0.1 ms: T = 0.1075 s and 0.1073 s are whole there */
#define RUN_S 5.0

static model_delay_line line;
static model_state state, fine;
static model_q_state fixed;

static void test_ring_ages_across_wrap(void)
{
    delay_line_reset(&line, 0.0f);
    const uint32_t pushes = 3u * MODEL_DELAY_CAPACITY + 17u;
    int mismatches = 0;
    for (uint32_t i = 1u; i <= pushes; ++i) {
        delay_line_push(&line, (real_t)i);
        const uint32_t ages[] = {0u, 1u, 2u, 109u, MODEL_DELAY_CAPACITY - 1u};
        for (size_t j = 0; j < sizeof ages / sizeof ages[0]; ++j) {
            const real_t expected = ages[j] < i ? (real_t)(i - ages[j]) : 0.0f;
            mismatches += delay_line_at(&line, ages[j]) != expected;
        }
    }
    CHECK_EQ_INT(mismatches, 0);
}

/* Inside the model: after every step the sample at age n is the reduced
 * rate of n steps before, and the Euler step used exactly that value. */
static void test_model_uses_rate_of_n_steps_before(void)
{
    model_params p;
    CHECK_EQ_INT(model_preset("poly5_ic1", &p), MODEL_OK);
    const double dt = 0.0002;
    CHECK_EQ_INT(model_init(&state, &p, dt, MODEL_INTEGRATOR_EULER, -1.12f), MODEL_OK);
    const uint32_t n = state.k.delay_steps;
    CHECK_EQ_INT(n, 550);
    const uint32_t steps = MODEL_DELAY_CAPACITY + 2000u; /* past one wrap */
    real_t *rate = calloc(steps + 1u, sizeof *rate);
    CHECK(rate != NULL);
    if (rate == NULL) {
        return;
    }
    int stored_wrong = 0;
    int used_wrong = 0;
    for (uint32_t k = 0u; k < steps; ++k) {
        const real_t delayed = k >= n ? rate[k - n] : 0.0f;
        stored_wrong += delay_line_at(&state.history, n) != delayed;
        model_x dx;
        model_derivative(&state, &state.x, delayed, 0.0f, &state.out, &dx);
        const real_t x2_expected = state.x.x2 + state.k.dt * dx.x2;
        model_step(&state, 0.0f);
        used_wrong += state.x.x2 != x2_expected;
        rate[k + 1u] = p.rig.l_ref_s * state.x.phidot;
    }
    CHECK_EQ_INT(stored_wrong, 0);
    CHECK_EQ_INT(used_wrong, 0);
    free(rate);
}

/* A sine sampled at 1 ms, read between samples: within the bound of
 * linear interpolation, dt^2 w^2 / 8 (plus float rounding), of the sine at
 * the exact delay; fraction 0 is the sample itself. */
static void test_between_samples_of_a_sine(void)
{
    const double w = 2.0 * PI * 3.0; /* 3 Hz, faster than the wing rocks */
    const double bound = BOARD_DT * BOARD_DT * w * w / 8.0;
    delay_line_reset(&line, 0.0f);
    for (uint32_t k = 0u; k <= 400u; ++k) {
        delay_line_push(&line, (real_t)sin(w * (double)k * BOARD_DT));
    }
    const double t_now = 400.0 * BOARD_DT;
    double worst = 0.0, worst_bound_use = 0.0;
    int exact_at_zero = 0;
    for (uint32_t age = 0u; age < 300u; age += 7u) {
        exact_at_zero += delay_line_between(&line, age, 0.0f) == delay_line_at(&line, age);
        for (int i = 1; i < 16; ++i) {
            const float f = (float)i / 16.0f;
            const double exact = sin(w * (t_now - ((double)age + (double)f) * BOARD_DT));
            const double err = fabs((double)delay_line_between(&line, age, f) - exact);
            worst = fmax(worst, err);
            const double local = bound * 4.0 * (double)f * (1.0 - (double)f);
            worst_bound_use = fmax(worst_bound_use, err / (local + 4e-7));
        }
    }
    printf("  sine at 1 ms: worst error %.3g, bound %.3g\n", worst, bound);
    CHECK_EQ_INT(exact_at_zero, 43);
    CHECK(worst <= bound + 4e-7);
    CHECK(worst_bound_use <= 1.0);
    CHECK(worst > 0.25 * bound); /* the interpolation is really linear, no better */
}

#define RUN_STEPS 5000u /* 5 s at 1 ms */

typedef int (*error_run)(double T_s, double coarse_dt, unsigned ratio, size_t n, double *err,
                         double *fraction);

/*
 * What reading between samples adds to the error at 1 ms: T = (n + f) ms
 * against the exact delay (0.1 ms, T whole there), less the same error
 * interpolated between the T on the grid either side, n and n + 1 ms,
 * which cancels RK4's own error at 1 ms (0.4 counts over 5 s, smooth in T).
 * The largest over the run, rad; *whole = the largest error at n ms.
 */
static double added_by_interpolation(error_run run, double T_s, double f_expected,
                                     double *whole)
{
    static double at_T[RUN_STEPS], below[RUN_STEPS], above[RUN_STEPS];
    double f = -1.0, f_grid = -1.0;
    const double n = floor(T_s / BOARD_DT);
    CHECK_EQ_INT(run(T_s, BOARD_DT, 10u, RUN_STEPS, at_T, &f), 0);
    CHECK_NEAR(f, f_expected, 1e-6);
    CHECK_EQ_INT(run(n * BOARD_DT, BOARD_DT, 10u, RUN_STEPS, below, &f_grid), 0);
    CHECK(f_grid == 0.0);
    CHECK_EQ_INT(run((n + 1.0) * BOARD_DT, BOARD_DT, 10u, RUN_STEPS, above, &f_grid), 0);
    CHECK(f_grid == 0.0);
    double added = 0.0;
    *whole = 0.0;
    for (size_t k = 0u; k < RUN_STEPS; ++k) {
        added = fmax(added, fabs(at_T[k] - ((1.0 - f) * below[k] + f * above[k])));
        *whole = fmax(*whole, fabs(below[k]));
    }
    return added;
}

/* A T between two 1 ms ticks (107.5 and 107.3 steps), in float64 (the
 * coarse step's error alone) and in float32 (the board's; its rounding
 * over 5 s of steps is part of the figure). */
static void test_model_between_samples_against_exact_delay(void)
{
    double whole64, whole32;
    const double half64 = added_by_interpolation(delay_run_error_f64, 0.1075, 0.5, &whole64);
    const double third64 = added_by_interpolation(delay_run_error_f64, 0.1073, 0.3, &whole64);
    const double half32 = added_by_interpolation(delay_run_error, 0.1075, 0.5, &whole32);
    const double third32 = added_by_interpolation(delay_run_error, 0.1073, 0.3, &whole32);
    printf("  at 1 ms over 5 s, counts: RK4's own error %.3g (float64), %.3g (float32); "
           "added between samples: float64 %.3g (f 0.5), %.3g (f 0.3); float32 %.3g, %.3g\n",
           whole64 / COUNT_RAD, whole32 / COUNT_RAD, half64 / COUNT_RAD, third64 / COUNT_RAD,
           half32 / COUNT_RAD, third32 / COUNT_RAD);
    CHECK(half64 < 0.01 * COUNT_RAD);
    CHECK(third64 < 0.01 * COUNT_RAD);
    CHECK(half32 < 0.02 * COUNT_RAD);
    CHECK(third32 < 0.02 * COUNT_RAD);
}

/* delay_run_error with the fixed-point model at the coarse step (the M3
 * board's) against the float32 model at the fine one. */
static int fixed_run_error(double T_s, double coarse_dt, unsigned ratio, size_t n, double *err,
                           double *fraction)
{
    model_params p;
    CHECK_EQ_INT(model_preset("poly5_ic1", &p), MODEL_OK);
    p.T_s = T_s;
    if (model_q_init(&fixed, &p, coarse_dt, MODEL_INTEGRATOR_RK4, -1.12f) != MODEL_OK ||
        model_init(&fine, &p, coarse_dt / ratio, MODEL_INTEGRATOR_RK4, -1.12f) != MODEL_OK) {
        return -1;
    }
    *fraction = ldexp((double)fixed.k.delay_fraction_q31, -31);
    for (size_t k = 0u; k < n; ++k) {
        model_q_step(&fixed, 0);
        for (unsigned j = 0u; j < ratio; ++j) {
            model_step(&fine, 0.0f);
        }
        err[k] = ldexp((double)fixed.x.phi_q28, -28) - (double)fine.x.phi;
    }
    return 0;
}

static void test_fixed_between_samples_against_exact_delay(void)
{
    double whole;
    const double half = added_by_interpolation(fixed_run_error, 0.1075, 0.5, &whole);
    const double third = added_by_interpolation(fixed_run_error, 0.1073, 0.3, &whole);
    printf("  fixed point at 1 ms, counts: its error %.3g, added between samples %.3g (f 0.5), "
           "%.3g (f 0.3)\n",
           whole / COUNT_RAD, half / COUNT_RAD, third / COUNT_RAD);
    CHECK(half < 0.02 * COUNT_RAD);
    CHECK(third < 0.02 * COUNT_RAD);
}

int main(void)
{
    RUN_TEST(test_ring_ages_across_wrap);
    RUN_TEST(test_model_uses_rate_of_n_steps_before);
    RUN_TEST(test_between_samples_of_a_sine);
    RUN_TEST(test_model_between_samples_against_exact_delay);
    RUN_TEST(test_fixed_between_samples_against_exact_delay);
    return harness_finish("test_delay_line");
}
