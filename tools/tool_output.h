/* Output files of the qemu-test tools, written to PATH.tmp and renamed into
 * place, so that a failed run leaves nothing half-written. Host only. */
#ifndef TOOLS_TOOL_OUTPUT_H
#define TOOLS_TOOL_OUTPUT_H

#include <stdio.h>

#define TOOL_ERR_LEN 512

/* fill writes the content to f and returns 0, or -1 on failure. Returns 0,
 * or -1 with err holding "path: reason" and nothing left at path. */
int tool_write_atomic(const char *path, int (*fill)(FILE *f, const void *ctx), const void *ctx,
                      char err[TOOL_ERR_LEN]);

#endif
