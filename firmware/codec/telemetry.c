#include "telemetry.h"

#include <string.h>

#include "crc32.h"

static void put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

static void put_u32(uint8_t *p, uint32_t v)
{
    for (unsigned i = 0u; i < 4u; ++i) {
        p[i] = (uint8_t)(v >> (8u * i));
    }
}

static void put_f32(uint8_t *p, float f)
{
    uint32_t bits;
    memcpy(&bits, &f, sizeof bits);
    put_u32(p, bits);
}

static uint16_t get_u16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

static float get_f32(const uint8_t *p)
{
    const uint32_t bits = get_u32(p);
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

/* CRC over payload[0..len), COBS, delimiters. */
static size_t frame(uint8_t *payload, size_t len, uint8_t *wire)
{
    put_u32(payload + len, crc32_I(payload, len));
    wire[0] = 0u;
    const size_t n = cobs_encode_I(payload, len + 4u, wire + 1);
    wire[n + 1u] = 0u;
    return n + 2u;
}

size_t tlm_encode_record_I(const tlm_record *r, uint8_t *wire)
{
    uint8_t p[TLM_TELEMETRY_PAYLOAD];
    p[0] = TLM_TYPE_TELEMETRY;
    p[1] = r->servo_mode;
    put_u16(p + 2, r->period_us);
    put_u32(p + 4, r->seq);
    put_u32(p + 8, r->tick);
    put_u32(p + 12, (uint32_t)r->enc_position);
    const float values[12] = {r->phi_meas, r->rate,       r->x1,         r->x2,
                              r->phi_pred, r->xvb_r,      r->xvb_l,      r->cl,
                              r->innovation, r->lookahead, r->lookahead_err, r->torque_Nm};
    for (unsigned i = 0u; i < 12u; ++i) {
        put_f32(p + 16 + 4u * i, values[i]);
    }
    put_u32(p + 64, r->flags);
    return frame(p, 68u, wire);
}

size_t tlm_encode_reply(uint16_t seq, const char *text, size_t len, uint8_t *wire)
{
    uint8_t p[TLM_REPLY_PAYLOAD_MAX];
    if (len > TLM_REPLY_TEXT_MAX) {
        len = TLM_REPLY_TEXT_MAX;
    }
    p[0] = TLM_TYPE_REPLY;
    p[1] = 0u;
    put_u16(p + 2, seq);
    memcpy(p + 4, text, len);
    return frame(p, 4u + len, wire);
}

tlm_frame_kind tlm_decode_payload(const uint8_t *p, size_t len, tlm_record *rec, tlm_reply *reply)
{
    if (len < 5u) {
        return TLM_FRAME_BAD_LENGTH;
    }
    if (crc32_I(p, len - 4u) != get_u32(p + len - 4u)) {
        return TLM_FRAME_BAD_CRC;
    }
    if (p[0] == TLM_TYPE_TELEMETRY) {
        if (len != TLM_TELEMETRY_PAYLOAD) {
            return TLM_FRAME_BAD_LENGTH;
        }
        rec->servo_mode = p[1];
        rec->period_us = get_u16(p + 2);
        rec->seq = get_u32(p + 4);
        rec->tick = get_u32(p + 8);
        rec->enc_position = (int32_t)get_u32(p + 12);
        float *const fields[12] = {&rec->phi_meas, &rec->rate,       &rec->x1,
                                   &rec->x2,       &rec->phi_pred,   &rec->xvb_r,
                                   &rec->xvb_l,    &rec->cl,         &rec->innovation,
                                   &rec->lookahead, &rec->lookahead_err, &rec->torque_Nm};
        for (unsigned i = 0u; i < 12u; ++i) {
            *fields[i] = get_f32(p + 16 + 4u * i);
        }
        rec->flags = get_u32(p + 64);
        return TLM_FRAME_RECORD;
    }
    if (p[0] == TLM_TYPE_REPLY) {
        if (len < 9u || len > TLM_REPLY_PAYLOAD_MAX) {
            return TLM_FRAME_BAD_LENGTH;
        }
        reply->seq = get_u16(p + 2);
        reply->len = (uint8_t)(len - 8u);
        memcpy(reply->text, p + 4, reply->len);
        return TLM_FRAME_REPLY;
    }
    return TLM_FRAME_BAD_TYPE;
}

void tlm_stream_init(tlm_stream *s)
{
    s->len = 0u;
    s->overflow = false;
    s->offset = 0u;
    s->frame_start = 0u;
}

bool tlm_stream_push(tlm_stream *s, uint8_t byte, tlm_frame_kind *kind, tlm_record *rec,
                     tlm_reply *reply, uint64_t *start)
{
    const uint64_t at = s->offset++;
    if (byte != 0u) {
        if (s->len == 0u && !s->overflow) {
            s->frame_start = at;
        }
        if (s->len < sizeof s->buf) {
            s->buf[s->len++] = byte;
        } else {
            s->overflow = true;
        }
        return false;
    }
    if (s->len == 0u && !s->overflow) {
        return false; /* back-to-back delimiters */
    }
    *start = s->frame_start;
    uint8_t payload[TLM_PAYLOAD_MAX];
    const long n = s->overflow ? -1 : cobs_decode_I(s->buf, s->len, payload, sizeof payload);
    s->len = 0u;
    s->overflow = false;
    *kind = n < 0 ? TLM_FRAME_BAD_COBS : tlm_decode_payload(payload, (size_t)n, rec, reply);
    return true;
}
