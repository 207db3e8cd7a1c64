/* Every error code of model_params_validate() and model_init(), reached. */
#include <math.h>
#include <stddef.h>

#include "harness.h"
#include "model.h"

static model_state state;

static model_params poly5(void)
{
    model_params p;
    CHECK_EQ_INT(model_preset("poly5_ic1", &p), MODEL_OK);
    return p;
}

static void test_presets_are_valid_at_firmware_and_paper_steps(void)
{
    for (uint32_t i = 0; model_preset_name(i) != NULL; ++i) {
        model_params p;
        CHECK_EQ_INT(model_preset(model_preset_name(i), &p), MODEL_OK);
        CHECK_EQ_INT(model_params_validate(&p, 0.0002), MODEL_OK);
        CHECK_EQ_INT(model_params_validate(&p, 0.0005), MODEL_OK);
        CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_OK);
    }
    CHECK(model_preset_name(4) == NULL);
}

static void test_unknown_preset(void)
{
    model_params p;
    CHECK_EQ_INT(model_preset("poly5_ic3", &p), MODEL_EPRESET);
}

static void test_nonfinite(void)
{
    model_params p = poly5();
    p.e[3] = NAN;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ENONFINITE);
    p = poly5();
    p.T_s = INFINITY;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ENONFINITE);
    p = poly5();
    p.rig.rho_kgpm3 = NAN;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ENONFINITE);
    p = poly5();
    p.effects.quad_damping_Nms2 = -INFINITY;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ENONFINITE);
    p = poly5();
    p.has_envelope = true;
    p.envelope_l.max = NAN;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ENONFINITE);
    p = poly5();
    CHECK_EQ_INT(model_init(&state, &p, 0.001, MODEL_INTEGRATOR_RK4, NAN), MODEL_ENONFINITE);
}

static void test_T_range(void)
{
    model_params p = poly5();
    p.T_s = 0.0;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ET_RANGE);
    p.T_s = -0.1;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ET_RANGE);
    p.T_s = 0.251;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ET_RANGE);
    p.T_s = 0.25;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_OK);
}

static void test_dt(void)
{
    model_params p = poly5();
    CHECK_EQ_INT(model_params_validate(&p, 0.0), MODEL_EDT);
    CHECK_EQ_INT(model_params_validate(&p, -0.001), MODEL_EDT);
    CHECK_EQ_INT(model_params_validate(&p, NAN), MODEL_EDT);
    CHECK_EQ_INT(model_params_validate(&p, INFINITY), MODEL_EDT);
}

/* Any T of at least two steps is valid; T / dt is split into whole steps
 * and a fraction, which is exactly 0 within 1e-9 (relative) of an integer. */
static void test_delay_split(void)
{
    model_params p = poly5(); /* T = 0.11 s */
    CHECK_EQ_INT(model_init(&state, &p, 0.0003, MODEL_INTEGRATOR_RK4, 0.5f), MODEL_OK);
    CHECK_EQ_INT(state.k.delay_steps, 366);
    CHECK_NEAR(state.k.delay_fraction, 2.0 / 3.0, 1e-6);
    CHECK_EQ_INT(model_init(&state, &p, 0.001 * (1.0 + 1e-10), MODEL_INTEGRATOR_RK4, 0.5f),
                 MODEL_OK);
    CHECK_EQ_INT(state.k.delay_steps, 110);
    CHECK(state.k.delay_fraction == 0.0f);
    CHECK_EQ_INT(model_init(&state, &p, 0.001 * (1.0 + 1e-8), MODEL_INTEGRATOR_RK4, 0.5f),
                 MODEL_OK);
    CHECK_EQ_INT(state.k.delay_steps, 109);
    CHECK_NEAR(state.k.delay_fraction, 1.0 - 110.0 * 1e-8, 1e-7);
    CHECK_EQ_INT(model_params_validate(&p, 0.11 / 1.99), MODEL_EDELAY_CAPACITY);
    CHECK_EQ_INT(model_params_validate(&p, 0.11 / 2.01), MODEL_OK);
    CHECK_EQ_INT(model_params_validate(&p, 0.11 / 2.0), MODEL_OK);
}

static void test_delay_capacity(void)
{
    model_params p = poly5();
    p.T_s = 0.25;
    const double cap = (double)MODEL_DELAY_CAPACITY;
    CHECK_EQ_INT(model_params_validate(&p, 0.25 / (cap - 2.0)), MODEL_OK);
    CHECK_EQ_INT(model_params_validate(&p, 0.25 / (cap - 1.0)), MODEL_EDELAY_CAPACITY);
    /* between samples the next older one is read too */
    CHECK_EQ_INT(model_params_validate(&p, 0.25 / (cap - 2.5)), MODEL_OK);
    CHECK_EQ_INT(model_params_validate(&p, 0.25 / (cap - 1.5)), MODEL_EDELAY_CAPACITY);
    p.T_s = 0.1;
    CHECK_EQ_INT(model_params_validate(&p, 0.1), MODEL_EDELAY_CAPACITY);
    CHECK_EQ_INT(model_params_validate(&p, 0.05), MODEL_OK);
}

static void test_order(void)
{
    model_params p = poly5();
    p.order = 0;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_EORDER);
    p.order = MODEL_MAX_ORDER + 1u;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_EORDER);
    p.order = MODEL_MAX_ORDER;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_OK);
}

static void test_form(void)
{
    model_params p = poly5();
    p.form = (model_cl_form)2;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_EFORM);
}

static void test_rig(void)
{
    model_params p = poly5();
    p.rig.I_w_kgm2 = 0.0f;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ERIG);
    p = poly5();
    p.rig.u_inf_mps = -91.0f;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ERIG);
    p = poly5();
    p.rig.dalpha_rad = 0.6f; /* sigma = sigma0 - dalpha < 0 */
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ERIG);
    p = poly5();
    p.rig.lambda0_rad = 1.6f;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_ERIG);
}

static void test_envelope(void)
{
    model_params p = poly5();
    p.has_envelope = true;
    p.envelope_r = (model_range){-1.0f, 3.0f};
    p.envelope_l = (model_range){2.0f, 1.0f};
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_EENVELOPE);
    p.envelope_l = (model_range){1.0f, 1.0f};
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_OK);
}

static void test_effect_signs(void)
{
    real_t *fields[] = {NULL, NULL, NULL, NULL, NULL};
    for (int i = 0; i < 5; ++i) {
        model_params p = poly5();
        fields[0] = &p.effects.coulomb_Nm;
        fields[1] = &p.effects.stiction_band_radps;
        fields[2] = &p.effects.quad_damping_Nms2;
        fields[3] = &p.effects.imbalance_Nm;
        fields[4] = &p.effects.measurement_delay_s;
        *fields[i] = -0.001f;
        CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_EEFFECT);
    }
    model_params p = poly5();
    p.effects.imbalance_phase_rad = -0.3f; /* a phase may have either sign */
    p.effects.encoder_offset_rad = -0.01f;
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_OK);
}

static void test_integrator(void)
{
    model_params p = poly5();
    CHECK_EQ_INT(model_init(&state, &p, 0.001, (model_integrator)7, -1.0f), MODEL_EINTEGRATOR);
    CHECK_EQ_INT(model_init(&state, &p, 0.001, MODEL_INTEGRATOR_EULER, -1.0f), MODEL_OK);
}

int main(void)
{
    RUN_TEST(test_presets_are_valid_at_firmware_and_paper_steps);
    RUN_TEST(test_unknown_preset);
    RUN_TEST(test_nonfinite);
    RUN_TEST(test_T_range);
    RUN_TEST(test_dt);
    RUN_TEST(test_delay_split);
    RUN_TEST(test_delay_capacity);
    RUN_TEST(test_order);
    RUN_TEST(test_form);
    RUN_TEST(test_rig);
    RUN_TEST(test_envelope);
    RUN_TEST(test_effect_signs);
    RUN_TEST(test_integrator);
    return harness_finish("test_validation");
}
