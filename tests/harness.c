#include "harness.h"

#include <math.h>
#include <stdio.h>

static int tests_run;
static int tests_failed;
static int failures_in_current;
static const char *current_test = "(none)";

bool harness_check(bool ok, const char *file, int line, const char *expr)
{
    if (!ok) {
        failures_in_current++;
        fprintf(stderr, "%s:%d: %s: check failed: %s\n", file, line, current_test, expr);
    }
    return ok;
}

bool harness_check_near(double actual, double expected, double tol, const char *file, int line,
                        const char *actual_expr, const char *expected_expr)
{
    const double err = fabs(actual - expected);
    const bool ok = err <= tol; /* false for NaN */
    if (!ok) {
        failures_in_current++;
        fprintf(stderr, "%s:%d: %s: |%s - %s| = %.6g > %.6g (%.9g vs %.9g)\n", file, line,
                current_test, actual_expr, expected_expr, err, tol, actual, expected);
    }
    return ok;
}

bool harness_check_int(long long actual, long long expected, const char *file, int line,
                       const char *actual_expr, const char *expected_expr)
{
    const bool ok = actual == expected;
    if (!ok) {
        failures_in_current++;
        fprintf(stderr, "%s:%d: %s: %s == %lld, expected %s == %lld\n", file, line, current_test,
                actual_expr, actual, expected_expr, expected);
    }
    return ok;
}

void harness_run(const char *name, void (*test)(void))
{
    current_test = name;
    failures_in_current = 0;
    test();
    tests_run++;
    if (failures_in_current != 0) {
        tests_failed++;
        fprintf(stderr, "FAIL %s\n", name);
    }
    current_test = "(none)";
}

int harness_finish(const char *suite)
{
    printf("%s: %d/%d tests ok\n", suite, tests_run - tests_failed, tests_run);
    return tests_failed == 0 && tests_run > 0 ? 0 : 1;
}
