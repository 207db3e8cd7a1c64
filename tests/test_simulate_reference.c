/*
 * rollsim simulate, end to end, against the independent transcription of
 * MODEL.md: forward Euler at the paper's 0.2 ms, every row within 2e-3 rad.
 * The rollsim under test is the one beside this program's folder
 * (build/VARIANT/tests/.. /rollsim).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "support/reference_model.h"

static char rollsim[4096];
static char csv_path[4200];

static int run_simulation(void)
{
    char cmd[9000];
    snprintf(cmd, sizeof cmd,
             "%s simulate --preset poly5_ic1 --phi0 -1.12 --t-end 3 --dt 0.0002 "
             "--integrator euler --out %s",
             rollsim, csv_path);
    return system(cmd);
}

static void test_csv_matches_independent_model_every_row(void)
{
    if (!CHECK_EQ_INT(run_simulation(), 0)) {
        return;
    }
    FILE *f = fopen(csv_path, "r");
    CHECK(f != NULL);
    if (f == NULL) {
        return;
    }
    char line[1024];
    CHECK(fgets(line, sizeof line, f) != NULL);
    CHECK(strcmp(line, "t_s,phi_rad,phidot_radps,x1,x2,xvb_r,xvb_l,cl\n") == 0);

    const size_t n = 15000;
    double *phi = malloc((n + 1) * sizeof *phi);
    double *phidot = malloc((n + 1) * sizeof *phidot);
    reference_preset ref;
    CHECK_EQ_INT(reference_preset_get("poly5_ic1", &ref), 0);
    if (!CHECK(phi != NULL && phidot != NULL) ||
        !CHECK_EQ_INT(reference_euler(&ref, -1.12, 0.0002, n, phi, phidot), 0)) {
        fclose(f);
        free(phi);
        free(phidot);
        return;
    }
    size_t rows = 0;
    double worst = 0.0, worst_t = 0.0;
    while (fgets(line, sizeof line, f) != NULL) {
        double t, angle;
        if (!CHECK(sscanf(line, "%lf,%lf", &t, &angle) == 2) || !CHECK(rows <= n)) {
            break;
        }
        CHECK_NEAR(t, 0.0002 * (double)rows, 1e-9);
        const double err = fabs(angle - phi[rows]);
        if (err > worst) {
            worst = err;
            worst_t = t;
        }
        rows++;
    }
    fclose(f);
    printf("rollsim simulate vs independent Euler: %zu rows, worst %.2e rad at t = %.4f s\n",
           rows, worst, worst_t);
    CHECK_EQ_INT(rows, n + 1);
    CHECK(worst <= 2e-3);
    free(phi);
    free(phidot);
}

int main(int argc, char **argv)
{
    (void)argc;
    /* argv[0] is build/VARIANT/tests/NAME: rollsim is build/VARIANT/rollsim. */
    snprintf(rollsim, sizeof rollsim, "%s", argv[0]);
    char *slash = strrchr(rollsim, '/');
    if (slash != NULL) {
        *slash = '\0';
        slash = strrchr(rollsim, '/');
    }
    if (slash == NULL) {
        fprintf(stderr, "cannot locate rollsim from %s\n", argv[0]);
        return 1;
    }
    strcpy(slash, "/rollsim");
    snprintf(csv_path, sizeof csv_path, "%s.simulate-reference.csv", argv[0]);
    RUN_TEST(test_csv_matches_independent_model_every_row);
    remove(csv_path);
    return harness_finish("test_simulate_reference");
}
