/* The parameter file: reading, every rejection with its line, exact write-
 * read round trips, and the derived l_ref. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "harness.h"
#include "model.h"
#include "paramfile.h"

static int parse(const char *text, model_params *p, char err[PARAMFILE_ERR_LEN])
{
    const size_t len = strlen(text);
    char *copy = malloc(len ? len : 1);
    memcpy(copy, text, len);
    const int rc = paramfile_parse("p.txt", copy, len, p, err);
    free(copy);
    return rc;
}

static void expect_error(const char *text, int line, const char *reason)
{
    model_params p;
    char err[PARAMFILE_ERR_LEN] = "";
    CHECK_EQ_INT(parse(text, &p, err), -1);
    char prefix[32];
    snprintf(prefix, sizeof prefix, "p.txt:%d: ", line);
    if (!CHECK(strncmp(err, prefix, strlen(prefix)) == 0) || !CHECK(strstr(err, reason) != NULL)) {
        fprintf(stderr, "  wanted '%s...%s', got '%s'\n", prefix, reason, err);
    }
}

static const char *poly5 = "# identified on IC 1\n"
                           "format = rollsim-params 1\n"
                           "structure = vortex   # eq. 47\n"
                           "order = 5\n"
                           "T_s = 0.11\n"
                           "e0 = 1.3e-08\n"
                           "e1 = -0.008324707\n"
                           "e2 = 0.000449291\n"
                           "e3 = -0.001769133\n"
                           "e4 = 0.000536139\n"
                           "e5 = -6.8358e-05\n"
                           "\n"
                           "e6 = 2.501e-06\n";

static void test_read_matches_preset(void)
{
    model_params p, preset;
    char err[PARAMFILE_ERR_LEN];
    CHECK_EQ_INT(parse(poly5, &p, err), 0);
    CHECK_EQ_INT(model_preset("poly5_ic1", &preset), 0);
    CHECK_EQ_INT(p.form, MODEL_CL_VORTEX);
    CHECK_EQ_INT(p.order, 5);
    CHECK_NEAR(p.T_s, 0.11, 0.0);
    for (int i = 0; i < 7; ++i) {
        CHECK_NEAR(p.e[i], preset.e[i], fabs(preset.e[i]) * 1e-7);
    }
    CHECK(p.e[7] == 0.0f && p.e[8] == 0.0f);
    CHECK(memcmp(&p.rig, &preset.rig, sizeof p.rig) == 0);
    CHECK(!p.has_envelope);
    CHECK(p.effects.coulomb_Nm == 0.0f && p.effects.measurement_delay_s == 0.0f);
    CHECK_EQ_INT(model_params_validate(&p, 0.001), MODEL_OK);
}

static void test_static_rig_envelope_effects(void)
{
    model_params p;
    char err[PARAMFILE_ERR_LEN];
    const char *text = "structure=static\norder=2\nT_s=0.1\ne0=0\ne1=-0.008\ne2=0.001\n"
                       "I_w_kgm2 = 0.04\nl_ref_s = 0.003\n"
                       "envelope_xvbr = -0.5 2.25\nenvelope_xvbl =\t0\t1e1\n"
                       "effect.coulomb_Nm = 0.02\neffect.imbalance_phase_rad = -0.1\r\n";
    CHECK_EQ_INT(parse(text, &p, err), 0);
    CHECK_EQ_INT(p.form, MODEL_CL_STATIC);
    CHECK_NEAR(p.rig.I_w_kgm2, 0.04f, 0.0);
    CHECK_NEAR(p.rig.l_ref_s, 0.003f, 0.0);
    CHECK(p.has_envelope);
    CHECK_NEAR(p.envelope_r.min, -0.5, 0.0);
    CHECK_NEAR(p.envelope_r.max, 2.25, 0.0);
    CHECK_NEAR(p.envelope_l.max, 10.0, 0.0);
    CHECK_NEAR(p.effects.coulomb_Nm, 0.02f, 0.0);
    CHECK_NEAR(p.effects.imbalance_phase_rad, -0.1f, 0.0);
}

/* l_ref = sqrt(s_w tan lambda0) / u_inf: halving u_inf doubles it. */
static void test_l_ref_derived_from_geometry(void)
{
    model_params p;
    char err[PARAMFILE_ERR_LEN];
    char text[1024];
    snprintf(text, sizeof text, "%su_inf_mps = 45.5\n", poly5);
    CHECK_EQ_INT(parse(text, &p, err), 0);
    CHECK_NEAR(p.rig.l_ref_s, 2.0 * 0.0031823, 2e-7);
    snprintf(text, sizeof text, "%su_inf_mps = 45.5\nl_ref_s = 0.001\n", poly5);
    CHECK_EQ_INT(parse(text, &p, err), 0);
    CHECK_NEAR(p.rig.l_ref_s, 0.001f, 0.0);
}

static void test_errors(void)
{
    const char *head = "structure = vortex\norder = 1\nT_s = 0.1\ne0 = 0\ne1 = -0.008\ne2 = 0\n";
    char text[1024];
    const struct {
        const char *tail;
        const char *reason;
    } cases[] = {
        {"u_inf_mps 91\n", "'u_inf_mps 91' is not 'key = value'"},
        {"speed = 91\n", "unknown key 'speed'"},
        {"e10 = 1\n", "unknown key 'e10'"},
        {"T_s = 0.2\n", "duplicate key 'T_s' (first on line 3)"},
        {"rho_kgpm3 = 1.2.3\n", "rho_kgpm3: '1.2.3' is not a decimal number"},
        {"rho_kgpm3 = nan\n", "not a decimal number"},
        {"rho_kgpm3 = -inf\n", "not a decimal number"},
        {"rho_kgpm3 = 1e999\n", "number out of range"},
        {"rho_kgpm3 = 1e39\n", "does not fit a float"},
        {"rho_kgpm3 =\n", "rho_kgpm3 has no value"},
        {" = 3\n", "no key before '='"},
        {"e3 = 0.1\n", "e3 is beyond the coefficients of this vortex order-1 structure (e0..e2)"},
        {"envelope_xvbr = 0 1\n", "envelope_xvbr needs envelope_xvbl too"},
        {"envelope_xvbl = 0\n", "envelope_xvbl needs two numbers"},
        {"envelope_xvbl = 0 1 2\n", "needs two numbers"},
        {"format = rollsim-params 2\n", "format 'rollsim-params 2' is not"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        snprintf(text, sizeof text, "%s%s", head, cases[i].tail);
        expect_error(text, 7, cases[i].reason);
    }
    expect_error("structure = helix\n", 1, "structure 'helix' is neither vortex nor static");
    expect_error("order = 0\n", 1, "order must be a whole number from 1 to 7");
    expect_error("order = 8\n", 1, "order must be");
    expect_error("order = 2.5\n", 1, "order must be");
    expect_error("structure = static\norder = 2\nT_s = 0.1\ne0=0\ne1=0\ne2=0\ne3=0\n", 7,
                 "e3 is beyond the coefficients of this static order-2 structure (e0..e2)");
    expect_error("order = 1\nT_s = 0.1\ne0 = 0\n", 3, "required key 'structure' is missing");
    expect_error("structure = vortex\nT_s = 0.1\n", 2, "required key 'order' is missing");
    expect_error("structure = vortex\norder = 1\n# end\n", 3, "required key 'T_s' is missing");
    expect_error("structure = vortex\norder = 2\nT_s = 0.1\ne0=0\ne1=0\ne2=0\n", 6,
                 "coefficient e3 of e0..e3 is missing");
    expect_error("", 1, "required key 'structure' is missing");
}

static void test_nul_byte(void)
{
    static const char text[] = "structure = vortex\nor\0der = 1\n";
    model_params p;
    char err[PARAMFILE_ERR_LEN];
    CHECK_EQ_INT(paramfile_parse("p.txt", text, sizeof text - 1, &p, err), -1);
    CHECK(strcmp(err, "p.txt:2: NUL byte: not a text file") == 0);
}

static char tmpdir[64];

static void round_trip(const model_params *out)
{
    char path[128], err[PARAMFILE_ERR_LEN];
    snprintf(path, sizeof path, "%s/p.txt", tmpdir);
    CHECK_EQ_INT(paramfile_write(path, out, "round trip\nsecond line", err), 0);
    model_params in;
    if (!CHECK_EQ_INT(paramfile_read(path, &in, err), 0)) {
        fprintf(stderr, "  %s\n", err);
        return;
    }
    CHECK(in.form == out->form && in.order == out->order && in.T_s == out->T_s);
    CHECK(memcmp(in.e, out->e, sizeof in.e) == 0);
    CHECK(memcmp(&in.rig, &out->rig, sizeof in.rig) == 0);
    CHECK(memcmp(&in.effects, &out->effects, sizeof in.effects) == 0);
    CHECK(in.has_envelope == out->has_envelope);
    if (out->has_envelope) {
        CHECK(memcmp(&in.envelope_r, &out->envelope_r, sizeof in.envelope_r) == 0);
        CHECK(memcmp(&in.envelope_l, &out->envelope_l, sizeof in.envelope_l) == 0);
    }
    unlink(path);
}

static void test_round_trip_presets(void)
{
    for (uint32_t i = 0; model_preset_name(i) != NULL; ++i) {
        model_params p;
        CHECK_EQ_INT(model_preset(model_preset_name(i), &p), 0);
        round_trip(&p);
    }
}

/* Random bit patterns of every float field, envelope and effects included. */
static void test_round_trip_random(void)
{
    srand(7);
    for (int trial = 0; trial < 300; ++trial) {
        model_params p;
        model_preset("poly5_ic2", &p);
        p.form = trial % 2 ? MODEL_CL_STATIC : MODEL_CL_VORTEX;
        p.order = 1u + (uint32_t)(trial % 7);
        p.T_s = (double)rand() / RAND_MAX * 0.25;
        float *fields[] = {&p.rig.lambda0_rad, &p.rig.l_ref_s, &p.rig.I_w_kgm2,
                           &p.envelope_r.min, &p.envelope_l.max, &p.effects.coulomb_Nm,
                           &p.effects.measurement_delay_s};
        for (size_t k = 0; k < sizeof fields / sizeof fields[0]; ++k) {
            *fields[k] = ldexpf((float)rand() / (float)RAND_MAX - 0.5f, rand() % 60 - 30);
        }
        for (uint32_t k = 0; k < MODEL_MAX_COEFFS; ++k) {
            p.e[k] = k < p.order + 2u - (p.form == MODEL_CL_STATIC)
                         ? ldexpf((float)rand() / (float)RAND_MAX - 0.5f, rand() % 40 - 30)
                         : 0.0f;
        }
        p.has_envelope = trial % 3 == 0;
        if (!p.has_envelope) {
            memset(&p.envelope_r, 0, sizeof p.envelope_r);
            memset(&p.envelope_l, 0, sizeof p.envelope_l);
        }
        round_trip(&p);
    }
}

static void test_file_errors(void)
{
    model_params p;
    char err[PARAMFILE_ERR_LEN];
    CHECK_EQ_INT(paramfile_read("/nonexistent/p.txt", &p, err), -1);
    CHECK(strstr(err, "/nonexistent/p.txt: cannot open") == err);
    model_preset("linear_ic1", &p);
    p.e[1] = NAN;
    char path[128];
    snprintf(path, sizeof path, "%s/nan.txt", tmpdir);
    CHECK_EQ_INT(paramfile_write(path, &p, NULL, err), -1);
    CHECK(strstr(err, "a coefficient is not finite") != NULL);
    CHECK(access(path, F_OK) != 0);
    model_preset("linear_ic1", &p);
    CHECK_EQ_INT(paramfile_write("/nonexistent/p.txt", &p, NULL, err), -1);
    CHECK(strstr(err, "cannot create") != NULL);
}

/* Saved by an editor that writes a byte-order mark: read like without it
 * (a rig log with one always was; on main the file was refused). */
static void test_byte_order_mark(void)
{
    char text[1024];
    snprintf(text, sizeof text, "\xEF\xBB\xBF%s", poly5);
    model_params with, without;
    char err[PARAMFILE_ERR_LEN] = "";
    if (!CHECK_EQ_INT(parse(text, &with, err), 0)) {
        fprintf(stderr, "  %s\n", err);
    }
    CHECK_EQ_INT(parse(poly5, &without, err), 0);
    CHECK(with.T_s == without.T_s && with.e[5] == without.e[5] && with.order == without.order);
    /* only at the very start */
    snprintf(text, sizeof text, "%s\xEF\xBB\xBF", poly5);
    CHECK_EQ_INT(parse(text, &with, err), -1);
}

/* A path of 600 characters: the message keeps its line and its reason
 * (on main the 512-byte buffer held the path alone). */
static void test_long_path_keeps_line_and_reason(void)
{
    char name[601];
    memset(name, 'd', 600);
    name[600] = '\0';
    for (size_t i = 50; i < 600; i += 50) {
        name[i] = '/';
    }
    const char text[] = "format = rollsim-params 1\nT_s = fast\n";
    model_params p;
    char err[PARAMFILE_ERR_LEN] = "";
    CHECK_EQ_INT(paramfile_parse(name, text, sizeof text - 1, &p, err), -1);
    CHECK(strstr(err, ":2: ") != NULL && strstr(err, "T_s") != NULL);
    CHECK(strncmp(err, name, 40) == 0);     /* the start of the path */
    CHECK(strstr(err, "ddd:2: ") != NULL);  /* and its end, before the line */
    CHECK(strlen(err) < PARAMFILE_ERR_LEN);
}

int main(void)
{
    strcpy(tmpdir, "/tmp/test_paramfile.XXXXXX");
    if (mkdtemp(tmpdir) == NULL) {
        perror("mkdtemp");
        return 1;
    }
    RUN_TEST(test_read_matches_preset);
    RUN_TEST(test_static_rig_envelope_effects);
    RUN_TEST(test_l_ref_derived_from_geometry);
    RUN_TEST(test_errors);
    RUN_TEST(test_nul_byte);
    RUN_TEST(test_round_trip_presets);
    RUN_TEST(test_round_trip_random);
    RUN_TEST(test_file_errors);
    RUN_TEST(test_byte_order_mark);
    RUN_TEST(test_long_path_keeps_line_and_reason);
    rmdir(tmpdir);
    return harness_finish("test_paramfile");
}
