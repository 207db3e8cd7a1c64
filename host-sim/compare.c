/*
 * rollsim compare (MATLAB's compare): how well a parameter set predicts rig
 * logs it may never have seen. Each log is simulated from its release (the
 * log's first sample, as identify and trace take it) with the set's
 * effects, the measurement effects included, and the logged servo torque;
 * nothing is fitted. Per run: RMS, max and fit % exactly as trace computes
 * them (trace_set_errors), a plot, and one summary.json for all runs.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "commands.h"
#include "ident/cli.h"
#include "ident/fit.h"
#include "ident/logs.h"
#include "ident/outerr.h"
#include "ident/sim.h"
#include "ident/trace.h"
#include "model_errors.h"
#include "numtext.h"
#include "paramfile.h"
#include "svgplot.h"

#define CMD "compare"
#define PATH_LEN 4200

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rollsim compare --params FILE --log FILE [--log FILE ...] --out DIR\n"
            "Simulates every log from its first sample (the release) with the parameter\n"
            "set, its effects and the logged torque u_Nm; nothing is fitted. Writes\n"
            "DIR/run1.svg, ... (measured vs simulated, residual) and DIR/summary.json\n"
            "(per run and pooled: rms_rad, max_rad, fit_pct as trace defines them).\n"
            "Exit status 0 when it ran, whatever the fit; 1 failed; 2 bad command line.\n");
}

typedef struct {
    const char *params;
    const char *logs[IDENT_MAX_RUNS];
    size_t n_logs;
    const char *out;
} compare_args;

/* Two names of one file: the same file compared twice is a mistake. */
static int same_file_twice(const compare_args *a)
{
    struct stat si, sj;
    for (size_t i = 0; i < a->n_logs; ++i) {
        for (size_t j = i + 1u; j < a->n_logs; ++j) {
            if (stat(a->logs[i], &si) == 0 && stat(a->logs[j], &sj) == 0 &&
                si.st_dev == sj.st_dev && si.st_ino == sj.st_ino) {
                fprintf(stderr, "rollsim " CMD ": %s and %s are the same log\n", a->logs[i],
                        a->logs[j]);
                return -1;
            }
        }
    }
    return 0;
}

/* 0 parsed, 1 --help shown, -1 bad command line (printed). */
static int parse_args(int argc, char **argv, compare_args *a)
{
    for (int i = 1; i < argc; ++i) {
        const char *opt = argv[i];
        if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
            usage(stdout);
            return 1;
        }
        const char **slot = NULL;
        if (strcmp(opt, "--params") == 0 && a->params == NULL) {
            slot = &a->params;
        } else if (strcmp(opt, "--out") == 0 && a->out == NULL) {
            slot = &a->out;
        } else if (strcmp(opt, "--log") == 0 && a->n_logs < IDENT_MAX_RUNS) {
            slot = &a->logs[a->n_logs++];
        } else {
            fprintf(stderr, "rollsim " CMD ": %s '%s' (options: --params, --log, --out, --help; "
                            "at most %u logs)\n",
                    strcmp(opt, "--log") == 0 || strcmp(opt, "--params") == 0 ||
                            strcmp(opt, "--out") == 0
                        ? "one too many"
                        : "unknown option",
                    opt, IDENT_MAX_RUNS);
            return -1;
        }
        *slot = cli_value("rollsim " CMD, "--params, --log, --out", argc, argv, &i);
        if (*slot == NULL) {
            return -1;
        }
    }
    if (a->params == NULL || a->out == NULL || a->n_logs == 0u) {
        fprintf(stderr, "rollsim " CMD ": --params, --log and --out are required\n");
        usage(stderr);
        return -1;
    }
    return same_file_twice(a);
}

/* One run's simulation and its errors. */
typedef struct {
    double *sim;
    double *resid;      /* measured - simulated */
    unsigned substeps;
    bool diverged;
    trace_errors err;
} compare_run;

/* Seconds from the log's start during which the wing stayed within two
 * counts of its first angle while the simulation left that band: a log
 * that starts before its release (the wing still held). 0 otherwise. */
static double held_before_release_s(const ident_run *run, const compare_run *c, double quantum)
{
    const double band = 2.0 * quantum;
    size_t still = 0;
    while (still < run->n && fabs(run->phi[still] - run->phi[0]) <= band) {
        ++still;
    }
    for (size_t i = 0; i < still; ++i) {
        if (fabs(c->sim[i] - c->sim[0]) > band) {
            return (double)still * run->dt;
        }
    }
    return 0.0;
}

/* Simulate run with p into c; 0, or -1 (printed) when the set cannot run
 * at the log's step or memory runs out. A divergence is a result, not a
 * failure: the run's errors are then infinite. */
static int simulate_run(const char *params_path, const model_params *p, const ident_run *run,
                        compare_run *c)
{
    const int valid = model_params_validate(p, run->dt);
    if (valid != MODEL_OK) {
        fprintf(stderr, "rollsim " CMD ": %s: cannot run at the step %.9g s of %s: %s (%s)\n",
                params_path, run->dt, run->name, model_error_text(valid), model_error_name(valid));
        return -1;
    }
    c->sim = malloc(run->n * sizeof *c->sim);
    c->resid = malloc(run->n * sizeof *c->resid);
    if (c->sim == NULL || c->resid == NULL) {
        fprintf(stderr, "rollsim " CMD ": out of memory for %s\n", run->name);
        return -1;
    }
    /* A log from phi_rad has no count: half a count of the usual encoder. */
    const double quantum = run->quantum > 0.0 ? run->quantum : 2.0 * 3.14159265358979323846 / 16384.0;
    double step_error;
    c->substeps = ident_substeps(p, run, quantum, &step_error);
    int err = oe_simulate(p, run, c->substeps, c->sim);
    /* A long measurement delay may not fit the measurement ring at the
     * finest step: the finest that does is used. */
    while (err == MODEL_EDELAY_CAPACITY && c->substeps > 1u) {
        c->substeps /= 2u;
        err = oe_simulate(p, run, c->substeps, c->sim);
    }
    if (err != 0 && err != IDENT_SIM_EDIVERGED) {
        fprintf(stderr, "rollsim " CMD ": %s on %s: %s (%s)\n", params_path, run->name,
                err == IDENT_SIM_ENOMEM ? "out of memory" : model_error_text(err),
                err == IDENT_SIM_ENOMEM ? "ENOMEM" : model_error_name(err));
        return -1;
    }
    c->diverged = err == IDENT_SIM_EDIVERGED;
    for (size_t i = 0; i < run->n; ++i) {
        c->resid[i] = run->phi[i] - c->sim[i];
    }
    c->err = trace_set_errors(run, 0, 1, &c->resid);
    /* The firmware's rule for "at rest": 100 ms within two counts. */
    const double held_s = held_before_release_s(run, c, quantum);
    if (held_s >= 0.1) {
        fprintf(stderr,
                "rollsim " CMD ": %s: warning: the wing stays still for the first %.3f s while "
                "the model, released at t = 0, moves: the log starts before its release "
                "(rollsim decode --from-release cuts a flight at its release)\n",
                run->name, held_s);
    }
    return 0;
}

static int plot_run(const char *dir, size_t r, const ident_run *run, const compare_run *c,
                    const char *params_path)
{
    double *t = malloc(run->n * sizeof *t);
    if (t == NULL) {
        return -1;
    }
    for (size_t i = 0; i < run->n; ++i) {
        t[i] = (double)i * run->dt;
    }
    const svg_series angle[] = {{t, run->phi, run->n, "measured", "#000000", 0},
                                {t, c->sim, run->n, "simulated", NULL, 0}};
    const svg_series error[] = {{t, c->resid, run->n, "measured - simulated", NULL, 0}};
    const svg_panel panels[] = {{"roll angle (rad)", angle, 2, 0},
                                {"residual (rad)", error, 1, 0}};
    char title[PATH_LEN], path[PATH_LEN];
    snprintf(title, sizeof title, "%s with %s: fit %.1f %%", run->name, params_path,
             c->err.fit_pct);
    const svg_figure fig = {title, "time since release (s)", panels, 2};
    snprintf(path, sizeof path, "%s/run%zu.svg", dir, r + 1u);
    const int err = svg_write(path, &fig);
    if (err != 0) {
        fprintf(stderr, "rollsim " CMD ": %s: %s\n", path, strerror(errno));
    }
    free(t);
    return err;
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p != '\0'; ++p) {
        if (*p == '"' || *p == '\\') {
            fprintf(f, "\\%c", *p);
        } else if (*p < 0x20u) {
            fprintf(f, "\\u%04x", *p);
        } else {
            fputc(*p, f);
        }
    }
    fputc('"', f);
}

static void json_number(FILE *f, double v)
{
    char text[NUMTEXT_LEN];
    format_double(v, text);
    fputs(isfinite(v) ? text : "null", f);
}

static void json_errors(FILE *f, const trace_errors *e)
{
    fputs("\"rms_rad\": ", f);
    json_number(f, e->rms_rad);
    fputs(", \"max_rad\": ", f);
    json_number(f, e->max_rad);
    fputs(", \"fit_pct\": ", f);
    json_number(f, e->fit_pct);
}

static int write_summary(const compare_args *a, const ident_run *runs, const compare_run *c,
                         const trace_errors *pooled)
{
    char path[PATH_LEN];
    snprintf(path, sizeof path, "%s/summary.json", a->out);
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        fprintf(stderr, "rollsim " CMD ": cannot create %s: %s\n", path, strerror(errno));
        return -1;
    }
    fputs("{\n  \"params\": ", f);
    json_string(f, a->params);
    fputs(",\n  \"runs\": [\n", f);
    for (size_t r = 0; r < a->n_logs; ++r) {
        fputs("    {\"log\": ", f);
        json_string(f, runs[r].name);
        fprintf(f, ", \"samples\": %zu, \"dt_s\": ", runs[r].n);
        json_number(f, runs[r].dt);
        fprintf(f, ", \"rk4_steps_per_sample\": %u, ", c[r].substeps);
        json_errors(f, &c[r].err);
        fprintf(f, ", \"diverged\": %s, \"plot\": \"run%zu.svg\"}%s\n",
                c[r].diverged ? "true" : "false", r + 1u, r + 1u < a->n_logs ? "," : "");
    }
    fputs("  ],\n  \"all\": {", f);
    json_errors(f, pooled);
    fputs("}\n}\n", f);
    if (atomic_commit(&af) != 0) {
        fprintf(stderr, "rollsim " CMD ": cannot write %s: %s\n", path, strerror(errno));
        return -1;
    }
    return 0;
}

static int make_dir(const char *dir)
{
    struct stat st;
    if (mkdir(dir, 0777) != 0 && !(errno == EEXIST && stat(dir, &st) == 0 && S_ISDIR(st.st_mode))) {
        fprintf(stderr, "rollsim " CMD ": cannot create the directory %s: %s\n", dir,
                errno == EEXIST ? "a file of that name exists" : strerror(errno));
        return -1;
    }
    return 0;
}

static void print_table(const ident_run *runs, const compare_run *c, size_t n,
                        const trace_errors *pooled)
{
    printf("%-40s %12s %12s %8s\n", "log", "RMS (rad)", "max (rad)", "fit (%)");
    for (size_t r = 0; r < n; ++r) {
        printf("%-40s %12.4g %12.4g %8.2f%s\n", runs[r].name, c[r].err.rms_rad, c[r].err.max_rad,
               c[r].err.fit_pct, c[r].diverged ? "  (the simulation diverged)" : "");
    }
    if (n > 1u) {
        printf("%-40s %12.4g %12.4g %8.2f\n", "all runs", pooled->rms_rad, pooled->max_rad,
               pooled->fit_pct);
    }
}

static int compare_all(const compare_args *a, const model_params *p, const ident_run *runs,
                       compare_run *c)
{
    for (size_t r = 0; r < a->n_logs; ++r) {
        if (simulate_run(a->params, p, &runs[r], &c[r]) != 0) {
            return -1;
        }
        if (c[r].diverged) {
            fprintf(stderr, "rollsim " CMD ": %s: the simulation with %s diverged\n", runs[r].name,
                    a->params);
        }
    }
    double *resid[IDENT_MAX_RUNS];
    for (size_t r = 0; r < a->n_logs; ++r) {
        resid[r] = c[r].resid;
    }
    const trace_errors pooled = trace_set_errors(runs, 0, a->n_logs, resid);
    if (make_dir(a->out) != 0) {
        return -1;
    }
    for (size_t r = 0; r < a->n_logs; ++r) {
        if (plot_run(a->out, r, &runs[r], &c[r], a->params) != 0) {
            return -1;
        }
    }
    if (write_summary(a, runs, c, &pooled) != 0) {
        return -1;
    }
    print_table(runs, c, a->n_logs, &pooled);
    return 0;
}

int cmd_compare(int argc, char **argv)
{
    compare_args a;
    memset(&a, 0, sizeof a);
    const int parsed = parse_args(argc, argv, &a);
    if (parsed != 0) {
        return parsed > 0 ? 0 : 2;
    }
    model_params p;
    char perr[PARAMFILE_ERR_LEN];
    if (paramfile_read(a.params, &p, perr) != 0) {
        fprintf(stderr, "rollsim " CMD ": %s\n", perr);
        return 1;
    }
    riglog logs[IDENT_MAX_RUNS];
    ident_run runs[IDENT_MAX_RUNS];
    if (ident_load_runs(CMD, a.logs, a.n_logs, logs, runs) != 0) {
        return 1;
    }
    compare_run c[IDENT_MAX_RUNS];
    memset(c, 0, sizeof c);
    const int status = compare_all(&a, &p, runs, c) == 0 ? 0 : 1;
    for (size_t r = 0; r < a.n_logs; ++r) {
        free(c[r].sim);
        free(c[r].resid);
    }
    ident_free_runs(logs, a.n_logs);
    return status;
}
