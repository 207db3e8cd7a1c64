/*
 * rollsim identify: fit T and the e_i of a C_l structure to rig logs (the
 * paper's section V) and write the parameter file. The report on stdout
 * gives the derivative window, the MSE-vs-T sweep, each parameter with its
 * standard error and its spread across runs, the C_l bound of eq. (49),
 * the condition number, the simulation step check and the output-error
 * refinement.
 */
#include <math.h>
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

int cmd_identify(int argc, char **argv)
{
    const char *logs[IDENT_MAX_RUNS];
    size_t n_logs = 0;
    const char *out = NULL, *sweep_csv = NULL;
    ident_options o;
    ident_options_default(&o);
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strcmp(a, "--no-refine") == 0) {
            o.refine = false;
            continue;
        }
        const char *v = cli_value(CMD, "--log, --out, --sweep-csv, --structure, --t-grid, --sg-half, "
                                       "--cl-window", argc, argv, &i);
        double num;
        if (v == NULL) {
            return 2;
        }
        if (strcmp(a, "--log") == 0) {
            if (n_logs == IDENT_MAX_RUNS) {
                fprintf(stderr, CMD ": at most %u logs\n", IDENT_MAX_RUNS);
                return 2;
            }
            logs[n_logs++] = v;
        } else if (strcmp(a, "--out") == 0) {
            out = v;
        } else if (strcmp(a, "--sweep-csv") == 0) {
            sweep_csv = v;
        } else if (strcmp(a, "--structure") == 0) {
            if (ident_parse_structure(v, &o) != 0) {
                fprintf(stderr, CMD ": unknown structure '%s' (linear, poly1..poly%u, static1..static%u)\n",
                        v, MODEL_MAX_ORDER, MODEL_MAX_ORDER);
                return 2;
            }
        } else if (strcmp(a, "--t-grid") == 0) {
            if (ident_parse_grid(v, &o) != 0) {
                fprintf(stderr, CMD ": --t-grid wants MIN:STEP:MAX in s, 0 < MIN <= MAX <= %g, not '%s'\n",
                        MODEL_T_MAX_S, v);
                return 2;
            }
        } else if (strcmp(a, "--sg-half") == 0) {
            if (cli_number(CMD, a, v, &num) != 0 || !(num >= 3.0 && num <= 200.0)) {
                fprintf(stderr, CMD ": --sg-half wants 3 .. 200 samples\n");
                return 2;
            }
            o.sg_half = (size_t)num;
        } else { /* --cl-window: cli_value let no other name through */
            if (cli_number(CMD, a, v, &num) != 0 || !(num >= 0.0 && num <= 1.0)) {
                fprintf(stderr, CMD ": --cl-window wants 0 .. 1 s\n");
                return 2;
            }
            o.cl_window_s = num;
        }
    }
    if (n_logs == 0u || out == NULL) {
        fprintf(stderr, CMD ": --log and --out are required\n");
        usage(stderr);
        return 2;
    }
    const char *outputs[] = {out, sweep_csv};
    if (atomic_check_inputs_distinct("identify", logs, n_logs) != 0 ||
        atomic_check_distinct("identify", logs, n_logs, outputs, 2) != 0) {
        return 2;
    }
    /* With the parameter file on standard output, the report goes to stderr. */
    FILE *report = strcmp(out, "-") == 0 ? stderr : stdout;
    riglog rl[IDENT_MAX_RUNS];
    ident_run runs[IDENT_MAX_RUNS];
    if (ident_load_runs("identify", logs, n_logs, rl, runs) != 0) {
        return 1;
    }
    model_rig rig;
    model_rig_default(&rig);
    ident_fit_result *res = malloc(sizeof *res);
    char err[IDENT_ERR_LEN];
    int status = 0;
    if (res == NULL || ident_fit(runs, n_logs, &rig, &o, res, err) != 0) {
        fprintf(stderr, CMD ": %s\n", res == NULL ? "out of memory" : err);
        status = 1;
    }
    if (status == 0) {
        report_identification(report, res, runs, n_logs);
        char comment[512];
        snprintf(comment, sizeof comment,
                 "identified by rollsim identify from %zu log(s); T by the equation-error sweep,\n"
                 "e_i %s",
                 n_logs, res->refined ? "refined by output error" : "by equation error");
        char perr[PARAMFILE_ERR_LEN];
        if (paramfile_write(out, &res->final, comment, perr) != 0) {
            fprintf(stderr, CMD ": %s\n", perr);
            status = 1;
        }
    }
    if (status == 0 && sweep_csv != NULL && report_sweep_csv(sweep_csv, res) != 0) {
        fprintf(stderr, CMD ": cannot write %s\n", sweep_csv);
        status = 1;
    }
    free(res);
    ident_free_runs(rl, n_logs);
    return status;
}
