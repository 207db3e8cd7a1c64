/*
 * Stick-slip bearing friction (effect.breakaway_Nm) in the float model
 * against an independent check: tests/support/reference_model.c, written
 * apart from model/, integrated by forward Euler at 2 us (its stick angle
 * converges to 1e-5 rad there: 0.028689 at 1 us, 0.028698 at 2 us, 0.028727
 * at 5 us). A wing released inside the breakaway stays put; one released
 * outside sticks at its first rate reversal where the torque at rest is
 * within the breakaway, at the reference's time and angle; the fixed-point
 * model sticks with it.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fixed/model_q.h"
#include "harness.h"
#include "model.h"
#include "support/reference_model.h"

#define PRESET "poly5_ic1"
#define COULOMB_NM 0.1
#define BREAKAWAY_NM 0.4
#define PHI0 (-0.3)
#define DURATION_S 1.0
#define REFERENCE_DT_S 2e-6
/* One count of the 16384-count encoder, rad. */
#define COUNT_RAD (2.0 * 3.14159265358979323846 / 16384.0)

static model_state model;
static model_q_state fixed;

static void stick_slip_params(double coulomb, double breakaway, model_params *p)
{
    CHECK_EQ_INT(model_preset(PRESET, p), MODEL_OK);
    p->effects.coulomb_Nm = (float)coulomb;
    p->effects.breakaway_Nm = (float)breakaway;
}

/* Where the reference sticks: the first reversal held. */
typedef struct {
    reference_reversal stick;
    size_t free_reversals; /* reversals before it, not held */
    double end_phi;        /* at DURATION_S */
} reference_run;

static reference_run run_reference(double dt_s, double coulomb, double breakaway)
{
    reference_run run = {{0.0, 0.0, 0.0, 0}, 0u, 0.0};
    reference_preset rp;
    CHECK_EQ_INT(reference_preset_get(PRESET, &rp), 0);
    const size_t n = (size_t)(DURATION_S / dt_s + 0.5);
    double *phi = malloc((n + 1u) * sizeof *phi), *phidot = malloc((n + 1u) * sizeof *phidot);
    reference_reversal reversals[32];
    size_t count = 0u;
    CHECK(phi != NULL && phidot != NULL);
    CHECK_EQ_INT(reference_euler_friction(&rp, PHI0, dt_s, n, coulomb, breakaway, phi,
                                          phidot, reversals, 32u, &count),
                 0);
    for (size_t i = 0u; i < count && i < 32u; ++i) {
        if (reversals[i].stuck) {
            run.stick = reversals[i];
            break;
        }
        run.free_reversals++;
    }
    run.end_phi = phi[n];
    free(phi);
    free(phidot);
    return run;
}

/* The torque on the wing at rest at phi0, from the reference. */
static double reference_torque_at_rest(double phi0)
{
    reference_preset rp;
    CHECK_EQ_INT(reference_preset_get(PRESET, &rp), 0);
    return reference_rest_torque(&rp, phi0);
}

static void test_released_inside_the_breakaway_stays_put(void)
{
    const double phi0 = 0.003;
    const double at_rest = fabs(reference_torque_at_rest(phi0));
    CHECK(at_rest > 0.02 && at_rest < 0.05); /* the scenario: a small torque */
    const model_integrator integrators[] = {MODEL_INTEGRATOR_RK4, MODEL_INTEGRATOR_EULER};
    for (size_t j = 0u; j < 2u; ++j) {
        model_params p;
        stick_slip_params(0.02, 1.25 * at_rest, &p);
        CHECK_EQ_INT(model_init(&model, &p, 1e-3, integrators[j], (float)phi0), MODEL_OK);
        bool put = true;
        for (int k = 0; k < 2000; ++k) {
            model_step(&model, 0.0f);
            put = put && model.x.phi == (float)phi0 && model.x.phidot == 0.0f && model.stuck;
        }
        CHECK(put);
        /* just outside: it goes */
        stick_slip_params(0.02, 0.8 * at_rest, &p);
        CHECK_EQ_INT(model_init(&model, &p, 1e-3, integrators[j], (float)phi0), MODEL_OK);
        for (int k = 0; k < 20; ++k) {
            model_step(&model, 0.0f);
        }
        CHECK(!model.stuck && fabs((double)model.x.phi - phi0) > 1e-5);
    }
}

/* When and where a run first sticks after moving, and whether it stayed
 * there to the end. */
typedef struct {
    double t_s;
    double phi_rad;
    bool stayed;
    bool moved;
} stick_event;

/* After step k (at t_s) with the wing at phi_rad, stuck or not. */
static void watch(stick_event *e, double t_s, double phi_rad, bool stuck)
{
    e->moved = e->moved || !stuck;
    if (e->moved && stuck && e->t_s < 0.0) {
        e->t_s = t_s;
        e->phi_rad = phi_rad;
        e->stayed = true;
    }
    e->stayed = e->stayed && stuck && phi_rad == e->phi_rad;
}

static stick_event run_float(model_integrator integrator, double dt_s)
{
    stick_event e = {-1.0, 0.0, false, false};
    model_params p;
    stick_slip_params(COULOMB_NM, BREAKAWAY_NM, &p);
    CHECK_EQ_INT(model_init(&model, &p, dt_s, integrator, (float)PHI0), MODEL_OK);
    const uint32_t n = (uint32_t)(DURATION_S / dt_s + 0.5);
    for (uint32_t k = 1u; k <= n; ++k) {
        model_step(&model, 0.0f);
        watch(&e, (double)k * dt_s, (double)model.x.phi, model.stuck && model.x.phidot == 0.0f);
    }
    return e;
}

static stick_event run_fixed(model_integrator integrator, double dt_s)
{
    stick_event e = {-1.0, 0.0, false, false};
    model_params p;
    stick_slip_params(COULOMB_NM, BREAKAWAY_NM, &p);
    CHECK_EQ_INT(model_q_init(&fixed, &p, dt_s, integrator, (float)PHI0), MODEL_OK);
    const uint32_t n = (uint32_t)(DURATION_S / dt_s + 0.5);
    for (uint32_t k = 1u; k <= n; ++k) {
        model_q_step(&fixed, 0);
        watch(&e, (double)k * dt_s, ldexp((double)fixed.x.phi_q28, -MODEL_Q_ANGLE_FRAC),
              fixed.stuck && fixed.x.phidot_q24 == 0);
    }
    return e;
}

static void check_event(const char *what, stick_event got, const reference_run *ref, double t_tol,
                        double phi_tol)
{
    const bool ok = CHECK(got.stayed) && CHECK_NEAR(got.t_s, ref->stick.t_s, t_tol) &&
                    CHECK_NEAR(got.phi_rad, ref->stick.phi_rad, phi_tol);
    if (!ok) {
        fprintf(stderr, "  %s: stuck at %g s, %g rad; reference %g s, %g rad\n", what, got.t_s,
                got.phi_rad, ref->stick.t_s, ref->stick.phi_rad);
    }
}

/*
 * Released outside the breakaway, the wing reverses four times with the
 * torque at rest beyond it (2.9, 1.9, 1.2, 0.69 N m) and sticks at the
 * fifth (0.33 N m), 0.786 s after release at 0.0287 rad. The model sticks
 * within a step of that time and within one count of that angle: RK4 at
 * the board's 1 ms, the fixed-point RK4 at 1 ms. Euler at 10 us (at 0.1 ms
 * its own error is 9e-4 rad here) sticks where the reference's Euler does
 * at that step (0.785600 s, 0.028774 rad): within the step, and 1e-5 rad.
 * The fixed-point Euler, whose delay line does not hold 10 us steps,
 * sticks where the float Euler does at 0.5 ms.
 */
static void test_sticks_at_the_first_reversal_within_the_breakaway(void)
{
    const reference_run ref = run_reference(REFERENCE_DT_S, COULOMB_NM, BREAKAWAY_NM);
    CHECK_EQ_INT(ref.free_reversals, 4);
    CHECK(ref.stick.stuck && fabs(ref.stick.torque_Nm) <= BREAKAWAY_NM);
    CHECK_NEAR(ref.end_phi, ref.stick.phi_rad, 0.0); /* held to the end */
    check_event("float RK4 1 ms", run_float(MODEL_INTEGRATOR_RK4, 1e-3), &ref, 1e-3, COUNT_RAD);
    const reference_run ref_euler = run_reference(1e-5, COULOMB_NM, BREAKAWAY_NM);
    check_event("float Euler 10 us", run_float(MODEL_INTEGRATOR_EULER, 1e-5), &ref_euler, 1e-5,
                1e-5);
    check_event("fixed RK4 1 ms", run_fixed(MODEL_INTEGRATOR_RK4, 1e-3), &ref, 1e-3, COUNT_RAD);
    const stick_event euler = run_float(MODEL_INTEGRATOR_EULER, 5e-4);
    const reference_run float_euler = {{euler.t_s, euler.phi_rad, 0.0, 1}, 4u, euler.phi_rad};
    CHECK(euler.stayed);
    check_event("fixed Euler 0.5 ms", run_fixed(MODEL_INTEGRATOR_EULER, 5e-4), &float_euler, 5e-4,
                COUNT_RAD);
}

/* Without the breakaway the same wing keeps moving: the sticking is the
 * effect's, not the Coulomb friction's. */
static void test_no_breakaway_no_sticking(void)
{
    const reference_run ref = run_reference(REFERENCE_DT_S, COULOMB_NM, 0.0);
    CHECK(!ref.stick.stuck);
    model_params p;
    stick_slip_params(COULOMB_NM, 0.0, &p);
    CHECK_EQ_INT(model_init(&model, &p, 1e-3, MODEL_INTEGRATOR_RK4, (float)PHI0), MODEL_OK);
    for (int k = 0; k < 1000; ++k) {
        model_step(&model, 0.0f);
        CHECK(!model.stuck);
    }
    CHECK(fabs((double)model.x.phi - ref.end_phi) < 4.0 * COUNT_RAD);
}

int main(void)
{
    RUN_TEST(test_released_inside_the_breakaway_stays_put);
    RUN_TEST(test_sticks_at_the_first_reversal_within_the_breakaway);
    RUN_TEST(test_no_breakaway_no_sticking);
    return harness_finish("test_stick_slip");
}
