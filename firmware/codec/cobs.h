/*
 * Consistent Overhead Byte Stuffing: a frame's bytes with every 0x00
 * removed (at most one extra byte per 254), so that 0x00 on the wire means
 * only "frame boundary". A receiver that starts mid-stream or sees garbage
 * is back in step at the next 0x00. Context: any (I), pure.
 */
#ifndef FIRMWARE_COBS_H
#define FIRMWARE_COBS_H

#include <stddef.h>
#include <stdint.h>

/* Worst-case encoded size of len bytes (no delimiter). */
#define COBS_MAX_ENCODED(len) ((len) + (len) / 254u + 1u)

/* Encode len bytes into out (room for COBS_MAX_ENCODED(len)); returns the
 * encoded length. No 0x00 is written. */
size_t cobs_encode_I(const uint8_t *in, size_t len, uint8_t *out);

/* Decode len bytes (one frame, delimiters removed) into out (room for cap);
 * returns the decoded length, or -1 when the input is not valid COBS (a
 * zero byte, a code running past the end) or would not fit. */
long cobs_decode_I(const uint8_t *in, size_t len, uint8_t *out, size_t cap);

#endif
