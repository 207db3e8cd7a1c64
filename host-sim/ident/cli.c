/* Command-line helpers (cli.h). */
#include "ident/cli.h"

#include <stdio.h>
#include <string.h>

#include "ident/candidates.h"
#include "numtext.h"

int cli_number(const char *cmd, const char *opt, const char *text, double *out)
{
    if (parse_number_str(text, out) != NUMPARSE_OK) {
        fprintf(stderr, "%s: %s wants a number, not '%s'\n", cmd, opt, text);
        return -1;
    }
    return 0;
}

int cli_number_list(const char *cmd, const char *opt, const char *text, double *out, size_t max,
                    size_t *n)
{
    *n = 0;
    const char *p = text;
    for (;;) {
        const char *comma = strchr(p, ',');
        const size_t len = comma != NULL ? (size_t)(comma - p) : strlen(p);
        if (*n == max || parse_number(p, len, &out[*n]) != NUMPARSE_OK) {
            fprintf(stderr, "%s: %s wants up to %zu comma-separated numbers, not '%s'\n", cmd, opt,
                    max, text);
            return -1;
        }
        ++*n;
        if (comma == NULL) {
            return 0;
        }
        p = comma + 1;
    }
}

const char *cli_value(const char *cmd, int argc, char **argv, int *i)
{
    if (*i + 1 >= argc) {
        fprintf(stderr, "%s: %s needs a value\n", cmd, argv[*i]);
        return NULL;
    }
    ++*i;
    return argv[*i];
}

void cli_list_candidates(FILE *f)
{
    fprintf(f, "(");
    for (size_t k = 0; k < CANDIDATE_COUNT; ++k) {
        fprintf(f, "%s%s", k ? ", " : "", candidate_get((candidate_kind)k)->name);
    }
    fprintf(f, ")");
}
