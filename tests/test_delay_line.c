/* Delay-line semantics: the delayed value is exactly the one stored
 * round(T/dt) steps earlier, across the wrap of the ring. */
#include <stdlib.h>

#include "harness.h"
#include "model.h"

static model_delay_line line;
static model_state state;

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

int main(void)
{
    RUN_TEST(test_ring_ages_across_wrap);
    RUN_TEST(test_model_uses_rate_of_n_steps_before);
    return harness_finish("test_delay_line");
}
