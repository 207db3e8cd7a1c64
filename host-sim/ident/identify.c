/*
 * rollsim identify: fit T and the e_i of a C_l structure to rig logs (the
 * paper's section V) and write the parameter file. The report on stdout
 * gives the derivative window, the MSE-vs-T sweep, each parameter with its
 * standard error and its spread across runs, the C_l bound of eq. (49),
 * the condition number, the simulation step check and the output-error
 * refinement.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "commands.h"
#include "ident/cli.h"
#include "ident/fit.h"
#include "ident/logs.h"
#include "ident/report.h"
#include "paramfile.h"

#define CMD "rollsim identify"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rollsim identify --log FILE [--log FILE ...] --out PARAMS (- for stdout)\n"
            "         [--structure linear|polyN|staticN] [--t-grid MIN:STEP:MAX]\n"
            "         [--sg-half H] [--cl-window S] [--no-refine] [--sweep-csv FILE]\n"
            "Defaults: poly5, T grid 0.05:0.001:0.2 s, derivative window chosen from the\n"
            "encoder resolution, C_l averaged over 0.05 s, output-error refinement on.\n");
}

typedef struct {
    const char *logs[IDENT_MAX_RUNS];
    size_t n_logs;
    const char *out, *sweep_csv;
    ident_options o;
} identify_args;

/* One option with its value v into a; 0 or -1 (printed). */
static int parse_option(const char *opt, const char *v, identify_args *a)
{
    double num;
    if (strcmp(opt, "--log") == 0) {
        if (a->n_logs == IDENT_MAX_RUNS) {
            fprintf(stderr, CMD ": at most %u logs\n", IDENT_MAX_RUNS);
            return -1;
        }
        a->logs[a->n_logs++] = v;
    } else if (strcmp(opt, "--out") == 0) {
        a->out = v;
    } else if (strcmp(opt, "--sweep-csv") == 0) {
        a->sweep_csv = v;
    } else if (strcmp(opt, "--structure") == 0) {
        if (ident_parse_structure(v, &a->o) != 0) {
            fprintf(stderr, CMD ": unknown structure '%s' (linear, poly1..poly%u, static1..static%u)\n",
                    v, MODEL_MAX_ORDER, MODEL_MAX_ORDER);
            return -1;
        }
    } else if (strcmp(opt, "--t-grid") == 0) {
        if (ident_parse_grid(v, &a->o) != 0) {
            fprintf(stderr, CMD ": --t-grid wants MIN:STEP:MAX in s, 0 < MIN <= MAX <= %g, not '%s'\n",
                    MODEL_T_MAX_S, v);
            return -1;
        }
    } else if (strcmp(opt, "--sg-half") == 0) {
        if (cli_number(CMD, opt, v, &num) != 0 || !(num >= 3.0 && num <= 200.0)) {
            fprintf(stderr, CMD ": --sg-half wants 3 .. 200 samples\n");
            return -1;
        }
        a->o.sg_half = (size_t)num;
    } else { /* --cl-window: cli_value let no other name through */
        if (cli_number(CMD, opt, v, &num) != 0 || !(num >= 0.0 && num <= 1.0)) {
            fprintf(stderr, CMD ": --cl-window wants 0 .. 1 s\n");
            return -1;
        }
        a->o.cl_window_s = num;
    }
    return 0;
}

/* The command line into a: 0, 1 (--help shown) or -1 (bad usage, printed). */
static int parse_args(int argc, char **argv, identify_args *a)
{
    for (int i = 1; i < argc; ++i) {
        const char *opt = argv[i];
        if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
            usage(stdout);
            return 1;
        }
        if (strcmp(opt, "--no-refine") == 0) {
            a->o.refine = false;
            continue;
        }
        const char *v = cli_value(CMD, "--log, --out, --sweep-csv, --structure, --t-grid, --sg-half, "
                                       "--cl-window", argc, argv, &i);
        if (v == NULL || parse_option(opt, v, a) != 0) {
            return -1;
        }
    }
    if (a->n_logs == 0u || a->out == NULL) {
        fprintf(stderr, CMD ": --log and --out are required\n");
        usage(stderr);
        return -1;
    }
    const char *outputs[] = {a->out, a->sweep_csv};
    if (atomic_check_inputs_distinct("identify", a->logs, a->n_logs) != 0 ||
        atomic_check_distinct("identify", a->logs, a->n_logs, outputs, 2) != 0) {
        return -1;
    }
    return 0;
}

/* The report (on stderr when the parameter file goes to stdout), the
 * parameter file and the sweep CSV; 0 or -1 (printed). */
static int write_outputs(const identify_args *a, const ident_fit_result *res,
                         const ident_run *runs)
{
    const bool params_on_stdout = strcmp(a->out, "-") == 0;
    report_identification(params_on_stdout ? stderr : stdout, res, runs, a->n_logs);
    char comment[512];
    snprintf(comment, sizeof comment,
             "identified by rollsim identify from %zu log(s); %s",
             a->n_logs, res->refined ? "T and the e_i refined by output error"
                                     : "T by the equation-error sweep, e_i by equation error");
    char perr[PARAMFILE_ERR_LEN];
    if (paramfile_write(a->out, &res->final, comment, perr) != 0) {
        fprintf(stderr, CMD ": %s\n", perr);
        return -1;
    }
    if (a->sweep_csv != NULL && report_sweep_csv(a->sweep_csv, res) != 0) {
        fprintf(stderr, CMD ": cannot write %s\n", a->sweep_csv);
        return -1;
    }
    return 0;
}

int cmd_identify(int argc, char **argv)
{
    identify_args a;
    memset(&a, 0, sizeof a);
    ident_options_default(&a.o);
    const int parsed = parse_args(argc, argv, &a);
    if (parsed != 0) {
        return parsed > 0 ? 0 : 2;
    }
    riglog rl[IDENT_MAX_RUNS];
    ident_run runs[IDENT_MAX_RUNS];
    if (ident_load_runs("identify", a.logs, a.n_logs, rl, runs) != 0) {
        return 1;
    }
    model_rig rig;
    model_rig_default(&rig);
    ident_fit_result *res = malloc(sizeof *res);
    char err[IDENT_ERR_LEN];
    int status = 0;
    if (res == NULL || ident_fit(runs, a.n_logs, &rig, &a.o, res, err) != 0) {
        fprintf(stderr, CMD ": %s\n", res == NULL ? "out of memory" : err);
        status = 1;
    }
    if (status == 0 && write_outputs(&a, res, runs) != 0) {
        status = 1;
    }
    free(res);
    ident_free_runs(rl, a.n_logs);
    return status;
}
