/*
 * rollsim: the host tools of the roll rig, one subcommand each. The
 * command-line convention every subcommand keeps (docs/faults.md):
 * messages "rollsim CMD: FILE:LINE: what"; exit 0 done, 1 failed, 2 bad
 * command line; "--out -" is standard output; an unknown name is answered
 * with the valid ones.
 */
#include <stdio.h>
#include <string.h>

#include "commands.h"

#define ROLLSIM_VERSION "0.13.0"

typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"simulate", cmd_simulate, "simulate one release of the model, CSV and SVG out"},
    {"demo", cmd_demo, "the paper's cases: CSVs, plots and report.md"},
    {"decode", cmd_decode, "board telemetry to a rig-log CSV with the on-board predictions"},
    {"identify", cmd_identify, "fit T and the e_i of a C_l structure to rig logs"},
    {"trace", cmd_trace, "trace the residual of a fit to a missing effect, refit, report"},
    {"synth", cmd_synth, "truth-data rig logs from the model with an undeclared effect"},
    {"compare", cmd_compare, "how well a parameter set predicts rig logs: RMS, max, fit %, plots"},
};
#define N_COMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *f)
{
    fprintf(f, "usage: rollsim COMMAND [options]   (rollsim help COMMAND for its options)\n"
               "       rollsim --version\n\n");
    for (size_t i = 0; i < N_COMMANDS; ++i) {
        fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
    }
}

static const command *find(const char *name)
{
    for (size_t i = 0; i < N_COMMANDS; ++i) {
        if (strcmp(name, commands[i].name) == 0) {
            return &commands[i];
        }
    }
    return NULL;
}

static int unknown(const char *name)
{
    fprintf(stderr, "rollsim: unknown command '%s' (", name);
    for (size_t i = 0; i < N_COMMANDS; ++i) {
        fprintf(stderr, "%s%s", i ? ", " : "", commands[i].name);
    }
    fprintf(stderr, ", help)\n");
    return 2;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *name = argv[1];
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0 ||
        (strcmp(name, "help") == 0 && argc == 2)) {
        usage(stdout);
        return 0;
    }
    if (strcmp(name, "--version") == 0) {
        printf("rollsim %s\n", ROLLSIM_VERSION);
        return 0;
    }
    if (strcmp(name, "help") == 0) {
        const command *c = find(argv[2]);
        if (c == NULL || argc > 3) {
            return c == NULL ? unknown(argv[2]) : (usage(stderr), 2);
        }
        char *help_argv[] = {argv[2], "--help", NULL};
        return c->run(2, help_argv);
    }
    const command *c = find(name);
    return c != NULL ? c->run(argc - 1, argv + 1) : unknown(name);
}
