/*
 * The telemetry wire format, one source for the board (encoder) and the
 * host (rollsim decode).
 *
 * On the wire every frame is 0x00, COBS(payload), 0x00. The leading zero
 * closes whatever a truncated earlier frame left open, so one lost byte
 * costs one frame. The payload ends with the CRC-32 (crc32.h) of all
 * the bytes before it; every multi-byte field is little-endian; floats are
 * their IEEE-754 bits, so a decoded value is bit-identical to the board's.
 *
 * Telemetry payload (TLM_TYPE_TELEMETRY), 72 bytes:
 *   off size field
 *     0  1   type = 'T'
 *     1  1   servo mode (servo_mode)
 *     2  2   control period, us (frames may come every N ticks: decimate)
 *     4  4   seq: frames attempted since boot (a gap = frames dropped)
 *     8  4   tick index
 *    12  4   encoder position, counts (int32)
 *    16  4   phi_meas, rad          20 rate estimate, rad/s
 *    24  4   x1                     28 x2
 *    32  4   phi_pred (shadow), rad 36 xvb_r       40 xvb_l
 *    44  4   cl                     48 innovation, rad
 *    52  4   look-ahead phi(t+H)    56 matured look-ahead error, rad
 *    60  4   servo torque, N m
 *    64  4   flags (TLM_FLAG_*)
 *    68  4   CRC-32 of bytes 0..67
 *
 * Reply payload (TLM_TYPE_REPLY): 'R', 0, reply seq (uint16), the reply
 * text (no terminator, 1..TLM_REPLY_TEXT_MAX bytes), CRC-32.
 *
 * Context: any (I), pure; the decoder's state belongs to one caller.
 */
#ifndef FIRMWARE_TELEMETRY_H
#define FIRMWARE_TELEMETRY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "cobs.h"

#define TLM_TYPE_TELEMETRY 0x54u /* 'T' */
#define TLM_TYPE_REPLY 0x52u     /* 'R' */

#define TLM_TELEMETRY_PAYLOAD 72u
#define TLM_REPLY_TEXT_MAX 200u
#define TLM_REPLY_PAYLOAD_MAX (4u + TLM_REPLY_TEXT_MAX + 4u)
#define TLM_PAYLOAD_MAX TLM_REPLY_PAYLOAD_MAX
/* Both delimiters included. */
#define TLM_WIRE_MAX (COBS_MAX_ENCODED(TLM_PAYLOAD_MAX) + 2u)

/* Bits of tlm_record.flags. */
#define TLM_FLAG_SHADOW_ACTIVE   (1u << 0)
#define TLM_FLAG_RELEASE         (1u << 1)  /* release detected or commanded this tick */
#define TLM_FLAG_LOOKAHEAD_ERR   (1u << 2)  /* lookahead_err is valid */
#define TLM_FLAG_ENCODER_JUMP    (1u << 3)  /* this tick's reading was rejected */
#define TLM_FLAG_SATURATED       (1u << 4)  /* servo torque at its limit */
#define TLM_FLAG_ENVELOPE        (1u << 5)  /* estimate's X_vb outside the envelope */
#define TLM_FLAG_FAULT           (1u << 6)  /* a latched fault holds the servo off */
#define TLM_FLAG_TLM_DROPPED     (1u << 7)  /* frames were dropped since the last one sent */
#define TLM_FLAG_SHADOW_FAULT    (1u << 8)  /* the shadow went non-finite and stopped */

typedef struct {
    uint8_t servo_mode;
    uint16_t period_us;
    uint32_t seq;
    uint32_t tick;
    int32_t enc_position;
    float phi_meas, rate, x1, x2;
    float phi_pred, xvb_r, xvb_l, cl, innovation;
    float lookahead, lookahead_err;
    float torque_Nm;
    uint32_t flags;
} tlm_record;

typedef struct {
    uint16_t seq;
    uint8_t len;
    char text[TLM_REPLY_TEXT_MAX];
} tlm_reply;

/* Frame r into wire (room for TLM_WIRE_MAX); returns the byte count. */
size_t tlm_encode_record_I(const tlm_record *r, uint8_t *wire);

/* Frame a reply of len bytes (clipped to TLM_REPLY_TEXT_MAX). */
size_t tlm_encode_reply(uint16_t seq, const char *text, size_t len, uint8_t *wire);

/* What one completed frame turned out to be. */
typedef enum {
    TLM_FRAME_RECORD = 0,
    TLM_FRAME_REPLY = 1,
    TLM_FRAME_BAD_COBS = -1,   /* not valid COBS, or longer than any frame */
    TLM_FRAME_BAD_CRC = -2,
    TLM_FRAME_BAD_LENGTH = -3, /* valid CRC but a length its type cannot have */
    TLM_FRAME_BAD_TYPE = -4,
} tlm_frame_kind;

/* Decode one payload (COBS already removed, CRC included). */
tlm_frame_kind tlm_decode_payload(const uint8_t *p, size_t len, tlm_record *rec, tlm_reply *reply);

/* Stream decoder: bytes in, frames out, garbage skipped to the next 0x00. */
typedef struct {
    uint8_t buf[COBS_MAX_ENCODED(TLM_PAYLOAD_MAX)];
    size_t len;
    bool overflow;     /* the current frame outgrew buf */
    uint64_t offset;   /* stream offset of the next byte */
    uint64_t frame_start;
} tlm_stream;

void tlm_stream_init(tlm_stream *s);

/*
 * Feed one byte. Returns true when it completed a frame (a 0x00 after at
 * least one byte); *kind says what the frame was, and *rec or *reply hold
 * it when valid; *start is the frame's stream offset.
 */
bool tlm_stream_push(tlm_stream *s, uint8_t byte, tlm_frame_kind *kind, tlm_record *rec,
                     tlm_reply *reply, uint64_t *start);

#endif
