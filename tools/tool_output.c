#include "tool_output.h"

#include <errno.h>
#include <string.h>

int tool_write_atomic(const char *path, int (*fill)(FILE *f, const void *ctx), const void *ctx,
                      char err[TOOL_ERR_LEN])
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%.4000s.tmp", path);
    FILE *f = fopen(tmp, "wb");
    if (f == NULL) {
        snprintf(err, TOOL_ERR_LEN, "%.400s: %s", tmp, strerror(errno));
        return -1;
    }
    int bad = fill(f, ctx) != 0 || ferror(f);
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        snprintf(err, TOOL_ERR_LEN, "%.400s: %s", path, errno != 0 ? strerror(errno) : "write failed");
        remove(tmp);
        return -1;
    }
    return 0;
}
