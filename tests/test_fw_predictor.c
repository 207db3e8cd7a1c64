/*
 * Release detection, shadow prediction and look-ahead, on logs the model
 * makes itself (tests/fw_plant.h: RK4 at 1/8 of the control step, an ideal
 * 16384-count encoder), run through the app and the fake HAL.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "fw_plant.h"
#include "harness.h"
#include "host/hal_fake.h"
#include "lookahead.h"

#define HZ 1000u
#define HOLD_TICKS 300u
#define RUN_TICKS 3300u
#define COUNT_RAD (6.283185307179586 / FW_PLANT_CPR)

static app a;
static fw_plant plant;
static tlm_record frames[RUN_TICKS + 16u];

/* Hold at phi0 for HOLD_TICKS, release, run; returns the frames. */
static size_t run_release(const char *preset, float phi0, uint32_t ticks)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    CHECK_EQ_INT(fw_plant_init(&plant, preset, HZ, 8u, phi0, HOLD_TICKS), 0);
    for (uint32_t k = 0u; k < ticks; ++k) {
        fw_plant_loop_tick(&plant, &a);
    }
    return fw_decode_tx(frames, sizeof frames / sizeof frames[0], NULL, NULL);
}

static int release_tick(size_t n)
{
    for (size_t i = 0u; i < n; ++i) {
        if ((frames[i].flags & TLM_FLAG_RELEASE) != 0u) {
            return (int)frames[i].tick;
        }
    }
    return -1;
}

/* The wing moves from tick HOLD_TICKS + 1 on; the detector sees it once,
 * within the time it takes to move 8 counts, and dates the onset. */
static void test_release_detected_once(void)
{
    const float angles[] = {-1.12f, -0.5f, 0.8f};
    for (size_t i = 0u; i < sizeof angles / sizeof angles[0]; ++i) {
        const size_t n = run_release("poly5_ic1", angles[i], 1000u);
        CHECK_EQ_INT(n, 1000);
        CHECK_EQ_INT(a.counters.releases, 1);
        const int tick = release_tick(n);
        printf("  release from %.2f rad detected at tick %d (moving from %u)\n",
               (double)angles[i], tick, HOLD_TICKS + 1u);
        CHECK(tick > (int)HOLD_TICKS && tick <= (int)HOLD_TICKS + 12);
        /* The shadow started at the release: its step count is the ticks
         * since then, to one tick. */
        CHECK_NEAR((double)a.shadow.model.step, 999.0 - HOLD_TICKS, 1.0);
    }
}

/*
 * At the detection tick the estimate takes up the release itself
 * (estimator_release_T): the rate a0 tau from the release's age, where the
 * filter alone, held until then, would show a fraction of it. On the
 * model's own releases the estimated rate at that tick is within 3 % of
 * the plant's, and within 2.5 % over the ticks after it.
 */
static void test_estimate_takes_up_the_release(void)
{
    const float angles[] = {-1.12f, -0.5f, 0.8f};
    static float true_rate[400];
    for (size_t c = 0u; c < sizeof angles / sizeof angles[0]; ++c) {
        hal_fake_reset();
        const app_config cfg = app_config_default();
        app_init(&a, &cfg);
        CHECK_EQ_INT(fw_plant_init(&plant, "poly5_ic1", HZ, 8u, angles[c], HOLD_TICKS), 0);
        for (uint32_t k = 0u; k < 400u; ++k) {
            true_rate[k] = plant.s.x.phidot;
            fw_plant_loop_tick(&plant, &a);
        }
        const size_t n = fw_decode_tx(frames, 400u, NULL, NULL);
        const int tick = release_tick(n);
        CHECK(tick > (int)HOLD_TICKS && tick + 10 < (int)n);
        if (tick < 0 || tick + 10 >= (int)n) {
            continue;
        }
        const double at = (double)true_rate[tick];
        const double error = fabs((double)frames[tick].rate - at) / fabs(at);
        double later = 0.0;
        for (int k = tick + 1; k <= tick + 10; ++k) {
            later = fmax(later, fabs((double)frames[k].rate - (double)true_rate[k]) /
                                    fabs((double)true_rate[k]));
        }
        printf("  release from %.2f rad: rate at detection %.4g rad/s (plant %.4g), "
               "%.2g %% off, then %.2g %%\n",
               (double)angles[c], (double)frames[tick].rate, at, 100.0 * error, 100.0 * later);
        CHECK(error <= 0.03);
        CHECK(later <= 0.025);
    }
}

static void run_scripted(const int32_t *positions, size_t n)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    for (size_t k = 0u; k < n; ++k) {
        hal_fake_encoder_set_position(positions[k]);
        app_control_tick(&a);
        app_background(&a);
    }
}

/* Jitter of up to 2 counts, and a creep of 1 count every 50 ms, are not
 * releases. */
static void test_no_release_from_jitter_or_creep(void)
{
    static int32_t pos[3000];
    for (size_t k = 0u; k < 3000u; ++k) {
        const int32_t jitter[] = {0, 1, 2, 1, 0, -1, -2, -1};
        pos[k] = -2920 + jitter[k % 8u];
    }
    run_scripted(pos, 3000u);
    CHECK_EQ_INT(a.counters.releases, 0);
    CHECK(!a.shadow.active);
    for (size_t k = 0u; k < 3000u; ++k) {
        pos[k] = 100 + (int32_t)(k / 50u);
    }
    run_scripted(pos, 3000u);
    CHECK_EQ_INT(a.counters.releases, 0);
    /* The same 60 counts in 30 ms after a rest is a release. */
    for (size_t k = 0u; k < 3000u; ++k) {
        pos[k] = k < 200u ? 100 : 100 + (int32_t)((k - 200u) * (k - 200u) / 15u);
    }
    run_scripted(pos, 300u);
    CHECK_EQ_INT(a.counters.releases, 1);
}

static void test_commanded_release_starts_at_measured_angle(void)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    hal_fake_encoder_set_position(-1000);
    for (int k = 0; k < 20; ++k) {
        app_control_tick(&a);
        app_background(&a);
    }
    CHECK(!a.shadow.active);
    hal_fake_uart_inject_str("release\n");
    app_background(&a);
    hal_fake_uart_tx_clear();
    app_control_tick(&a);
    app_background(&a);
    CHECK(a.shadow.active);
    tlm_record r;
    CHECK_EQ_INT(fw_decode_tx(&r, 1u, NULL, NULL), 1);
    CHECK((r.flags & TLM_FLAG_RELEASE) != 0u);
    CHECK(r.phi_pred == r.phi_meas);
    CHECK_NEAR(r.phi_meas, -1000.0 * COUNT_RAD, 1e-6);
    CHECK(r.innovation == 0.0f);
}

/*
 * On a log of the model's own release the shadow follows it. What is left:
 * the release time, dated from an offset of about 9 counts read to half a
 * count from a rest angle itself known to half a count: up to 0.15 ms, and
 * at the peak rate of 20 rad/s that is 3e-3 rad; then the encoder's half
 * count, and RK4 at 1 ms against RK4 at 0.125 ms (1e-5 rad). Bound:
 * 4e-3 rad over 3 s (measured 1.5e-3, 2.6e-3, 4.3e-4 for the three
 * releases below), and within two counts once the motion has decayed
 * (after 2 s).
 */
static void test_shadow_innovation_bounded(void)
{
    const struct {
        const char *preset;
        float phi0;
    } cases[] = {{"poly5_ic1", -1.12f}, {"poly5_ic1", 0.9f}, {"poly5_ic1", -0.6f}};
    for (size_t c = 0u; c < sizeof cases / sizeof cases[0]; ++c) {
        const size_t n = run_release(cases[c].preset, cases[c].phi0, RUN_TICKS);
        double worst = 0.0, worst_late = 0.0;
        size_t active = 0u;
        for (size_t i = 0u; i < n; ++i) {
            if ((frames[i].flags & TLM_FLAG_SHADOW_ACTIVE) != 0u) {
                active++;
                const double e = fabs((double)frames[i].innovation);
                worst = fmax(worst, e);
                if (frames[i].tick > HOLD_TICKS + 2000u) {
                    worst_late = fmax(worst_late, e);
                }
            }
        }
        printf("  shadow from %.2f rad: max |innovation| %.3g rad over %zu ticks, %.3g after 2 s\n",
               (double)cases[c].phi0, worst, active, worst_late);
        CHECK(active > 2990u);
        CHECK(worst <= 4e-3);
        CHECK(worst_late <= 2.0 * COUNT_RAD);
        /* The innovation is what it says: measured minus predicted. */
        const tlm_record *last = &frames[n - 1u];
        CHECK(last->innovation == last->phi_meas - last->phi_pred);
    }
}

/*
 * Stick-slip (effect.breakaway_Nm) on the board: the plant released from
 * -0.3 rad with T_c 0.1 and T_B 0.4 N m sticks at 0.786 s (as in
 * tests/test_stick_slip.c), and the shadow, given the same effects by
 * `param` and `commit`, sticks with it within two counts and stays; with
 * the paper's model the shadow is still moving there.
 */
static size_t run_stick_slip(bool shadow_knows)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    CHECK_EQ_INT(fw_plant_init(&plant, "poly5_ic1", HZ, 8u, -0.3f, HOLD_TICKS), 0);
    plant.p.effects.coulomb_Nm = 0.1f;
    plant.p.effects.breakaway_Nm = 0.4f;
    CHECK_EQ_INT(model_init(&plant.s, &plant.p, 1.0 / (HZ * 8.0), MODEL_INTEGRATOR_RK4, -0.3f),
                 MODEL_OK);
    hal_fake_encoder_set_position(fw_plant_counts(&plant));
    if (shadow_knows) {
        fw_send(&a, "param effect.coulomb_Nm 0.1\n");
        fw_send(&a, "param effect.breakaway_Nm 0.4\n");
        fw_send(&a, "commit\n");
        char reply[128];
        fw_last_reply(reply, sizeof reply);
        CHECK(strncmp(reply, "ok", 2) == 0);
    }
    hal_fake_uart_tx_clear();
    for (uint32_t k = 0u; k < HOLD_TICKS + 1500u; ++k) {
        fw_plant_loop_tick(&plant, &a);
    }
    return fw_decode_tx(frames, sizeof frames / sizeof frames[0], NULL, NULL);
}

static void test_shadow_sticks_with_the_plant(void)
{
    size_t n = run_stick_slip(true);
    CHECK(plant.s.stuck);
    CHECK(a.shadow.active && a.shadow.model.stuck);
    /* from 0.9 s after the release on: the plant stuck (0.786 s) */
    const size_t from = n - 600u + 200u;
    bool held = true;
    for (size_t i = from; i < n; ++i) {
        held = held && frames[i].phi_pred == frames[n - 1u].phi_pred &&
               fabs((double)frames[i].innovation) <= 2.0 * COUNT_RAD;
    }
    CHECK(held);
    CHECK_NEAR(frames[n - 1u].phi_pred, plant.s.x.phi, 2.0 * COUNT_RAD);
    n = run_stick_slip(false);
    double spread = 0.0;
    for (size_t i = from; i < n; ++i) {
        spread = fmax(spread, fabs((double)frames[i].phi_pred - (double)frames[n - 1u].phi_pred));
    }
    CHECK(spread > 10.0 * COUNT_RAD);
}

/* Each matured error is the measured angle of its tick minus the
 * prediction made H ticks earlier, bit for bit. */
static void test_lookahead_error_is_measured_minus_predicted(void)
{
    const size_t n = run_release("poly5_ic1", -1.12f, RUN_TICKS);
    const uint32_t h = a.pred.horizon_steps;
    CHECK_EQ_INT(h, 50);
    size_t matured = 0u;
    bool exact = true;
    for (size_t i = 0u; i < n; ++i) {
        if ((frames[i].flags & TLM_FLAG_LOOKAHEAD_ERR) == 0u) {
            continue;
        }
        matured++;
        exact &= i >= h && frames[i - h].tick + h == frames[i].tick &&
                 frames[i].lookahead_err == frames[i].phi_meas - frames[i - h].lookahead;
    }
    CHECK(exact);
    CHECK_EQ_INT(matured, n - h);
    CHECK_EQ_INT(a.counters.lookahead_matured, n - h);
    /* The first H ticks have nothing due. */
    CHECK((frames[h - 1u].flags & TLM_FLAG_LOOKAHEAD_ERR) == 0u);
}

/*
 * How good a 50 ms look-ahead is on the model's own motion, from 50 ms
 * after the release on (the estimate has then settled): its error is the
 * estimate's error carried over H, mostly the rate's. Measured 4.8e-3 rad
 * worst, 8e-4 rms; bound 1e-2 rad worst, 2e-3 rms.
 */
static void test_lookahead_accuracy_on_model_log(void)
{
    const size_t n = run_release("poly5_ic1", -1.12f, RUN_TICKS);
    double worst = 0.0, sum = 0.0;
    size_t count = 0u;
    for (size_t i = HOLD_TICKS + 100u; i < n; ++i) {
        if ((frames[i].flags & TLM_FLAG_LOOKAHEAD_ERR) != 0u) {
            const double e = (double)frames[i].lookahead_err;
            worst = fmax(worst, fabs(e));
            sum += e * e;
            count++;
        }
    }
    const double rms = sqrt(sum / (double)count);
    printf("  look-ahead 50 ms: max |error| %.3g rad, rms %.3g rad\n", worst, rms);
    CHECK(worst <= 1e-2);
    CHECK(rms <= 2e-3);
}

/*
 * The measurement effects (model/measurement.h) on the board: the encoder
 * reads the plant's angle delay_ticks late plus offset_rad (made here by a
 * ring of the plant's true angles, not by the model's code), and the board
 * is told the same by param (or not). Returns the RMS innovation and
 * look-ahead error over the run after the first 100 ms of the release.
 */
static void run_measured(float offset_rad, uint32_t delay_ticks, bool board_knows,
                         double *rms_innovation, double *rms_lookahead)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    CHECK_EQ_INT(fw_plant_init(&plant, "poly5_ic1", HZ, 8u, -1.12f, HOLD_TICKS), 0);
    /* The wing already there while the commands are taken. */
    hal_fake_encoder_set_position(
        (int32_t)lround(((double)plant.s.x.phi + (double)offset_rad) / COUNT_RAD));
    if (board_knows) {
        char line[96];
        snprintf(line, sizeof line, "param effect.encoder_offset_rad %.9g\n", (double)offset_rad);
        fw_send(&a, line);
        snprintf(line, sizeof line, "param effect.measurement_delay_s %.9g\n",
                 (double)delay_ticks / HZ);
        fw_send(&a, line);
        fw_send(&a, "commit\n");
        char reply[128];
        fw_last_reply(reply, sizeof reply);
        CHECK(strncmp(reply, "ok commit", 9) == 0);
    }
    hal_fake_uart_tx_clear();
    float past[64];
    for (size_t i = 0u; i < 64u; ++i) {
        past[i] = plant.s.x.phi;
    }
    for (uint32_t k = 0u; k < RUN_TICKS; ++k) {
        past[k % 64u] = plant.s.x.phi;
        const double seen = (double)past[(k + 64u - delay_ticks) % 64u] + (double)offset_rad;
        hal_fake_encoder_set_position((int32_t)lround(seen / COUNT_RAD));
        app_control_tick(&a);
        app_background(&a);
        fw_plant_step(&plant); /* servo off: no torque */
    }
    const size_t n = fw_decode_tx(frames, sizeof frames / sizeof frames[0], NULL, NULL);
    double sum_i = 0.0, sum_l = 0.0;
    size_t n_i = 0u, n_l = 0u;
    for (size_t i = 0u; i < n; ++i) {
        if (frames[i].tick < HOLD_TICKS + 100u) {
            continue;
        }
        if ((frames[i].flags & TLM_FLAG_SHADOW_ACTIVE) != 0u) {
            sum_i += (double)frames[i].innovation * (double)frames[i].innovation;
            n_i++;
        }
        if ((frames[i].flags & TLM_FLAG_LOOKAHEAD_ERR) != 0u) {
            sum_l += (double)frames[i].lookahead_err * (double)frames[i].lookahead_err;
            n_l++;
        }
    }
    CHECK(n_i > 2500u && n_l > 2500u);
    *rms_innovation = n_i > 0u ? sqrt(sum_i / (double)n_i) : (double)INFINITY;
    *rms_lookahead = n_l > 0u ? sqrt(sum_l / (double)n_l) : (double)INFINITY;
}

/* An encoder 0.05 rad off and 4 ms late: told so, the shadow's innovation
 * and the look-ahead error are as small as on an ideal encoder (within a
 * count or two of quantisation, the look-ahead within a quarter more);
 * not told, they carry the offset. */
static void test_measurement_effects_like_with_like(void)
{
    double inn_ideal, la_ideal, inn_told, la_told, inn_blind, la_blind;
    run_measured(0.0f, 0u, false, &inn_ideal, &la_ideal);
    run_measured(0.05f, 4u, true, &inn_told, &la_told);
    run_measured(0.05f, 4u, false, &inn_blind, &la_blind);
    printf("  rms innovation / look-ahead error: ideal %.3g / %.3g, offset+delay told %.3g / %.3g, "
           "not told %.3g / %.3g rad\n",
           inn_ideal, la_ideal, inn_told, la_told, inn_blind, la_blind);
    CHECK(inn_told <= inn_ideal + 2.0 * COUNT_RAD);
    CHECK(la_told <= 1.25 * la_ideal + COUNT_RAD);
    CHECK(inn_blind >= 0.03);
    CHECK(la_blind >= 0.03);
}

/* With stride 1 the look-ahead is model_step's RK4 on the same history:
 * bit-identical; with stride 5 (the default) within 1e-3 rad over 50 ms. */
static void test_lookahead_matches_model_steps(void)
{
    model_params p;
    static model_state s, ahead;
    CHECK_EQ_INT(model_preset("poly5_ic1", &p), 0);
    CHECK_EQ_INT(model_init(&s, &p, 1e-3, MODEL_INTEGRATOR_RK4, -1.12f), 0);
    CHECK_EQ_INT(model_lookahead_check(&s, 50u, 1u), 0);
    CHECK_EQ_INT(model_lookahead_check(&s, 50u, 3u), MODEL_LOOKAHEAD_ESTRIDE);
    CHECK_EQ_INT(model_lookahead_check(&s, 50u, 0u), MODEL_LOOKAHEAD_ESTRIDE);
    CHECK_EQ_INT(model_lookahead_check(&s, 110u, 1u), MODEL_LOOKAHEAD_EHORIZON);
    CHECK_EQ_INT(model_lookahead_check(&s, 109u, 1u), 0);
    CHECK_EQ_INT(model_lookahead_check(&s, 0u, 1u), MODEL_LOOKAHEAD_EHORIZON);
    bool identical = true;
    double worst_stride5 = 0.0;
    for (int k = 0; k < 3000; ++k) {
        model_step(&s, 0.0f);
        if (k % 97 != 0) {
            continue;
        }
        model_x one, five;
        model_lookahead(&s, &s.x, 0.0f, 50u, 1u, &one);
        model_lookahead(&s, &s.x, 0.0f, 50u, 5u, &five);
        ahead = s;
        for (int j = 0; j < 50; ++j) {
            model_step(&ahead, 0.0f);
        }
        identical &= memcmp(&one, &ahead.x, sizeof one) == 0;
        worst_stride5 = fmax(worst_stride5, fabs((double)five.phi - (double)ahead.x.phi));
    }
    CHECK(identical);
    printf("  look-ahead stride 5 vs 50 model steps: %.3g rad\n", worst_stride5);
    CHECK(worst_stride5 <= 1e-3);
}

int main(void)
{
    RUN_TEST(test_release_detected_once);
    RUN_TEST(test_estimate_takes_up_the_release);
    RUN_TEST(test_no_release_from_jitter_or_creep);
    RUN_TEST(test_commanded_release_starts_at_measured_angle);
    RUN_TEST(test_shadow_innovation_bounded);
    RUN_TEST(test_shadow_sticks_with_the_plant);
    RUN_TEST(test_lookahead_error_is_measured_minus_predicted);
    RUN_TEST(test_lookahead_accuracy_on_model_log);
    RUN_TEST(test_lookahead_matches_model_steps);
    RUN_TEST(test_measurement_effects_like_with_like);
    return harness_finish("test_fw_predictor");
}
