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

/* opt is one of the comma-separated names of known. */
static int is_known(const char *known, const char *opt)
{
    const size_t len = strlen(opt);
    for (const char *p = strstr(known, opt); p != NULL; p = strstr(p + 1, opt)) {
        const int starts = p == known || p[-1] == ' ';
        const int ends = p[len] == '\0' || p[len] == ',';
        if (len > 0u && starts && ends) {
            return 1;
        }
    }
    return 0;
}

const char *cli_value(const char *cmd, const char *known, int argc, char **argv, int *i)
{
    if (!is_known(known, argv[*i])) {
        fprintf(stderr, "%s: unknown option '%s' (%s, --help)\n", cmd, argv[*i], known);
        return NULL;
    }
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
