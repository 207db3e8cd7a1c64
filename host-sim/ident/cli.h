/* Command-line helpers of identify, trace and synth. */
#ifndef HOST_SIM_IDENT_CLI_H
#define HOST_SIM_IDENT_CLI_H

#include <stddef.h>
#include <stdio.h>

/* Parse text as a number for option opt; prints "CMD: bad OPT 'text'" and
 * returns -1 when it is not one. */
int cli_number(const char *cmd, const char *opt, const char *text, double *out);

/* Parse "A,B,..." into out[max]; *n set. -1 (printed) on a bad list. */
int cli_number_list(const char *cmd, const char *opt, const char *text, double *out, size_t max,
                    size_t *n);

/* The value after option argv[*i] (advancing *i), or NULL after printing
 * that the option is not one of known ("--a, --b, ...": the message lists
 * them) or that its value is missing. */
const char *cli_value(const char *cmd, const char *known, int argc, char **argv, int *i);

/* "(a, b, c)": the names the candidate library knows, for an unknown-name message. */
void cli_list_candidates(FILE *f);

#endif
