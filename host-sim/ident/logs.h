/* Rig logs read for identification: one ident_run per file. */
#ifndef HOST_SIM_IDENT_LOGS_H
#define HOST_SIM_IDENT_LOGS_H

#include <stddef.h>

#include "ident/run.h"
#include "riglog.h"

/*
 * Read paths[0..n-1] into logs[] and runs[] (runs point into logs). On a
 * bad file prints "rollsim CMD: " and its diagnostic to stderr, frees what was read and
 * returns -1; else 0.
 */
int ident_load_runs(const char *cmd, const char *const *paths, size_t n, riglog *logs,
                    ident_run *runs);

void ident_free_runs(riglog *logs, size_t n);

#endif
