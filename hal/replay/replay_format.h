/*
 * The replay log the emulated board reads through semihosting: a rig log
 * reduced on the host (tools/replaylog) to what the encoder would have
 * counted, so the image parses no text and no floating point.
 *
 * Little-endian: header, then count int32 encoder positions (counts, zero
 * at phi = 0, as the log's enc_counts column), one per control tick. The
 * hardware counter the firmware reads is the low 16 bits of each.
 */
#ifndef HAL_REPLAY_REPLAY_FORMAT_H
#define HAL_REPLAY_REPLAY_FORMAT_H

#include <stdint.h>

#define REPLAY_MAGIC 0x4C505252u /* "RRPL" */
#define REPLAY_VERSION 1u

typedef struct {
    uint32_t magic;
    uint32_t version;
    uint32_t sample_hz;
    uint32_t encoder_cpr;
    uint32_t count;
} replay_header;
_Static_assert(sizeof(replay_header) == 20u, "replay header is five words");

#endif
