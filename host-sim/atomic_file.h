/*
 * Output files that are never half-written, never replace what they should
 * not, and never overwrite an input (docs/faults.md, "Outputs").
 *
 * What atomic_open does with the node at the path:
 *   - nothing there, or a regular file: a temporary file beside it, renamed
 *     into place on commit (an existing file's permission bits are kept);
 *   - a symbolic link: followed to the end of its chain, and that target
 *     treated as above (the link stays a link);
 *   - a character or block device or a FIFO: opened and written directly
 *     (nothing to rename: /dev/null stays the device, a FIFO's reader gets
 *     the bytes);
 *   - "-": standard output, written directly;
 *   - a directory: refused (EISDIR).
 */
#ifndef HOST_SIM_ATOMIC_FILE_H
#define HOST_SIM_ATOMIC_FILE_H

#include <stddef.h>
#include <stdio.h>

#define ATOMIC_PATH_MAX 4096

typedef struct {
    FILE *f;
    char path[ATOMIC_PATH_MAX]; /* the node written: the link's target for a link */
    char tmp[ATOMIC_PATH_MAX + 16]; /* "" when written directly */
} atomic_file;

/* Open path for writing as above; returns af->f or NULL (errno set). */
FILE *atomic_open(atomic_file *af, const char *path);

/* Flush, close and rename into place; 0, or -1 (errno set, temp removed). */
int atomic_commit(atomic_file *af);

/* Close and remove the temporary file. */
void atomic_abort(atomic_file *af);

/*
 * Refuse before anything is read when an output is the same file as an
 * input or as another output: the same device and inode, or, for a path
 * that does not exist yet, the same resolved path. Devices, FIFOs and "-"
 * are not compared (two outputs to /dev/null are fine). Returns 0, or -1
 * after printing "rollsim CMD: OUT: is the same file as IN (...)".
 * NULL entries are skipped.
 */
int atomic_check_distinct(const char *cmd, const char *const *inputs, size_t n_inputs,
                          const char *const *outputs, size_t n_outputs);

/* Refuse the same input file given twice (-1 after printing), as above. */
int atomic_check_inputs_distinct(const char *cmd, const char *const *inputs, size_t n_inputs);

/*
 * A set of files written together (a report directory, numbered logs):
 * each file is written into a temporary directory and only when all are
 * complete do they move into dir, so a failure leaves the old set (or
 * none). When dir does not exist yet, the temporary directory is beside it
 * (DIR.tmp-XXXXXX) and becomes dir in one rename; when dir exists, the
 * temporary directory is inside it (.rollsim-set-XXXXXX) and each file is
 * renamed over its old version, leaving other files in dir alone. A
 * process killed before the commit leaves the temporary directory (the
 * files it completed), and dir as it was.
 */
typedef struct {
    char dir[ATOMIC_PATH_MAX];
    char tmp[ATOMIC_PATH_MAX + 32];
    int dir_existed;
} atomic_set;

/* Create the temporary directory for dir (dir's parent must exist).
 * Returns the directory to write the files into, or NULL (errno set). */
const char *atomic_set_begin(atomic_set *s, const char *dir);

/* Move the files into dir; 0, or -1 (errno set; the temporary removed). */
int atomic_set_commit(atomic_set *s);

/* Remove the temporary directory and what was written into it. */
void atomic_set_abort(atomic_set *s);

#endif
