/* Numbers as text: a grammar check before strtod; shortest round-trip printing. */
#include "numtext.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static size_t skip_digits(const char *s, size_t len, size_t i)
{
    while (i < len && s[i] >= '0' && s[i] <= '9') {
        ++i;
    }
    return i;
}

static int well_formed(const char *s, size_t len)
{
    size_t i = 0;
    if (i < len && (s[i] == '+' || s[i] == '-')) {
        ++i;
    }
    const size_t int_start = i;
    i = skip_digits(s, len, i);
    size_t mantissa_digits = i - int_start;
    if (i < len && s[i] == '.') {
        const size_t frac_start = ++i;
        i = skip_digits(s, len, i);
        mantissa_digits += i - frac_start;
    }
    if (mantissa_digits == 0) {
        return 0;
    }
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        if (i < len && (s[i] == '+' || s[i] == '-')) {
            ++i;
        }
        const size_t exp_start = i;
        i = skip_digits(s, len, i);
        if (i == exp_start) {
            return 0;
        }
    }
    return i == len;
}

int parse_number(const char *s, size_t len, double *out)
{
    if (len > NUMPARSE_MAX_LEN) {
        return NUMPARSE_ELONG;
    }
    if (!well_formed(s, len)) {
        return NUMPARSE_ESYNTAX;
    }
    char buf[NUMPARSE_MAX_LEN + 1u];
    memcpy(buf, s, len);
    buf[len] = '\0';
    const double v = strtod(buf, NULL);
    if (!isfinite(v)) {
        return NUMPARSE_ERANGE;
    }
    *out = v;
    return NUMPARSE_OK;
}

int parse_number_str(const char *s, double *out)
{
    return parse_number(s, strlen(s), out);
}

const char *numparse_reason(int err)
{
    switch (err) {
    case NUMPARSE_ESYNTAX:
        return "not a decimal number";
    case NUMPARSE_ERANGE:
        return "number out of range";
    case NUMPARSE_ELONG:
        return "number longer than 63 characters";
    default:
        return "no error";
    }
}

void format_double(double v, char out[NUMTEXT_LEN])
{
    for (int digits = 1; digits < 17; ++digits) {
        snprintf(out, NUMTEXT_LEN, "%.*g", digits, v);
        if (strtod(out, NULL) == v) {
            return;
        }
    }
    snprintf(out, NUMTEXT_LEN, "%.17g", v);
}

void format_float(float v, char out[NUMTEXT_LEN])
{
    for (int digits = 1; digits < 9; ++digits) {
        snprintf(out, NUMTEXT_LEN, "%.*g", digits, (double)v);
        if (strtof(out, NULL) == v) {
            return;
        }
    }
    snprintf(out, NUMTEXT_LEN, "%.9g", (double)v);
}
