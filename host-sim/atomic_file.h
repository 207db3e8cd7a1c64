/*
 * Output files written to a temporary file beside the target and renamed
 * into place on commit: an interrupted run never leaves a half-written file.
 */
#ifndef HOST_SIM_ATOMIC_FILE_H
#define HOST_SIM_ATOMIC_FILE_H

#include <stdio.h>

typedef struct {
    FILE *f;
    char path[4096];
    char tmp[4200];
} atomic_file;

/* Open a temporary file for path; returns af->f or NULL (errno set). */
FILE *atomic_open(atomic_file *af, const char *path);

/* Flush, close and rename into place; 0, or -1 (errno set, temp removed). */
int atomic_commit(atomic_file *af);

/* Close and remove the temporary file. */
void atomic_abort(atomic_file *af);

#endif
