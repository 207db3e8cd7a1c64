/*
 * A small test harness: a test is a function; it passes when none of its
 * checks fails. Each failing check prints file, line and the values.
 * harness_finish() prints the binary's tally as "NAME: P/T tests ok" and
 * returns the exit status; tests/run-tests.sh adds up the tallies.
 */
#ifndef TESTS_HARNESS_H
#define TESTS_HARNESS_H

#include <stdbool.h>

bool harness_check(bool ok, const char *file, int line, const char *expr);
bool harness_check_near(double actual, double expected, double tol, const char *file, int line,
                        const char *actual_expr, const char *expected_expr);
bool harness_check_int(long long actual, long long expected, const char *file, int line,
                       const char *actual_expr, const char *expected_expr);
void harness_run(const char *name, void (*test)(void));
int harness_finish(const char *suite);

#define CHECK(cond) harness_check((cond), __FILE__, __LINE__, #cond)
/* |actual - expected| <= tol; a NaN on either side fails. */
#define CHECK_NEAR(actual, expected, tol)                                                      \
    harness_check_near((double)(actual), (double)(expected), (double)(tol), __FILE__, __LINE__, \
                       #actual, #expected)
#define CHECK_EQ_INT(actual, expected)                                                        \
    harness_check_int((long long)(actual), (long long)(expected), __FILE__, __LINE__, #actual, \
                      #expected)
#define RUN_TEST(fn) harness_run(#fn, fn)

#endif
