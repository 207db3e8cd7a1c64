/* rollsim: the host tools of the roll rig, one subcommand each. */
#include <stdio.h>
#include <string.h>

#include "commands.h"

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
    {"console", cmd_console, "a terminal for the board: commands, replies, capture, load"},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: rollsim COMMAND [options]   (rollsim COMMAND --help for its options)\n\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i) {
        fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i) {
        if (strcmp(argv[1], commands[i].name) == 0) {
            return commands[i].run(argc - 1, argv + 1);
        }
    }
    fprintf(stderr, "rollsim: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
