/*
 * The telemetry decoder on arbitrary bytes (firmware/codec/telemetry.h, the code
 * rollsim decode runs). Fed byte by byte, the stream decoder reports a frame
 * at every delimiter that ends one, with a start offset inside the stream,
 * and never a valid record or reply that is not what the encoder would
 * send: a record re-encodes to a frame that decodes to the same bits, a
 * reply's text fits its buffer. The input is also taken as a record and a
 * reply to encode: both come back bit for bit through the stream decoder,
 * even after the garbage of the input itself.
 */
#include <stdbool.h>
#include <string.h>

#include "fuzz.h"
#include "telemetry.h"

const char fuzz_target_name[] = "telemetry";

typedef struct {
    tlm_frame_kind kind;
    tlm_record rec;
    tlm_reply reply;
    size_t frames;
} last_frame;

static bool same_bits(const void *a, const void *b, size_t n)
{
    return memcmp(a, b, n) == 0;
}

/* Field by field: the struct's padding is not part of the record. */
static bool same_record(const tlm_record *a, const tlm_record *b)
{
    return a->servo_mode == b->servo_mode && a->period_us == b->period_us && a->seq == b->seq &&
           a->tick == b->tick && a->enc_position == b->enc_position && a->flags == b->flags &&
           same_bits(&a->phi_meas, &b->phi_meas, 4) && same_bits(&a->rate, &b->rate, 4) &&
           same_bits(&a->x1, &b->x1, 4) && same_bits(&a->x2, &b->x2, 4) &&
           same_bits(&a->phi_pred, &b->phi_pred, 4) && same_bits(&a->xvb_r, &b->xvb_r, 4) &&
           same_bits(&a->xvb_l, &b->xvb_l, 4) && same_bits(&a->cl, &b->cl, 4) &&
           same_bits(&a->innovation, &b->innovation, 4) &&
           same_bits(&a->lookahead, &b->lookahead, 4) &&
           same_bits(&a->lookahead_err, &b->lookahead_err, 4) &&
           same_bits(&a->torque_Nm, &b->torque_Nm, 4);
}

static void push_all(tlm_stream *s, const uint8_t *bytes, size_t n, last_frame *out)
{
    for (size_t i = 0u; i < n; ++i) {
        tlm_frame_kind kind;
        tlm_record rec;
        tlm_reply reply;
        uint64_t start = UINT64_MAX;
        const uint64_t before = s->offset;
        if (!tlm_stream_push(s, bytes[i], &kind, &rec, &reply, &start)) {
            continue;
        }
        FUZZ_REQUIRE(start <= before);
        FUZZ_REQUIRE(kind >= TLM_FRAME_BAD_TYPE && kind <= TLM_FRAME_REPLY);
        out->kind = kind;
        out->frames++;
        if (kind == TLM_FRAME_RECORD) {
            out->rec = rec;
            uint8_t wire[TLM_WIRE_MAX];
            const size_t len = tlm_encode_record_I(&rec, wire);
            FUZZ_REQUIRE(len <= TLM_WIRE_MAX);
            tlm_stream again;
            tlm_stream_init(&again);
            last_frame back = {0};
            for (size_t j = 0u; j < len; ++j) {
                tlm_frame_kind k2;
                tlm_record r2;
                tlm_reply p2;
                uint64_t s2;
                if (tlm_stream_push(&again, wire[j], &k2, &r2, &p2, &s2)) {
                    FUZZ_REQUIRE(k2 == TLM_FRAME_RECORD);
                    FUZZ_REQUIRE(k2 != TLM_FRAME_RECORD || same_record(&r2, &rec));
                    back.frames++;
                }
            }
            FUZZ_REQUIRE(back.frames == 1u);
        } else if (kind == TLM_FRAME_REPLY) {
            FUZZ_REQUIRE(reply.len >= 1u && reply.len <= TLM_REPLY_TEXT_MAX);
            out->reply = reply;
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tlm_stream s;
    tlm_stream_init(&s);
    last_frame got = {0};
    push_all(&s, data, size, &got);
    FUZZ_REQUIRE(s.offset == size);

    /* The input's first bytes as a record, sent after the input. */
    tlm_record r;
    uint8_t fields[63] = {0};
    memcpy(fields, data, size < sizeof fields ? size : sizeof fields);
    r.servo_mode = fields[0];
    memcpy(&r.period_us, fields + 1, 2);
    memcpy(&r.seq, fields + 3, 4);
    memcpy(&r.tick, fields + 7, 4);
    memcpy(&r.enc_position, fields + 11, 4);
    memcpy(&r.phi_meas, fields + 15, 4);
    memcpy(&r.rate, fields + 19, 4);
    memcpy(&r.x1, fields + 23, 4);
    memcpy(&r.x2, fields + 27, 4);
    memcpy(&r.phi_pred, fields + 31, 4);
    memcpy(&r.xvb_r, fields + 35, 4);
    memcpy(&r.xvb_l, fields + 39, 4);
    memcpy(&r.cl, fields + 43, 4);
    memcpy(&r.innovation, fields + 47, 4);
    memcpy(&r.lookahead, fields + 51, 4);
    memcpy(&r.lookahead_err, fields + 55, 4);
    memcpy(&r.torque_Nm, fields + 59, 4);
    r.flags = (uint32_t)size;
    uint8_t wire[TLM_WIRE_MAX];
    size_t len = tlm_encode_record_I(&r, wire);
    last_frame rec_back = {0};
    push_all(&s, wire, len, &rec_back);
    FUZZ_REQUIRE(rec_back.frames >= 1u && rec_back.kind == TLM_FRAME_RECORD);
    FUZZ_REQUIRE(same_record(&rec_back.rec, &r));

    /* The input as reply text (clipped by the encoder), sent next. */
    const size_t text_len = size == 0u ? 1u : size;
    len = tlm_encode_reply((uint16_t)size, size == 0u ? "?" : (const char *)data, text_len, wire);
    last_frame reply_back = {0};
    push_all(&s, wire, len, &reply_back);
    const size_t expect = text_len < TLM_REPLY_TEXT_MAX ? text_len : TLM_REPLY_TEXT_MAX;
    FUZZ_REQUIRE(reply_back.frames == 1u && reply_back.kind == TLM_FRAME_REPLY);
    FUZZ_REQUIRE(reply_back.reply.len == expect && reply_back.reply.seq == (uint16_t)size);
    FUZZ_REQUIRE(memcmp(reply_back.reply.text, size == 0u ? "?" : (const char *)data, expect) == 0);
    return 0;
}
