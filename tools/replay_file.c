#include "replay_file.h"

#include "tool_output.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

_Static_assert(REPLAY_ERR_LEN == TOOL_ERR_LEN, "replay_write passes err to tool_write_atomic");

/* Longest log accepted: an hour at 1 kHz. */
#define MAX_SAMPLES 3600000u

int replay_read(const char *path, replay_log *log, char err[REPLAY_ERR_LEN])
{
    memset(log, 0, sizeof *log);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        snprintf(err, REPLAY_ERR_LEN, "%.400s: %s", path, strerror(errno));
        return -1;
    }
    replay_header h;
    const char *why = NULL;
    if (fread(&h, sizeof h, 1, f) != 1) {
        why = "shorter than the replay header";
    } else if (h.magic != REPLAY_MAGIC || h.version != REPLAY_VERSION) {
        why = "not a version-1 replay log (bad magic or version)";
    } else if (h.count == 0u || h.count > MAX_SAMPLES) {
        why = "sample count zero or above an hour at 1 kHz";
    } else if ((log->counts = malloc(h.count * sizeof *log->counts)) == NULL) {
        why = "out of memory";
    } else if (fread(log->counts, sizeof *log->counts, h.count, f) != h.count) {
        why = "shorter than its sample count";
    } else if (fgetc(f) != EOF) {
        why = "bytes after the last sample";
    }
    fclose(f);
    if (why != NULL) {
        snprintf(err, REPLAY_ERR_LEN, "%.400s: %s", path, why);
        replay_free(log);
        return -1;
    }
    log->header = h;
    return 0;
}

static int fill_replay(FILE *f, const void *ctx)
{
    const replay_log *log = ctx;
    const size_t n = log->header.count;
    return fwrite(&log->header, sizeof log->header, 1, f) == 1 &&
                   fwrite(log->counts, sizeof *log->counts, n, f) == n
               ? 0
               : -1;
}

int replay_write(const char *path, const replay_log *log, char err[REPLAY_ERR_LEN])
{
    return tool_write_atomic(path, fill_replay, log, err);
}

void replay_free(replay_log *log)
{
    free(log->counts);
    memset(log, 0, sizeof *log);
}
