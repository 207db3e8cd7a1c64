/*
 * The control tick of the FPU-less image (firmware/fixed/app_q.c) through
 * the fake HAL, on synthetic releases: the encoder fed from the float64
 * model (the plant), quantised to the 16384-count encoder.
 * - The tick's shadow prediction stays within 2 counts of the float64
 *   model over 3 s from each preset's release angle, X_vb within 1e-3
 *   (issue 7), and the detected release is dated within a tick.
 * - The integrator choice: fixed RK4 and fixed Euler at 1 ms against the
 *   converged solution (float64 RK4 at 0.1 ms).
 * - Every telemetry frame decodes with the host decoder to the values the
 *   tick had (positions fed, prediction, flags, sequence).
 * - The hold law saturates; a fault latches the torque to zero; the
 *   commands (status, preset/commit, mode hold/start, reset) work.
 * - Stored parameters (param_store.h on the NOR fake): boot takes the
 *   newest saved set, a save cut at any flash operation boots the old set
 *   or the new one whole, save is refused with the servo on, a failing
 *   flash says where, and the tick comes back in step after the erase.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixed/app_q.h"
#include "host/flash_fake.h"
#include "host/hal_fake.h"
#include "param_block.h"
#include "harness.h"
#include "telemetry.h"
#include "test_fixed_reference.h"

#define PI 3.14159265358979323846
#define COUNTS_PER_RAD (16384.0 / (2.0 * PI))
#define DT_S 1e-3
#define REST_TICKS 300u
#define RELEASE_STEPS 3000u
#define REF_STEPS (RELEASE_STEPS + 200u)
#define PHI_TOL (2.0 / COUNTS_PER_RAD)
#define XVB_TOL 1e-3

static app_q a;
static double ref_phi[REF_STEPS], ref_xvb_r[REF_STEPS], ref_xvb_l[REF_STEPS];
static int32_t fed[REST_TICKS + REF_STEPS];
/* After each tick: the shadow's angle, and whether it was at the tick's
 * time (running, no catch-up step owed). */
static q31_t shadow_phi_q28[REST_TICKS + REF_STEPS];
static bool shadow_live[REST_TICKS + REF_STEPS];

static int32_t counts_of(double phi)
{
    return (int32_t)lround(phi * COUNTS_PER_RAD);
}

static double from_q(q31_t x, int frac)
{
    return ldexp((double)x, -frac);
}

static void tick_at(int32_t counts)
{
    hal_fake_encoder_set_position(counts);
    app_q_control_tick(&a);
}

/* The app with the set of c (a preset and its effects) active. */
static const fixed_ref_case poly5_ic1 = {.preset = "poly5_ic1"};

static void fresh_app(const fixed_ref_case *c)
{
    hal_fake_reset();
    app_q_config cfg;
    CHECK_EQ_INT(app_q_config_default(&cfg), 0);
    CHECK_EQ_INT(app_q_init(&a, &cfg), 0);
    model_params p;
    CHECK_EQ_INT(model_preset(c->preset, &p), MODEL_OK);
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        *model_effect_field(&p.effects, i) = (float)c->effects[i];
    }
    CHECK_EQ_INT(model_q_consts_make(&p, DT_S, &a.consts[0]), MODEL_OK);
}

typedef struct {
    double phi, xvb;    /* worst deviation of the shadow from float64 */
    int32_t date_error; /* shadow steps minus ticks since the true release */
    uint32_t ticks;     /* ticks run */
    uint32_t compared;  /* shadow states compared */
} release_run;

/* Rest, then the plant's release at tick REST_TICKS; the shadow compared
 * to the float64 model from its own start at every step it reaches. */
static release_run run_release(const fixed_ref_case *c, double phi0_nominal)
{
    release_run r = {0.0, 0.0, 0, 0u, 0u};
    fresh_app(c);
    const int32_t counts0 = counts_of(phi0_nominal);
    const double phi0 = from_q(q_scale_apply(counts0, a.cfg.rad_per_count), MODEL_Q_ANGLE_FRAC);
    CHECK_EQ_INT(fixed_ref_trajectory_f64(c, DT_S, (int)MODEL_INTEGRATOR_RK4, phi0, REF_STEPS,
                                          ref_phi, ref_xvb_r, ref_xvb_l),
                 MODEL_OK);
    for (uint32_t i = 0u; i < REST_TICKS + REF_STEPS; ++i) {
        const int32_t pos = i <= REST_TICKS ? counts0 : counts_of(ref_phi[i - REST_TICKS - 1u]);
        fed[i] = pos;
        tick_at(pos);
        r.ticks = i + 1u;
        shadow_live[i] = a.shadow_active && a.shadow_owed == 0u;
        shadow_phi_q28[i] = a.shadow.x.phi_q28;
        if (!a.shadow_active || a.shadow_owed != 0u) {
            continue;
        }
        const uint32_t s = a.shadow.step;
        if (s == 0u || s > RELEASE_STEPS) {
            break;
        }
        const double dphi = fabs(from_q(a.shadow.x.phi_q28, MODEL_Q_ANGLE_FRAC) - ref_phi[s - 1u]);
        const double dr = fabs(from_q(a.shadow.out.xvb_r_q27, MODEL_Q_X_FRAC) - ref_xvb_r[s - 1u]);
        const double dl = fabs(from_q(a.shadow.out.xvb_l_q27, MODEL_Q_X_FRAC) - ref_xvb_l[s - 1u]);
        r.phi = dphi > r.phi ? dphi : r.phi;
        r.xvb = dr > r.xvb ? dr : r.xvb;
        r.xvb = dl > r.xvb ? dl : r.xvb;
        r.compared++;
        r.date_error = (int32_t)s - (int32_t)(i - REST_TICKS);
    }
    printf("%-10s phi0 %+.2f: shadow vs float64 max |dphi| %.3f counts, |dX_vb| %.3g, "
           "%u steps compared, release dated back %u steps, dating error %d\n",
           c->preset, phi0_nominal, r.phi * COUNTS_PER_RAD, r.xvb, r.compared, a.release_lag,
           r.date_error);
    return r;
}

static const struct {
    const char *preset;
    double phi0;
} releases[] = {
    {"linear_ic1", -1.12}, {"poly5_ic1", -1.12}, {"linear_ic2", -0.89}, {"poly5_ic2", -0.89}};

static void check_prediction(release_run r)
{
    CHECK_EQ_INT(a.counters.releases, 1u);
    CHECK(r.compared >= RELEASE_STEPS - 60u);
    CHECK(r.phi <= PHI_TOL);
    CHECK(r.xvb <= XVB_TOL);
    CHECK(r.date_error >= -1 && r.date_error <= 1);
    CHECK_EQ_INT(a.faults, 0u);
    CHECK(!a.shadow_fault);
}

static void test_prediction_within_two_counts(void)
{
    for (unsigned i = 0u; i < sizeof releases / sizeof releases[0]; ++i) {
        const fixed_ref_case c = {.preset = releases[i].preset};
        check_prediction(run_release(&c, releases[i].phi0));
    }
}

/* Stick-slip in the shadow: the plant (float64) sticks at 0.786 s after a
 * release from -0.3 rad (tests/test_stick_slip.c); the shadow, given the
 * same effects, follows it within two counts and sticks with it. */
static void test_stick_slip_shadow_within_two_counts(void)
{
    const fixed_ref_case c = {.preset = "poly5_ic1",
                              .effects = {[MODEL_EFFECT_ROW_coulomb_Nm] = 0.1,
                                          [MODEL_EFFECT_ROW_breakaway_Nm] = 0.4}};
    check_prediction(run_release(&c, -0.3));
    CHECK(a.shadow.stuck && a.shadow.x.phidot_q24 == 0);
}

/* Why RK4: both fixed-point integrators at the tick's 1 ms against the
 * converged solution. RK4 is inside 2 counts, Euler is not near it. */
static model_q_state q;
static double fine_phi[10u * RELEASE_STEPS], fine_xr[10u * RELEASE_STEPS], fine_xl[10u * RELEASE_STEPS];

static double worst_vs_converged(model_integrator integrator)
{
    model_params p;
    CHECK_EQ_INT(model_preset("poly5_ic1", &p), MODEL_OK);
    CHECK_EQ_INT(model_q_init(&q, &p, DT_S, integrator, -1.12f), MODEL_OK);
    double worst = 0.0;
    for (uint32_t i = 0u; i < RELEASE_STEPS; ++i) {
        model_q_step(&q, 0);
        const double d = fabs(from_q(q.x.phi_q28, MODEL_Q_ANGLE_FRAC) - fine_phi[10u * i + 9u]);
        worst = d > worst ? d : worst;
    }
    return worst;
}

static void test_integrator_choice(void)
{
    const fixed_ref_case c = {.preset = "poly5_ic1"};
    CHECK_EQ_INT(fixed_ref_trajectory_f64(&c, DT_S / 10.0, (int)MODEL_INTEGRATOR_RK4,
                                          (double)-1.12f, 10u * RELEASE_STEPS, fine_phi, fine_xr,
                                          fine_xl),
                 MODEL_OK);
    const double rk4 = worst_vs_converged(MODEL_INTEGRATOR_RK4);
    const double euler = worst_vs_converged(MODEL_INTEGRATOR_EULER);
    printf("poly5_ic1 -1.12, 3 s at 1 ms against float64 RK4 at 0.1 ms: fixed RK4 %.3f counts, "
           "fixed Euler %.0f counts (%.3f rad)\n",
           rk4 * COUNTS_PER_RAD, euler * COUNTS_PER_RAD, euler);
    CHECK(rk4 <= PHI_TOL);
    CHECK(euler > 100.0 * PHI_TOL);
}

static float f32(q31_t v, int frac)
{
    return ldexpf((float)v, -frac);
}

static void test_telemetry_decodes(void)
{
    const release_run run = run_release(&poly5_ic1, -1.12);
    size_t len = 0u;
    const uint8_t *wire = hal_fake_uart_tx(&len);
    tlm_stream st;
    tlm_stream_init(&st);
    uint32_t records = 0u, bad = 0u, releases_seen = 0u, pos_wrong = 0u, phi_wrong = 0u,
             pred_wrong = 0u, pred_checked = 0u;
    for (size_t i = 0u; i < len; ++i) {
        tlm_frame_kind kind;
        tlm_record rec;
        tlm_reply rep;
        uint64_t start;
        if (!tlm_stream_push(&st, wire[i], &kind, &rec, &rep, &start)) {
            continue;
        }
        if (kind != TLM_FRAME_RECORD) {
            bad++;
            continue;
        }
        if (rec.seq != records || rec.tick != records) {
            bad++;
        }
        if (rec.enc_position != fed[records]) {
            pos_wrong++;
        }
        const q31_t phi_q28 = q_scale_apply(fed[records], a.cfg.rad_per_count);
        if (rec.phi_meas != f32(phi_q28, MODEL_Q_ANGLE_FRAC)) {
            phi_wrong++;
        }
        releases_seen += (rec.flags & TLM_FLAG_RELEASE) != 0u;
        /* Every frame, the catch-up after the release included: the
         * prediction is the shadow's own angle at that tick, bit for bit,
         * and flagged active exactly when the shadow was at the tick's
         * time; 0 and unflagged otherwise. */
        const bool live = shadow_live[records];
        const float expected_pred = live ? f32(shadow_phi_q28[records], MODEL_Q_ANGLE_FRAC) : 0.0f;
        if (((rec.flags & TLM_FLAG_SHADOW_ACTIVE) != 0u) != live ||
            rec.phi_pred != expected_pred) {
            pred_wrong++;
        }
        if (live) {
            pred_checked++;
            if (fabs((double)rec.innovation - ((double)rec.phi_meas - (double)rec.phi_pred)) > 1e-6) {
                pred_wrong++;
            }
        }
        if (rec.torque_Nm != 0.0f || rec.servo_mode != 0u || rec.period_us != 1000u ||
            rec.lookahead != 0.0f || (rec.flags & TLM_FLAG_FAULT) != 0u) {
            bad++;
        }
        records++;
    }
    CHECK_EQ_INT(records, a.counters.tlm_sent);
    CHECK_EQ_INT(records, run.ticks);
    CHECK_EQ_INT(bad, 0u);
    CHECK_EQ_INT(pos_wrong, 0u);
    CHECK_EQ_INT(phi_wrong, 0u);
    CHECK_EQ_INT(releases_seen, 1u);
    CHECK(pred_checked > RELEASE_STEPS - 100u);
    CHECK_EQ_INT(pred_wrong, 0u);
}

/* The law's terms one at a time against the rig's constants (I_w, the
 * moment per unit C_l, bearing friction), the integral and its anti
 * wind-up, the limit. */
static void test_hold_law_terms_and_limit(void)
{
    model_params p;
    CHECK_EQ_INT(model_preset("poly5_ic1", &p), MODEL_OK);
    const double I = (double)p.rig.I_w_kgm2, fc = (double)p.rig.f_c_kgm2ps;
    const double u_inf = (double)p.rig.u_inf_mps;
    const double qsb = 0.5 * (double)p.rig.rho_kgpm3 * u_inf * u_inf * (double)p.rig.s_w_m2 *
                       (double)p.rig.b_w_m;
    const double w = 30.0;
    servo_q_hold h;
    CHECK_EQ_INT(servo_q_hold_make(0.2, w, &p, DT_S, 5.0, &h), 0);
    bool sat = false;
    q31_t integral = 0;
    /* 0.01 rad off, at rest: -3 I w^2 e, inside the limit; the integral
     * takes e dt */
    q31_t u = servo_q_hold_torque_I(&h, Q_LIT(0.21, 28), 0, 0, 0, &integral, &sat);
    CHECK_NEAR(from_q(u, 24), -3.0 * I * w * w * 0.01, 1e-6);
    CHECK(!sat);
    CHECK_NEAR(from_q(integral, 28), 0.01 * DT_S, 1e-8);
    /* the integral's own term: -I w^3 int e */
    u = servo_q_hold_torque_I(&h, Q_LIT(0.2, 28), 0, 0, 0, &integral, &sat);
    /* (to one step of the integral's Q3.28: I w^3 2^-28 = 3.1e-6 N m) */
    CHECK_NEAR(from_q(u, 24), -I * w * w * w * 0.01 * DT_S, 4e-6);
    integral = 0;
    /* moving at 1 rad/s: -(3 I w - f_c) */
    u = servo_q_hold_torque_I(&h, Q_LIT(0.2, 28), Q_LIT(1.0, 24), 0, 0, &integral, &sat);
    CHECK_NEAR(from_q(u, 24), -(3.0 * I * w - fc), 1e-6);
    /* the aerodynamic moment q s b C_l and the effects' torque cancelled */
    u = servo_q_hold_torque_I(&h, Q_LIT(0.2, 28), 0, Q_LIT(0.001, 29), 0, &integral, &sat);
    CHECK_NEAR(from_q(u, 24), -qsb * 0.001, 1e-6);
    u = servo_q_hold_torque_I(&h, Q_LIT(0.2, 28), 0, 0, Q_LIT(-0.1, 24), &integral, &sat);
    CHECK_NEAR(from_q(u, 24), 0.1, 1e-6);
    /* 1 rad off: far beyond 5 N m, both signs; no wind-up while cut */
    integral = 0;
    u = servo_q_hold_torque_I(&h, Q_LIT(1.2, 28), 0, 0, 0, &integral, &sat);
    CHECK_EQ_INT(u, -Q_LIT(5.0, 24));
    CHECK(sat);
    CHECK_EQ_INT(integral, 0);
    u = servo_q_hold_torque_I(&h, Q_LIT(-0.8, 28), Q_LIT(-100.0, 24), 0, 0, &integral, &sat);
    CHECK_EQ_INT(u, Q_LIT(5.0, 24));
    CHECK(sat);
    /* the extremes of every format do not wrap */
    u = servo_q_hold_torque_I(&h, INT32_MIN, INT32_MIN, INT32_MIN, INT32_MIN, &integral, &sat);
    CHECK_EQ_INT(u, Q_LIT(5.0, 24));
    q_scale duty;
    CHECK_EQ_INT(servo_q_duty_scale_make(5.0, &duty), 0);
    CHECK_EQ_INT(servo_q_duty_I(Q_LIT(5.0, 24), duty), HAL_SERVO_DUTY_MAX);
    CHECK_EQ_INT(servo_q_duty_I(INT32_MIN, duty), -HAL_SERVO_DUTY_MAX);
    CHECK_NEAR(servo_q_duty_I(Q_LIT(1.0, 24), duty), HAL_SERVO_DUTY_MAX / 5.0, 1.0);
}

/* Send a command line, let main handle it and the tick take the request. */
static void send_line(const char *line)
{
    hal_fake_uart_inject_str(line);
    app_q_background(&a);
    tick_at(hal_fake_encoder_reads() > 0u ? a.enc.position : 0);
}

/* The text of the last reply frame sent. */
static void last_reply(char *text, size_t cap)
{
    size_t len = 0u;
    const uint8_t *wire = hal_fake_uart_tx(&len);
    tlm_stream st;
    tlm_stream_init(&st);
    text[0] = '\0';
    for (size_t i = 0u; i < len; ++i) {
        tlm_frame_kind kind;
        tlm_record rec;
        tlm_reply rep;
        uint64_t start;
        if (tlm_stream_push(&st, wire[i], &kind, &rec, &rep, &start) && kind == TLM_FRAME_REPLY) {
            const size_t n = rep.len < cap - 1u ? rep.len : cap - 1u;
            memcpy(text, rep.text, n);
            text[n] = '\0';
        }
    }
}

typedef struct {
    double worst_after; /* max |phi - set| after the settling time */
    double final_error; /* mean phi - set over the last 200 ms */
    double max_torque;
} hold_run;

/* 2 s closed loop: the float64 model as the plant, its angle through the
 * 16384-count encoder, the board's duty back as torque. */
static hold_run run_hold_q(const fixed_ref_case *plant, double phi0, const char *hold_line,
                           double set, double settle_s)
{
    fresh_app(&poly5_ic1);
    CHECK_EQ_INT(fixed_ref_plant_start_f64(plant, DT_S, phi0), 0);
    double phi = phi0;
    for (uint32_t i = 0u; i < 10u; ++i) {
        tick_at(counts_of(phi));
    }
    hal_fake_uart_inject_str(hold_line);
    app_q_background(&a);
    hal_fake_uart_inject_str("start\n");
    app_q_background(&a);
    hold_run r = {0};
    for (uint32_t k = 0u; k < 2000u; ++k) {
        tick_at(counts_of(phi));
        const double u = (double)hal_fake_servo_duty() / HAL_SERVO_DUTY_MAX * 5.0;
        r.max_torque = fmax(r.max_torque, fabs(u));
        phi = fixed_ref_plant_step_f64(u);
        if (k >= settle_s * 1000.0) {
            r.worst_after = fmax(r.worst_after, fabs(phi - set));
        }
        if (k >= 1800u) {
            r.final_error += (phi - set) / 200.0;
        }
    }
    CHECK_EQ_INT(a.mode, SERVO_HOLD);
    return r;
}

/* The M4F's hold test (tests/test_fw_servo.c) on the Q image: with the
 * model right, inside two encoder counts after the settling time. */
static void test_hold_closed_loop(void)
{
    hold_run r = run_hold_q(&poly5_ic1, -1.0, "mode hold 0.15\n", 0.15, 0.6);
    printf("  Q hold 0.15 rad from -1.0: worst |error| after 0.6 s %.3g rad (%.2f counts), peak "
           "torque %.3g N m\n", r.worst_after, r.worst_after * COUNTS_PER_RAD, r.max_torque);
    CHECK(r.worst_after <= 2.0 / COUNTS_PER_RAD);
    CHECK(r.max_torque <= 5.0);
    r = run_hold_q(&poly5_ic1, 0.5, "mode hold -0.2 30\n", -0.2, 0.5);
    printf("  Q hold -0.2 rad (w 30) from 0.5: worst |error| after 0.5 s %.3g rad (%.2f counts)\n",
           r.worst_after, r.worst_after * COUNTS_PER_RAD);
    CHECK(r.worst_after <= 2.0 / COUNTS_PER_RAD);
}

/* The M4F's model-error test: the plant is poly5_ic2, the board believes
 * poly5_ic1, so the cancelled moment is off by q s b dC_l. PD alone would
 * settle off by that over 3 I w^2; the integral removes it, leaving the
 * estimate's own bias, q s b dC_l / (I w_f^2) with the correction's
 * bandwidth w_f = 150 rad/s: checked to 1.5 times that. */
static void test_hold_with_model_error(void)
{
    const double set = 0.15;
    const fixed_ref_case plant = {.preset = "poly5_ic2"};
    const hold_run r = run_hold_q(&plant, -0.5, "mode hold 0.15\n", set, 1.0);
    model_params p;
    CHECK_EQ_INT(model_preset("poly5_ic1", &p), MODEL_OK);
    const double I = (double)p.rig.I_w_kgm2, u_inf = (double)p.rig.u_inf_mps;
    const double qsb = 0.5 * (double)p.rig.rho_kgpm3 * u_inf * u_inf * (double)p.rig.s_w_m2 *
                       (double)p.rig.b_w_m;
    double right[6], believed[6];
    fixed_ref_evaluate_f64(&plant, set, 0.0, 0.0, right);
    fixed_ref_evaluate_f64(&poly5_ic1, set, 0.0, 0.0, believed);
    const double moment_error = qsb * (right[5] - believed[5]);
    const double pd_offset = moment_error / (3.0 * I * 400.0);
    const double estimate_bias = moment_error / (I * 150.0 * 150.0);
    printf("  Q hold 0.15 rad, plant poly5_ic2: final error %.3g rad (PD would leave %.3g, "
           "estimate bias %.3g)\n", r.final_error, pd_offset, estimate_bias);
    CHECK(fabs(pd_offset) > 10.0 / COUNTS_PER_RAD);
    CHECK(fabs(r.final_error) <= 1.5 * fabs(estimate_bias));
}

static void test_hold_runs_and_fault_latches_torque_zero(void)
{
    fresh_app(&poly5_ic1);
    char text[TLM_REPLY_TEXT_MAX + 1u];
    for (uint32_t i = 0u; i < 10u; ++i) {
        tick_at(0);
    }
    send_line("mode hold 0.02 30\n");
    last_reply(text, sizeof text);
    CHECK(strcmp(text, "ok mode") == 0);
    send_line("start\n");
    CHECK_EQ_INT(a.mode, SERVO_HOLD);
    /* The first tick of the hold, 0.02 rad below the setpoint at rest,
     * x1 = 0: 3 I w^2 e less the model's moment q s b C_l(0) (float64) */
    CHECK(hal_fake_servo_enabled());
    {
        model_params p;
        CHECK_EQ_INT(model_preset("poly5_ic1", &p), MODEL_OK);
        const double I = (double)p.rig.I_w_kgm2, u_inf = (double)p.rig.u_inf_mps;
        const double qsb = 0.5 * (double)p.rig.rho_kgpm3 * u_inf * u_inf * (double)p.rig.s_w_m2 *
                           (double)p.rig.b_w_m;
        double ev[6];
        fixed_ref_evaluate_f64(&poly5_ic1, 0.0, 0.0, 0.0, ev);
        const double want = 3.0 * I * 900.0 * 0.02 - qsb * ev[5];
        CHECK_NEAR(hal_fake_servo_duty(), want / 5.0 * HAL_SERVO_DUTY_MAX, 0.002 * HAL_SERVO_DUTY_MAX);
    }
    tick_at(0);
    /* beyond the mechanical limit (1.4 rad = 3650 counts) while running */
    for (int32_t pos = 0; pos <= 3650; pos += 50) {
        tick_at(pos);
    }
    CHECK_EQ_INT(a.faults, 0u);
    CHECK(hal_fake_servo_enabled());
    tick_at(3651);
    CHECK_EQ_INT(a.faults, APP_FAULT_LIMIT);
    CHECK(!hal_fake_servo_enabled());
    CHECK_EQ_INT(hal_fake_servo_duty(), 0);
    CHECK_EQ_INT(a.mode, SERVO_OFF);
    /* back inside: still latched; start refused */
    for (int32_t pos = 3700; pos > 0; pos -= 100) {
        tick_at(pos);
    }
    CHECK_EQ_INT(a.faults, APP_FAULT_LIMIT);
    send_line("start\n");
    last_reply(text, sizeof text);
    CHECK(strncmp(text, "err -10 ", 8) == 0);
    CHECK(!hal_fake_servo_enabled());
    send_line("status\n");
    last_reply(text, sizeof text);
    CHECK(strstr(text, "mode=off") != NULL && strstr(text, "faults=0x00000008") != NULL);
    send_line("reset\n");
    CHECK_EQ_INT(a.faults, 0u);
    send_line("start\n");
    CHECK_EQ_INT(a.mode, SERVO_HOLD);
    CHECK(hal_fake_servo_enabled());
}

static void test_encoder_fault_latches(void)
{
    fresh_app(&poly5_ic1);
    tick_at(0);
    send_line("mode hold 0 30\n");
    send_line("start\n");
    CHECK(hal_fake_servo_enabled());
    /* jumps the wing cannot make, ENCODER_FAULT_RUN in a row */
    for (uint32_t i = 0u; i < ENCODER_FAULT_RUN; ++i) {
        tick_at((i % 2u == 0u) ? 5000 : -5000);
    }
    CHECK((a.faults & APP_FAULT_ENCODER) != 0u);
    CHECK(!hal_fake_servo_enabled());
    CHECK_EQ_INT(a.mode, SERVO_OFF);
}

/* The constants that differ between presets. */
static bool same_consts(const model_q_consts *x, const model_q_consts *y)
{
    bool same = x->delay_steps == y->delay_steps && x->cl.order == y->cl.order &&
                x->cl.e0 == y->cl.e0 && x->cl.e1 == y->cl.e1 && x->cl.first == y->cl.first &&
                x->cl.shift == y->cl.shift;
    for (unsigned i = 0u; i + 1u < MODEL_MAX_ORDER; ++i) {
        same = same && x->cl.horner[i] == y->cl.horner[i];
    }
    return same;
}

static void test_preset_commit_and_release_command(void)
{
    fresh_app(&poly5_ic1);
    char text[TLM_REPLY_TEXT_MAX + 1u];
    tick_at(-2920);
    send_line("preset linear_ic2\n");
    send_line("commit\n");
    last_reply(text, sizeof text);
    CHECK(strcmp(text, "ok commit") == 0);
    CHECK_EQ_INT(a.active_slot, 1u);
    model_params p;
    model_q_consts k;
    CHECK_EQ_INT(model_preset("linear_ic2", &p), MODEL_OK);
    CHECK_EQ_INT(model_q_consts_make(&p, DT_S, &k), MODEL_OK);
    CHECK(same_consts(&a.consts[1], &k));
    send_line("param T_s 1.5\n");
    send_line("commit\n");
    last_reply(text, sizeof text);
    CHECK(strncmp(text, "err -8 ", 7) == 0);
    CHECK_EQ_INT(a.active_slot, 1u);
    send_line("release\n");
    CHECK(a.shadow_active);
    CHECK_EQ_INT(a.shadow.x.phi_q28, q_scale_apply(-2920, a.cfg.rad_per_count));
    CHECK(same_consts(&a.shadow.k, &k));
    send_line("mode chirp 1 1 2 1\n");
    last_reply(text, sizeof text);
    CHECK(strncmp(text, "err -1 ", 7) == 0);
    send_line("lookahead 0.05\n");
    last_reply(text, sizeof text);
    CHECK(strncmp(text, "err -1 ", 7) == 0);
}

/* ---- stored parameters ------------------------------------------------ */

static bool same_set(const model_params *x, const model_params *y)
{
    uint8_t bx[PARAM_BLOCK_SIZE], by[PARAM_BLOCK_SIZE];
    param_block_encode(x, bx);
    param_block_encode(y, by);
    return memcmp(bx, by, sizeof bx) == 0;
}

static model_params preset(const char *name)
{
    model_params p;
    CHECK_EQ_INT(model_preset(name, &p), MODEL_OK);
    return p;
}

/* A power-on: the app initialised on the flash as it is, a few ticks. */
static void boot_q(int32_t position)
{
    hal_fake_reset();
    app_q_config cfg;
    (void)app_q_config_default(&cfg);
    (void)app_q_init(&a, &cfg);
    for (uint32_t i = 0u; i < 3u; ++i) {
        tick_at(position);
    }
}

static bool reply_is(const char *want)
{
    char text[TLM_REPLY_TEXT_MAX + 1u];
    last_reply(text, sizeof text);
    if (strcmp(text, want) != 0) {
        printf("  reply \"%s\", want \"%s\"\n", text, want);
        return false;
    }
    return true;
}

static bool reply_has(const char *want)
{
    char text[TLM_REPLY_TEXT_MAX + 1u];
    last_reply(text, sizeof text);
    if (strstr(text, want) == NULL) {
        printf("  reply \"%s\" lacks \"%s\"\n", text, want);
        return false;
    }
    return true;
}

static void test_boots_on_the_saved_set(void)
{
    flash_fake_reset();
    boot_q(-2920);
    send_line("status\n");
    CHECK(reply_has(" fixed=q31"));
    CHECK(reply_has(" params=preset store=erased,erased"));

    /* A committed set, saved, is what the next boot runs, in both slots
     * of the converted constants. */
    send_line("preset linear_ic2\n");
    send_line("commit\n");
    send_line("save\n");
    CHECK(reply_is("ok save A:1"));
    send_line("save\n");
    CHECK(reply_is("ok save B:2"));
    boot_q(-2920);
    const model_params want = preset("linear_ic2");
    CHECK(same_set(&a.params[a.active_slot], &want));
    model_q_consts k;
    CHECK_EQ_INT(model_q_consts_make(&want, DT_S, &k), MODEL_OK);
    CHECK(same_consts(&a.consts[a.active_slot], &k));
    CHECK_EQ_INT(a.faults, 0u);
    send_line("status\n");
    CHECK(reply_has(" params=B:2 store=1,2"));

    /* Sector B damaged: boot falls back to A's record, and says so. */
    flash_fake_poke(1u, 60u, (uint8_t)(flash_fake_peek(1u, 60u) ^ 0x80u));
    boot_q(-2920);
    CHECK(same_set(&a.params[a.active_slot], &want));
    send_line("status\n");
    CHECK(reply_has(" params=A:1 store=1,crc"));
    flash_fake_reset();
}

/* linear_ic2 saved, then poly5_ic2 saved with the power cut after every
 * single flash operation of that save: each boot runs one of the two sets
 * whole, the new one only once its record is complete. */
static void test_torn_save_boots_old_or_new(void)
{
    const model_params old_set = preset("linear_ic2");
    const model_params new_set = preset("poly5_ic2");
    flash_fake_reset();
    boot_q(0);
    send_line("preset linear_ic2\n");
    send_line("commit\n");
    send_line("save\n");
    CHECK(reply_is("ok save A:1"));
    send_line("preset poly5_ic2\n");
    send_line("commit\n");
    const uint64_t before = flash_fake_ops();
    send_line("save\n");
    CHECK(reply_is("ok save B:2"));
    const uint64_t cost = flash_fake_ops() - before;
    CHECK(cost > 100u);
    uint32_t booted_old = 0u, booted_new = 0u;
    for (uint64_t cut = 0u; cut < cost; ++cut) {
        flash_fake_reset();
        boot_q(0);
        send_line("preset linear_ic2\n");
        send_line("commit\n");
        send_line("save\n");
        send_line("preset poly5_ic2\n");
        send_line("commit\n");
        flash_fake_cut_after(cut);
        send_line("save\n");
        CHECK(reply_has("err -12 flash: save: "));
        flash_fake_power_on();
        boot_q(0);
        CHECK_EQ_INT(a.faults, 0u);
        const model_params *got = &a.params[a.active_slot];
        if (same_set(got, &old_set)) {
            booted_old++;
        } else if (same_set(got, &new_set)) {
            booted_new++;
        } else {
            CHECK(false && "a set neither old nor new");
            break;
        }
    }
    /* Every cut before the CRC's last byte keeps the old set. */
    CHECK(booted_old > 0u);
    CHECK_EQ_INT(booted_old + booted_new, cost);
    flash_fake_reset();
}

static void test_save_refused_with_the_servo_on(void)
{
    flash_fake_reset();
    boot_q(0);
    send_line("mode hold 0\n");
    send_line("start\n");
    CHECK(reply_is("ok start"));
    const uint64_t ops = flash_fake_ops();
    send_line("save\n");
    CHECK(reply_is("err -7 busy: save: servo running, stop first | save"));
    CHECK_EQ_INT(flash_fake_ops(), ops);
    CHECK(hal_fake_servo_enabled());
    send_line("stop\n");
    send_line("save\n");
    CHECK(reply_is("ok save A:1"));
    flash_fake_reset();
}

static void test_save_failure_reply(void)
{
    flash_fake_reset();
    boot_q(0);
    send_line("save\n");
    CHECK(reply_is("ok save A:1"));
    flash_fake_cut_after(40u);
    send_line("save\n");
    CHECK(reply_is("err -12 flash: save: program B: power -20 | save"));
    flash_fake_power_on();
    boot_q(0);
    send_line("status\n");
    CHECK(reply_has(" params=A:1 store=1,crc"));
    flash_fake_reset();
}

/* The erase freezes the board while the wing rolls on (0.77 rad): the
 * tick comes back in step, no jump run, no encoder fault. */
static void wing_rolls_on(void)
{
    hal_fake_encoder_set_position(2000);
}

static void test_tick_resyncs_after_the_erase(void)
{
    flash_fake_reset();
    boot_q(0);
    flash_fake_on_erase(wing_rolls_on);
    hal_fake_uart_inject_str("save\n");
    app_q_background(&a);
    CHECK(reply_is("ok save A:1"));
    for (uint32_t i = 0u; i < 20u; ++i) {
        app_q_control_tick(&a);
    }
    CHECK_EQ_INT(a.faults, 0u);
    CHECK_EQ_INT(a.enc.position, 2000);
    CHECK_EQ_INT(a.counters.enc_jumps, 0u);
    CHECK_NEAR((double)a.track.phi_q28 / (double)(1 << 28), 2000.0 / COUNTS_PER_RAD, PHI_TOL);
    flash_fake_reset();
}

int main(void)
{
    RUN_TEST(test_prediction_within_two_counts);
    RUN_TEST(test_stick_slip_shadow_within_two_counts);
    RUN_TEST(test_integrator_choice);
    RUN_TEST(test_telemetry_decodes);
    RUN_TEST(test_hold_law_terms_and_limit);
    RUN_TEST(test_hold_closed_loop);
    RUN_TEST(test_hold_with_model_error);
    RUN_TEST(test_hold_runs_and_fault_latches_torque_zero);
    RUN_TEST(test_encoder_fault_latches);
    RUN_TEST(test_preset_commit_and_release_command);
    RUN_TEST(test_boots_on_the_saved_set);
    RUN_TEST(test_torn_save_boots_old_or_new);
    RUN_TEST(test_save_refused_with_the_servo_on);
    RUN_TEST(test_save_failure_reply);
    RUN_TEST(test_tick_resyncs_after_the_erase);
    return harness_finish("test_fixed_tick_q");
}
