/*
 * Host side of the replay log (hal/replay/replay_format.h): read a whole
 * log into memory, or write one through a temporary file renamed into
 * place. Host only.
 */
#ifndef TOOLS_REPLAY_FILE_H
#define TOOLS_REPLAY_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "replay/replay_format.h"

#define REPLAY_ERR_LEN 512

typedef struct {
    replay_header header;
    int32_t *counts; /* [header.count], heap, owned */
} replay_log;

/* 0, or -1 with err holding "path: reason" and *log empty. */
int replay_read(const char *path, replay_log *log, char err[REPLAY_ERR_LEN]);

/* 0, or -1 with err set; nothing is left at path on failure. */
int replay_write(const char *path, const replay_log *log, char err[REPLAY_ERR_LEN]);

void replay_free(replay_log *log);

#endif
