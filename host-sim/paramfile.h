/*
 * The parameter file: plain text, one "key = value" per line, '#' comments.
 * simulate --params reads it; identify and trace write it. Keys are listed
 * in paramfile.c and in docs/host-tools.md; every key of model_params is written.
 */
#ifndef HOST_SIM_PARAMFILE_H
#define HOST_SIM_PARAMFILE_H

#include <stddef.h>

#include "model.h"

#define PARAMFILE_ERR_LEN 512

/*
 * Read path into *p (defaults: the rig constants of model_rig_default, no
 * effects, no envelope). Returns 0, or -1 with err "path:line: reason".
 * The result is checked with model_params_validate() at the step given
 * by the caller, not here.
 */
int paramfile_read(const char *path, model_params *p, char err[PARAMFILE_ERR_LEN]);

/* Parse text held in memory; name is used in diagnostics. */
int paramfile_parse(const char *name, const char *text, size_t len, model_params *p,
                    char err[PARAMFILE_ERR_LEN]);

/* Write *p to path (temporary file, then rename), with `comment` as leading
 * '#' lines (may be NULL). Returns 0 or -1 with err set. */
int paramfile_write(const char *path, const model_params *p, const char *comment,
                    char err[PARAMFILE_ERR_LEN]);

#endif
