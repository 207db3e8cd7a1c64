/*
 * Every row of model/effects.def, walked: set non-zero, each row must come
 * through the `param` command, the parameter file and the stored block
 * unchanged, obey its sign rule in validation, act as its kind says (a
 * torque moves the float model's release, a shape changes the torque of its
 * row, a measurement effect changes only the reported angle), and either
 * reach the fixed-point model (which then follows the float model within
 * two encoder counts, where the effect alone moves the release by more) or
 * be refused there. A row added to the table and forgotten in one of these
 * places fails here.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "command_staging.h"
#include "effect_table.h"
#include "fixed/model_q.h"
#include "harness.h"
#include "measurement.h"
#include "model.h"
#include "param_block.h"
#include "paramfile.h"

#define DT_S 1e-3
#define STEPS 1000u /* 1 s of a release */
/* Release angles: the paper's, and a small one near the equilibrium,
 * where the aerodynamic torque is small beside an effect's. */
static const float releases[] = {-1.12f, 0.01f};
#define N_RELEASES (sizeof releases / sizeof releases[0])
/* One count of the 16384-count encoder, rad. */
#define COUNT_RAD (2.0 * 3.14159265358979323846 / 16384.0)

/* The value each row is set to: inside every format and physical rule
 * when the other rows are zero, and large enough to show; a shape, and the
 * row it changes, larger, so that the change shows. */
#define ROW_VALUE 0.05
#define SHAPE_VALUE 2.0
#define SHAPED_VALUE 0.5

static char tmpdir[64];
static model_state model;
static model_q_state fixed;
static float phi_with[STEPS], phi_without[STEPS];

static const model_effect_row *row_of(size_t i)
{
    return &model_effect_rows[i];
}

static void preset(model_params *p)
{
    CHECK_EQ_INT(model_preset("poly5_ic1", p), MODEL_OK);
}

/* The set with row i at v (and, for a shape, the row it changes set). */
static void with_row(size_t i, double v, model_params *p)
{
    preset(p);
    *model_effect_field(&p->effects, i) = (real_t)v;
    if (row_of(i)->kind == MODEL_EFFECT_SHAPE) {
        *model_effect_field(&p->effects, (size_t)row_of(i)->shapes) = (real_t)SHAPED_VALUE;
    }
}

/* The set without row i (a shape's row kept). */
static void without_row(size_t i, model_params *p)
{
    with_row(i, 0.0, p);
}

static void test_keys_are_effect_dot_name(void)
{
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        char key[64];
        snprintf(key, sizeof key, "effect.%s", row_of(i)->name);
        CHECK(strcmp(row_of(i)->key, key) == 0);
        CHECK(row_of(i)->unit[0] != '\0');
        CHECK(i == 0u || row_of(i)->offset > row_of(i - 1u)->offset);
    }
}

static void test_param_command(void)
{
    const command_limits limits = {1.0f, 1000.0f, -1.4f, 1.4f};
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        char line[CMD_LINE_MAX + 1];
        snprintf(line, sizeof line, "param %s %.17g", row_of(i)->key, ROW_VALUE);
        command c;
        if (!CHECK_EQ_INT(command_parse(line, strlen(line), &limits, &c), CMD_OK)) {
            fprintf(stderr, "  row %s\n", row_of(i)->key);
            continue;
        }
        model_params p, expected;
        preset(&p);
        preset(&expected);
        *model_effect_field(&expected.effects, i) = (real_t)ROW_VALUE;
        const char *what = NULL;
        CHECK_EQ_INT(command_staging_apply(&p, &c, &what), CMD_OK);
        CHECK(memcmp(&p.effects, &expected.effects, sizeof p.effects) == 0);
    }
}

static void test_parameter_file(void)
{
    char path[128], err[PARAMFILE_ERR_LEN];
    snprintf(path, sizeof path, "%s/p.txt", tmpdir);
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        model_params out, in;
        preset(&out);
        *model_effect_field(&out.effects, i) = (real_t)ROW_VALUE;
        CHECK_EQ_INT(paramfile_write(path, &out, NULL, err), 0);
        if (!CHECK_EQ_INT(paramfile_read(path, &in, err), 0)) {
            fprintf(stderr, "  %s\n", err);
            continue;
        }
        CHECK(memcmp(&in.effects, &out.effects, sizeof in.effects) == 0);
        /* and read as written by hand, with the row's key */
        char text[512];
        snprintf(text, sizeof text, "structure = vortex\norder = 1\nT_s = 0.1\ne0 = 0\ne1 = -0.008\n"
                 "e2 = -0.0009\n%s = %.17g\n", row_of(i)->key, ROW_VALUE);
        CHECK_EQ_INT(paramfile_parse("hand.txt", text, strlen(text), &in, err), 0);
        CHECK(model_effect_value(&in.effects, i) == (real_t)ROW_VALUE);
    }
    unlink(path);
}

static void test_stored_block(void)
{
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        model_params out, in;
        preset(&out);
        *model_effect_field(&out.effects, i) = (real_t)ROW_VALUE;
        uint8_t block[PARAM_BLOCK_SIZE];
        CHECK_EQ_INT(param_block_encode(&out, block), PARAM_BLOCK_SIZE);
        int model_error = 0;
        CHECK_EQ_INT(param_block_decode(block, sizeof block, DT_S, &in, &model_error),
                     PARAM_BLOCK_OK);
        CHECK(memcmp(&in.effects, &out.effects, sizeof in.effects) == 0);
    }
}

static void test_sign_rules(void)
{
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        model_params p;
        preset(&p);
        *model_effect_field(&p.effects, i) = (real_t)-ROW_VALUE;
        CHECK_EQ_INT(model_params_validate(&p, DT_S),
                     row_of(i)->sign == MODEL_EFFECT_NONNEG ? MODEL_EEFFECT : MODEL_OK);
        *model_effect_field(&p.effects, i) = NAN;
        CHECK_EQ_INT(model_params_validate(&p, DT_S), MODEL_ENONFINITE);
        if (row_of(i)->at_least == MODEL_EFFECT_NO_ROW) {
            continue;
        }
        real_t *floor = model_effect_field(&p.effects, (size_t)row_of(i)->at_least);
        *model_effect_field(&p.effects, i) = (real_t)ROW_VALUE;
        *floor = (real_t)(2.0 * ROW_VALUE);
        CHECK_EQ_INT(model_params_validate(&p, DT_S), MODEL_EEFFECT);
        *floor = (real_t)ROW_VALUE;
        CHECK_EQ_INT(model_params_validate(&p, DT_S), MODEL_OK);
        *model_effect_field(&p.effects, i) = REAL_C(0.0); /* zero: no rule */
        CHECK_EQ_INT(model_params_validate(&p, DT_S), MODEL_OK);
    }
}

/* The float release from phi0, RK4 or Euler, into phi[]. */
static void float_release(const model_params *p, model_integrator integrator, float phi0,
                          float *phi)
{
    CHECK_EQ_INT(model_init(&model, p, DT_S, integrator, phi0), MODEL_OK);
    for (uint32_t k = 0u; k < STEPS; ++k) {
        model_step(&model, 0.0f);
        phi[k] = model.x.phi;
    }
}

static double largest_difference(const float *a, const float *b)
{
    double worst = 0.0;
    for (uint32_t k = 0u; k < STEPS; ++k) {
        worst = fmax(worst, fabs((double)a[k] - (double)b[k]));
    }
    return worst;
}

/* A torque or a shape moves one of the releases by more than four counts
 * with either integrator, and turns the effect path on; a measurement
 * effect leaves the motion alone. */
static void test_kinds_act_on_the_model(void)
{
    const model_integrator integrators[] = {MODEL_INTEGRATOR_RK4, MODEL_INTEGRATOR_EULER};
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        model_params with, without;
        with_row(i, row_of(i)->kind == MODEL_EFFECT_SHAPE ? SHAPE_VALUE : ROW_VALUE, &with);
        without_row(i, &without);
        for (size_t j = 0u; j < 2u; ++j) {
            double moved = 0.0;
            bool torque_path = true;
            for (size_t r = 0u; r < N_RELEASES; ++r) {
                float_release(&with, integrators[j], releases[r], phi_with);
                torque_path = torque_path && model.k.has_effect_torque;
                float_release(&without, integrators[j], releases[r], phi_without);
                moved = fmax(moved, largest_difference(phi_with, phi_without));
            }
            if (row_of(i)->kind == MODEL_EFFECT_MEASUREMENT) {
                CHECK(moved == 0.0);
            } else if (!CHECK(moved > 4.0 * COUNT_RAD && torque_path)) {
                fprintf(stderr, "  row %s moved %g rad\n", row_of(i)->key, moved);
            }
        }
        model_state alone;
        model_params only;
        preset(&only);
        *model_effect_field(&only.effects, i) = (real_t)ROW_VALUE;
        CHECK_EQ_INT(model_init(&alone, &only, DT_S, MODEL_INTEGRATOR_EULER, releases[0]),
                     MODEL_OK);
        CHECK(alone.k.has_effect_torque == (row_of(i)->kind == MODEL_EFFECT_TORQUE));
    }
}

/* A measurement effect changes the reported angle of a moving wing; the
 * other kinds do not touch it. */
static void test_measurement_rows(void)
{
    static model_measurement m;
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        model_params p;
        preset(&p);
        *model_effect_field(&p.effects, i) = (real_t)ROW_VALUE;
        CHECK_EQ_INT(model_measurement_init(&m, &p.effects, DT_S, 0.0f), MODEL_OK);
        double worst = 0.0;
        for (uint32_t k = 1u; k <= 200u; ++k) {
            const float phi = 0.5f * (float)k * (float)DT_S; /* 0.5 rad/s */
            worst = fmax(worst, fabs((double)model_measurement_push(&m, phi) - (double)phi));
        }
        if (row_of(i)->kind == MODEL_EFFECT_MEASUREMENT) {
            CHECK(worst > 1e-3);
        } else {
            CHECK(worst == 0.0);
        }
    }
}

/* Converted rows follow the float model within two counts (the effect
 * alone moves it by more: test_kinds_act_on_the_model); the others are
 * refused, never dropped. */
static void test_fixed_point_conversion(void)
{
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        model_params p;
        with_row(i, row_of(i)->kind == MODEL_EFFECT_SHAPE ? SHAPE_VALUE : ROW_VALUE, &p);
        const int err = model_q_init(&fixed, &p, DT_S, MODEL_INTEGRATOR_RK4, releases[0]);
        if (row_of(i)->kind == MODEL_EFFECT_MEASUREMENT) {
            CHECK_EQ_INT(err, MODEL_Q_EUNSUPPORTED);
            continue;
        }
        if (!CHECK_EQ_INT(err, MODEL_OK)) {
            continue;
        }
        const model_integrator integrators[] = {MODEL_INTEGRATOR_RK4, MODEL_INTEGRATOR_EULER};
        for (size_t j = 0u; j < 2u; ++j) {
            for (size_t r = 0u; r < N_RELEASES; ++r) {
                CHECK_EQ_INT(model_q_init(&fixed, &p, DT_S, integrators[j], releases[r]), MODEL_OK);
                float_release(&p, integrators[j], releases[r], phi_with);
                double worst = 0.0;
                for (uint32_t k = 0u; k < STEPS; ++k) {
                    model_q_step(&fixed, 0);
                    const double phi = ldexp((double)fixed.x.phi_q28, -MODEL_Q_ANGLE_FRAC);
                    worst = fmax(worst, fabs(phi - (double)phi_with[k]));
                }
                if (!CHECK(worst < 2.0 * COUNT_RAD)) {
                    fprintf(stderr, "  row %s, integrator %zu, release %g: fixed point %g rad "
                            "from float\n", row_of(i)->key, j, (double)releases[r], worst);
                }
            }
        }
    }
}

int main(void)
{
    strcpy(tmpdir, "/tmp/test_effect_table.XXXXXX");
    if (mkdtemp(tmpdir) == NULL) {
        perror("mkdtemp");
        return 1;
    }
    RUN_TEST(test_keys_are_effect_dot_name);
    RUN_TEST(test_param_command);
    RUN_TEST(test_parameter_file);
    RUN_TEST(test_stored_block);
    RUN_TEST(test_sign_rules);
    RUN_TEST(test_kinds_act_on_the_model);
    RUN_TEST(test_measurement_rows);
    RUN_TEST(test_fixed_point_conversion);
    rmdir(tmpdir);
    return harness_finish("test_effect_table");
}
