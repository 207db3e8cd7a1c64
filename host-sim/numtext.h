/*
 * Numbers as text in the host's formats (rig logs, parameter files,
 * command-line options).
 *
 * Parsing is strict: [+-]digits[.digits][(e|E)[+-]digits], with at least
 * one mantissa digit. No hex, no "nan"/"inf", no surrounding blanks: text
 * that is not plainly a number is an error. Printing gives the shortest
 * text that reads back to the same value.
 */
#ifndef HOST_SIM_NUMTEXT_H
#define HOST_SIM_NUMTEXT_H

#include <stddef.h>

enum numparse_error {
    NUMPARSE_OK = 0,
    NUMPARSE_ESYNTAX = -1, /* not a number of the form above */
    NUMPARSE_ERANGE = -2,  /* finite text whose value overflows a double */
    NUMPARSE_ELONG = -3,   /* longer than NUMPARSE_MAX_LEN characters */
};

#define NUMPARSE_MAX_LEN 63u

/* Parse the len bytes at s (not NUL-terminated) into *out. */
int parse_number(const char *s, size_t len, double *out);

/* Parse a NUL-terminated string. */
int parse_number_str(const char *s, double *out);

/* Why parse_number failed, for "path:line: reason" messages. */
const char *numparse_reason(int err);

/* Long enough for any double in %.17g. */
#define NUMTEXT_LEN 32u

/* The shortest %.Ng text (N <= 17) that strtod reads back as v. */
void format_double(double v, char out[NUMTEXT_LEN]);

/* The shortest %.Ng text (N <= 9) that reads back, rounded to float, as v. */
void format_float(float v, char out[NUMTEXT_LEN]);

#endif
