/*
 * rollsim demo: the paper's release cases (IC 1 to IC 4 with the fifth-order
 * presets, and the linear presets from the IC 1 and IC 2 angles), each
 * simulated over 3 s with RK4 at 1 ms and, to show what the integrator
 * costs, with the paper's forward Euler at 0.2 ms. Writes per case a CSV and
 * an SVG, an overview SVG, and report.md with the equilibrium, period and
 * first peaks beside what the paper states.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "commands.h"
#include "model.h"
#include "release_stats.h"
#include "sim.h"
#include "svgplot.h"
#include "trace_out.h"

#define DEMO_T_END 3.0
#define DEMO_DT_RK4 0.001
#define DEMO_DT_EULER 0.0002
#define DEMO_TAIL 0.5 /* s: the end of the run averaged for the equilibrium */
#define DEMO_PEAKS 4
#define AGREE_RAD 0.03 /* equilibria closer than this to the paper's "agree" */

typedef struct {
    const char *id;     /* file names */
    const char *label;  /* the paper's name of the case */
    const char *preset;
    double phi0;
    double paper_phi_e; /* Tables 3 and 4 */
} demo_case;

static const demo_case cases[] = {
    {"ic1", "IC 1", "poly5_ic1", -1.12, -0.02},
    {"ic2", "IC 2", "poly5_ic2", -0.89, -0.36},
    {"ic3", "IC 3", "poly5_ic1", 1.02, -0.02},
    {"ic4", "IC 4", "poly5_ic2", -0.69, -0.36},
    {"linear_ic1", "IC 1, linear", "linear_ic1", -1.12, -0.02},
    {"linear_ic2", "IC 2, linear", "linear_ic2", -0.89, -0.36},
};
#define N_CASES (sizeof cases / sizeof cases[0])

typedef struct {
    model_params params;
    sim_trace rk4, euler;
    release_root roots[RELEASE_MAX_ROOTS];
    int n_roots;
    double static_eq;   /* the root nearest the RK4 tail mean */
    double tail_mean, tail_swing, euler_tail_mean, euler_max_diff;
    double period;
    size_t crossings;
    double peak_t[DEMO_PEAKS], peak_phi[DEMO_PEAKS];
    size_t n_peaks;
} demo_result;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rollsim demo --out DIR\n\n"
            "Simulates the paper's cases (IC 1..4 with poly5_ic1/2, and linear_ic1/2) over\n"
            "%g s with RK4 at %g s and forward Euler at %g s, and writes DIR/CASE.csv,\n"
            "DIR/CASE.svg, DIR/overview.svg and DIR/report.md (DIR is created if missing).\n",
            DEMO_T_END, DEMO_DT_RK4, DEMO_DT_EULER);
}

/* mkdir -p of everything above dir (dir itself is the set's to create). */
static int make_parent_dirs(const char *dir)
{
    char path[4096];
    const size_t len = strlen(dir);
    if (len == 0 || len >= sizeof path) {
        errno = len == 0 ? ENOENT : ENAMETOOLONG;
        return -1;
    }
    memcpy(path, dir, len + 1);
    for (size_t i = 1; i < len; ++i) {
        if (path[i] == '/') {
            path[i] = '\0';
            if (mkdir(path, 0777) != 0 && errno != EEXIST) {
                return -1;
            }
            path[i] = '/';
        }
    }
    return 0;
}

static int join(char out[4096], const char *dir, const char *name, const char *ext)
{
    const int n = snprintf(out, 4096, "%s/%s%s", dir, name, ext);
    if (n < 0 || n >= 4096) {
        fprintf(stderr, "rollsim demo: %s: path too long\n", dir);
        return -1;
    }
    return 0;
}

static int simulate_case(const demo_case *c, demo_result *r)
{
    char err[SIM_ERR_LEN];
    if (model_preset(c->preset, &r->params) != MODEL_OK) {
        fprintf(stderr, "rollsim demo: no preset %s\n", c->preset);
        return -1;
    }
    sim_config cfg = {&r->params, c->phi0, DEMO_T_END, DEMO_DT_RK4, MODEL_INTEGRATOR_RK4, NULL};
    if (sim_run(&cfg, &r->rk4, err) != 0) {
        fprintf(stderr, "rollsim demo: %s, RK4: %s\n", c->label, err);
        return -1;
    }
    cfg.dt_s = DEMO_DT_EULER;
    cfg.integrator = MODEL_INTEGRATOR_EULER;
    if (sim_run(&cfg, &r->euler, err) != 0) {
        fprintf(stderr, "rollsim demo: %s, Euler: %s\n", c->label, err);
        return -1;
    }
    return 0;
}

static void analyse(demo_result *r)
{
    const sim_trace *tr = &r->rk4;
    const double t_from = DEMO_T_END - DEMO_TAIL;
    release_tail(tr->t_s, tr->phi_rad, tr->n, t_from, &r->tail_mean, &r->tail_swing);
    double unused;
    release_tail(r->euler.t_s, r->euler.phi_rad, r->euler.n, t_from, &r->euler_tail_mean,
                 &unused);
    /* Euler rows every 0.2 ms, RK4 rows every 1 ms: compare where both have one. */
    const size_t ratio = (size_t)floor(DEMO_DT_RK4 / DEMO_DT_EULER + 0.5);
    r->euler_max_diff = 0.0;
    for (size_t i = 0; i < tr->n && i * ratio < r->euler.n; ++i) {
        r->euler_max_diff = fmax(r->euler_max_diff, fabs(r->euler.phi_rad[i * ratio] - tr->phi_rad[i]));
    }
    r->n_roots = release_equilibria(&r->params, -1.5, 1.5, r->roots, RELEASE_MAX_ROOTS);
    r->static_eq = NAN;
    for (int k = 0; k < r->n_roots; ++k) {
        if (isnan(r->static_eq) ||
            fabs(r->roots[k].phi_rad - r->tail_mean) < fabs(r->static_eq - r->tail_mean)) {
            r->static_eq = r->roots[k].phi_rad;
        }
    }
    const double ref = isnan(r->static_eq) ? r->tail_mean : r->static_eq;
    r->period = release_period(tr->t_s, tr->phi_rad, tr->n, ref, &r->crossings);
    r->n_peaks = release_peaks(tr->t_s, tr->phi_rad, tr->n, r->peak_t, r->peak_phi, DEMO_PEAKS);
}

static int write_case_files(const char *dir, const demo_case *c, const demo_result *r)
{
    char csv[4096], svg[4096], err[SIM_ERR_LEN], title[256];
    if (join(csv, dir, c->id, ".csv") != 0 || join(svg, dir, c->id, ".svg") != 0) {
        return -1;
    }
    snprintf(title, sizeof title, "%s: %s released from %.2f rad (RK4, dt = 1 ms)", c->label,
             c->preset, c->phi0);
    if (trace_write(csv, svg, &r->rk4, title, err) != 0) {
        fprintf(stderr, "rollsim demo: %s\n", err);
        return -1;
    }
    return 0;
}

static int write_overview(const char *dir, const demo_result *r)
{
    /* the paper's equilibria as dashed references */
    static const double ends[] = {0.0, DEMO_T_END};
    static const double eq1[] = {-0.02, -0.02}, eq2[] = {-0.36, -0.36};
    svg_series poly[6], linear[4];
    char names[N_CASES][64];
    for (size_t i = 0; i < N_CASES; ++i) {
        snprintf(names[i], sizeof names[i], "%s, %s from %.2f", cases[i].label, cases[i].preset,
                 cases[i].phi0);
        const svg_series s = {r[i].rk4.t_s, r[i].rk4.phi_rad, r[i].rk4.n, names[i], NULL, 0};
        if (i < 4) {
            poly[i] = s;
        } else {
            linear[i - 4] = s;
        }
    }
    const svg_series ref1 = {ends, eq1, 2, "paper phi_e, IC 1 and 3: -0.02", "#888888", 1};
    const svg_series ref2 = {ends, eq2, 2, "paper phi_e, IC 2 and 4: -0.36", "#444444", 1};
    poly[4] = ref1;
    poly[5] = ref2;
    linear[2] = ref1;
    linear[3] = ref2;
    const svg_series integrators[] = {
        {r[0].rk4.t_s, r[0].rk4.phi_rad, r[0].rk4.n, "IC 1, RK4 at 1 ms", NULL, 0},
        {r[0].euler.t_s, r[0].euler.phi_rad, r[0].euler.n, "IC 1, Euler at 0.2 ms", NULL, 1},
    };
    const svg_panel panels[] = {
        {"roll angle phi (rad), fifth order", poly, 6, 0},
        {"roll angle phi (rad), linear", linear, 4, 0},
        {"roll angle phi (rad), integrators", integrators, 2, 0},
    };
    const svg_figure fig = {"The paper's release cases, simulated", "time t (s)", panels, 3};
    char path[4096];
    if (join(path, dir, "overview", ".svg") != 0) {
        return -1;
    }
    if (svg_write(path, &fig) != 0) {
        fprintf(stderr, "rollsim demo: %s: %s\n", path, strerror(errno));
        return -1;
    }
    return 0;
}

/* v rounded for printing with `decimals`, without a "-0.000". */
static double tidy(double v, int decimals)
{
    return fabs(v) < 0.5 * pow(10.0, -decimals) ? 0.0 : v;
}

static void put_roots(FILE *f, const demo_result *r)
{
    for (int k = 0; k < r->n_roots; ++k) {
        fprintf(f, "%s%.3f (%s)", k ? ", " : "", tidy(r->roots[k].phi_rad, 3),
                r->roots[k].slope_per_rad < 0.0 ? "restoring" : "unstable");
    }
    if (r->n_roots == 0) {
        fprintf(f, "none in [-1.5, 1.5]");
    }
}

static void put_report(FILE *f, const demo_result *r)
{
    fprintf(f,
            "# The paper's release cases, simulated\n\n"
            "Written by `rollsim demo`. The model follows `docs/model.md` (physical\n"
            "coefficients = Tables 3 and 4 x 1e-5, reduced roll rate with l_ref = %.7f s).\n"
            "Each case is released at rest from phi0 with no servo torque and simulated for\n"
            "%g s with RK4 at dt = %g s (the default integrator); the paper's forward Euler at\n"
            "dt = %g s is run beside it. `CASE.csv` and `CASE.svg` hold the RK4 run;\n"
            "`overview.svg` shows all cases and the two integrators on IC 1.\n\n",
            (double)r[0].params.rig.l_ref_s, DEMO_T_END, DEMO_DT_RK4, DEMO_DT_EULER);

    fprintf(f, "## Equilibrium\n\n"
               "| case | preset | phi0 (rad) | paper phi_e (rad) | static equilibrium (rad) | "
               "RK4 mean, last %.1f s (rad) | swing there (rad) | Euler 0.2 ms mean (rad) | "
               "verdict |\n|---|---|---|---|---|---|---|---|---|\n",
            DEMO_TAIL);
    for (size_t i = 0; i < N_CASES; ++i) {
        const demo_result *x = &r[i];
        const double diff = x->static_eq - cases[i].paper_phi_e;
        char verdict[96];
        if (fabs(diff) <= AGREE_RAD) {
            snprintf(verdict, sizeof verdict, "agrees (within %.2f rad)", AGREE_RAD);
        } else {
            snprintf(verdict, sizeof verdict, "**differs by %+.2f rad**", diff);
        }
        fprintf(f, "| %s | %s | %.2f | %.2f | %.4f | %.4f | %.4f | %.4f | %s |\n", cases[i].label,
                cases[i].preset, cases[i].phi0, cases[i].paper_phi_e, tidy(x->static_eq, 4),
                tidy(x->tail_mean, 4), x->tail_swing, tidy(x->euler_tail_mean, 4), verdict);
    }

    fprintf(f, "\n## Oscillation\n\n"
               "| case | period (s) | crossings | first peaks: t (s), phi (rad) | largest "
               "phi(Euler 0.2 ms) - phi(RK4 1 ms) (rad) |\n|---|---|---|---|---|\n");
    for (size_t i = 0; i < N_CASES; ++i) {
        const demo_result *x = &r[i];
        fprintf(f, "| %s | %.3f | %zu | ", cases[i].label, x->period, x->crossings);
        for (size_t k = 0; k < x->n_peaks; ++k) {
            fprintf(f, "%s(%.3f, %.4f)", k ? " " : "", x->peak_t[k], x->peak_phi[k]);
        }
        fprintf(f, " | %.4f |\n", x->euler_max_diff);
    }

    fprintf(f, "\n## Static equilibria of each preset\n\n"
               "Roots of Q C_l(phi) = 0 at rest (x1 = x2 = phidot = 0) in [-1.5, 1.5] rad;\n"
               "\"restoring\" where d(phidot')/dphi < 0.\n\n");
    for (size_t i = 0; i < N_CASES; ++i) {
        if (i > 0 && strcmp(cases[i].preset, cases[i - 1].preset) == 0) {
            continue;
        }
        int shown = 0;
        for (size_t j = 0; j < i; ++j) {
            shown |= strcmp(cases[j].preset, cases[i].preset) == 0;
        }
        if (shown) {
            continue;
        }
        fprintf(f, "- %s: ", cases[i].preset);
        put_roots(f, &r[i]);
        fprintf(f, "\n");
    }

    fprintf(f, "\n## Where this differs from the paper\n\n");
    int differs = 0;
    for (size_t i = 0; i < N_CASES; ++i) {
        const double diff = r[i].static_eq - cases[i].paper_phi_e;
        if (fabs(diff) > AGREE_RAD) {
            fprintf(f,
                    "- %s (%s): the paper states phi_e = %.2f rad; the model with the tabulated "
                    "coefficients settles at %.3f rad (static equilibrium %.3f rad).\n",
                    cases[i].label, cases[i].preset, cases[i].paper_phi_e,
                    tidy(r[i].tail_mean, 3), tidy(r[i].static_eq, 3));
            differs = 1;
        }
    }
    if (differs) {
        fprintf(f,
                "\nFor poly5_ic2 this is MODEL.md deviation 4: with the Table 4 IC 2\n"
                "coefficients the static equilibrium is near -0.05 rad, not the -0.36 rad the\n"
                "paper reports, and no sign or scale reading of the table gives -0.36. The\n"
                "linear IC 2 coefficients of Table 3 miss -0.36 too, by less. The presets\n"
                "reproduce the tables as printed; they are not tuned to match the stated\n"
                "equilibrium.\n");
    } else {
        fprintf(f, "Every equilibrium agrees with the paper to %.2f rad.\n", AGREE_RAD);
    }
    fprintf(f,
            "\nThe paper gives periods and peaks only as figures (Figs. 6, 8, 9, 11), not as\n"
            "numbers, so the oscillation table has nothing printed to compare with.\n");

    fprintf(f,
            "\n## How the numbers are estimated\n\n"
            "- Static equilibrium: sign changes of the rest acceleration Q C_l(phi) (the model's\n"
            "  own `model_evaluate`, float32) on a 1 mrad grid, refined by bisection; the root\n"
            "  nearest the simulated end mean is the one tabulated.\n"
            "- End mean and swing: mean of phi over the last %.1f s of the RK4 run, and the\n"
            "  largest |phi - mean| there (how far from settled the run still is).\n"
            "- Period: twice the mean spacing of the crossings of phi = static equilibrium\n"
            "  (linear interpolation between 1 ms samples) over the whole run.\n"
            "- Peaks: the first local extrema of phi after release, at 1 ms resolution.\n"
            "- Integrators: forward Euler at 0.2 ms (the paper's) against RK4 at 1 ms at\n"
            "  common times. Against the converged float64 solution of IC 1 over 3 s\n"
            "  (tests/test_integrators), float32 Euler at 0.2 ms is off by up to 0.026 rad\n"
            "  and float32 RK4 at 1 ms by about 1.5e-4 rad, under one 16384-count encoder\n"
            "  step (3.8e-4 rad).\n",
            DEMO_TAIL);
}

static int write_report(const char *dir, const demo_result *r)
{
    char path[4096];
    if (join(path, dir, "report", ".md") != 0) {
        return -1;
    }
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        fprintf(stderr, "rollsim demo: %s: cannot create: %s\n", path, strerror(errno));
        return -1;
    }
    put_report(f, r);
    if (atomic_commit(&af) != 0) {
        fprintf(stderr, "rollsim demo: %s: write failed: %s\n", path, strerror(errno));
        return -1;
    }
    return 0;
}

int cmd_demo(int argc, char **argv)
{
    const char *dir = NULL;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc && dir == NULL) {
            dir = argv[++i];
        } else if (strncmp(argv[i], "--out=", 6) == 0 && dir == NULL) {
            dir = argv[i] + 6;
        } else {
            fprintf(stderr, "rollsim demo: unexpected argument '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (dir == NULL) {
        usage(stderr);
        return 2;
    }
    if (strcmp(dir, "-") == 0) {
        fprintf(stderr, "rollsim demo: --out names a directory; '-' (standard output) cannot hold one\n");
        return 2;
    }
    if (make_parent_dirs(dir) != 0) {
        fprintf(stderr, "rollsim demo: %s: cannot create the directory: %s\n", dir,
                strerror(errno));
        return 1;
    }
    demo_result *results = calloc(N_CASES, sizeof *results);
    if (results == NULL) {
        fprintf(stderr, "rollsim demo: out of memory\n");
        return 1;
    }
    /* Every file of the set, or none: a failure leaves the old set. */
    atomic_set set;
    const char *set_dir = atomic_set_begin(&set, dir);
    int status = 0;
    if (set_dir == NULL) {
        fprintf(stderr, "rollsim demo: %s: %s\n", dir, strerror(errno));
        status = 1;
    }
    for (size_t i = 0; i < N_CASES && status == 0; ++i) {
        if (simulate_case(&cases[i], &results[i]) != 0 ||
            write_case_files(set_dir, &cases[i], &results[i]) != 0) {
            status = 1;
        } else {
            analyse(&results[i]);
        }
    }
    if (status == 0 &&
        (write_overview(set_dir, results) != 0 || write_report(set_dir, results) != 0)) {
        status = 1;
    }
    if (status == 0 && atomic_set_commit(&set) != 0) {
        fprintf(stderr, "rollsim demo: %s: %s: nothing there changed\n", dir, strerror(errno));
        status = 1;
    } else if (status != 0 && set_dir != NULL) {
        atomic_set_abort(&set);
    }
    if (status == 0) {
        printf("rollsim demo: %zu cases in %s (report.md, overview.svg, CASE.csv, CASE.svg)\n",
               N_CASES, dir);
    }
    for (size_t i = 0; i < N_CASES; ++i) {
        sim_trace_free(&results[i].rk4);
        sim_trace_free(&results[i].euler);
    }
    free(results);
    return status;
}
