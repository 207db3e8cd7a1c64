/* FUZZ_REQUIRE under libFuzzer: a broken property is a finding. */
#include <stdio.h>
#include <stdlib.h>

#include "fuzz.h"

void fuzz_require(int ok, const char *file, int line, const char *expr)
{
    if (!ok) {
        fprintf(stderr, "%s:%d: property broken: %s\n", file, line, expr);
        abort();
    }
}
