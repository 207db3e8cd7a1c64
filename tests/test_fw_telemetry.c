/* Telemetry wire format: CRC, COBS, frames, stream resynchronisation. */
#include <stdint.h>
#include <string.h>

#include "cobs.h"
#include "crc32.h"
#include "harness.h"
#include "telemetry.h"

static void test_crc32_check_value(void)
{
    /* The catalogue check value of CRC-32/ISO-HDLC. */
    CHECK_EQ_INT(crc32_I((const uint8_t *)"123456789", 9u), 0xCBF43926u);
    CHECK_EQ_INT(crc32_I((const uint8_t *)"", 0u), 0u);
}

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static void test_cobs_round_trip(void)
{
    uint8_t in[700], enc[COBS_MAX_ENCODED(700u)], out[700];
    uint32_t seed = 1u;
    bool ok = true;
    const size_t lengths[] = {0, 1, 2, 253, 254, 255, 256, 508, 509, 700};
    for (size_t li = 0u; li < sizeof lengths / sizeof lengths[0]; ++li) {
        for (int pattern = 0; pattern < 4; ++pattern) {
            const size_t n = lengths[li];
            for (size_t i = 0u; i < n; ++i) {
                /* all zeros, no zeros, random, sparse zeros */
                in[i] = pattern == 0 ? 0u
                        : pattern == 1 ? (uint8_t)(1u + lcg(&seed) % 255u)
                        : pattern == 2 ? (uint8_t)lcg(&seed)
                                       : (uint8_t)(lcg(&seed) % 8u == 0u ? 0u : 7u);
            }
            const size_t m = cobs_encode_I(in, n, enc);
            ok &= m <= COBS_MAX_ENCODED(n);
            ok &= memchr(enc, 0, m) == NULL;
            const long d = cobs_decode_I(enc, m, out, sizeof out);
            ok &= d == (long)n && memcmp(in, out, n) == 0;
        }
    }
    CHECK(ok);
}

static void test_cobs_rejects_bad_input(void)
{
    uint8_t out[16];
    const uint8_t runs_past_end[] = {5u, 1u, 2u};
    CHECK(cobs_decode_I(runs_past_end, sizeof runs_past_end, out, sizeof out) < 0);
    const uint8_t has_zero[] = {3u, 0u, 2u};
    CHECK(cobs_decode_I(has_zero, sizeof has_zero, out, sizeof out) < 0);
    const uint8_t too_long[] = {4u, 1u, 2u, 3u};
    CHECK(cobs_decode_I(too_long, sizeof too_long, out, 2u) < 0);
}

static tlm_record sample_record(uint32_t seq)
{
    const tlm_record r = {
        .servo_mode = 4u, .period_us = 1000u, .seq = seq, .tick = seq * 3u + 7u,
        .enc_position = -2920, .phi_meas = -1.12f, .rate = 3.5e-7f, .x1 = -0.0f,
        .x2 = 1e-30f, .phi_pred = 0.7336f, .xvb_r = 5.5f, .xvb_l = -0.126239f,
        .cl = 0.0123f, .innovation = -1.5e-4f, .lookahead = 0.25f, .lookahead_err = 2e-3f,
        .torque_Nm = -4.99f, .flags = 0x1FFu,
    };
    return r;
}

static bool same_bits(float a, float b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static bool records_equal(const tlm_record *a, const tlm_record *b)
{
    return a->servo_mode == b->servo_mode && a->period_us == b->period_us && a->seq == b->seq &&
           a->tick == b->tick && a->enc_position == b->enc_position &&
           same_bits(a->phi_meas, b->phi_meas) && same_bits(a->rate, b->rate) &&
           same_bits(a->x1, b->x1) && same_bits(a->x2, b->x2) &&
           same_bits(a->phi_pred, b->phi_pred) && same_bits(a->xvb_r, b->xvb_r) &&
           same_bits(a->xvb_l, b->xvb_l) && same_bits(a->cl, b->cl) &&
           same_bits(a->innovation, b->innovation) && same_bits(a->lookahead, b->lookahead) &&
           same_bits(a->lookahead_err, b->lookahead_err) &&
           same_bits(a->torque_Nm, b->torque_Nm) && a->flags == b->flags;
}

typedef struct {
    int records, replies, bad_cobs, bad_crc, bad_other;
    tlm_record last;
    tlm_reply last_reply;
    uint64_t last_start;
} tally;

static void feed(tlm_stream *s, const uint8_t *bytes, size_t n, tally *t)
{
    for (size_t i = 0u; i < n; ++i) {
        tlm_frame_kind kind;
        tlm_record rec;
        tlm_reply reply;
        uint64_t start;
        if (!tlm_stream_push(s, bytes[i], &kind, &rec, &reply, &start)) {
            continue;
        }
        t->last_start = start;
        if (kind == TLM_FRAME_RECORD) {
            t->records++;
            t->last = rec;
        } else if (kind == TLM_FRAME_REPLY) {
            t->replies++;
            t->last_reply = reply;
        } else if (kind == TLM_FRAME_BAD_COBS) {
            t->bad_cobs++;
        } else if (kind == TLM_FRAME_BAD_CRC) {
            t->bad_crc++;
        } else {
            t->bad_other++;
        }
    }
}

/* A fresh decoder over bytes[0..n). */
static tally decode_all(const uint8_t *bytes, size_t n)
{
    tlm_stream s;
    tlm_stream_init(&s);
    tally t = {0};
    feed(&s, bytes, n, &t);
    return t;
}

static void test_record_round_trip_bit_exact(void)
{
    uint8_t wire[TLM_WIRE_MAX];
    const tlm_record r = sample_record(42u);
    const size_t n = tlm_encode_record_I(&r, wire);
    CHECK(n <= TLM_WIRE_MAX);
    CHECK_EQ_INT(wire[0], 0);
    CHECK_EQ_INT(wire[n - 1u], 0);
    CHECK(memchr(wire + 1, 0, n - 2u) == NULL);
    const tally t = decode_all(wire, n);
    CHECK_EQ_INT(t.records, 1);
    CHECK(records_equal(&t.last, &r));
    /* NaN and infinities are carried as bits too. */
    tlm_record odd = r;
    const uint32_t nan_bits = 0x7fc00123u;
    memcpy(&odd.cl, &nan_bits, sizeof odd.cl);
    odd.innovation = -1.0f / 0.0f;
    const tally t2 = decode_all(wire, tlm_encode_record_I(&odd, wire));
    CHECK_EQ_INT(t2.records, 1);
    CHECK(records_equal(&t2.last, &odd));
}

static void test_reply_round_trip(void)
{
    uint8_t wire[TLM_WIRE_MAX];
    const char *text = "ok status mode=off";
    const size_t n = tlm_encode_reply(7u, text, strlen(text), wire);
    const tally t = decode_all(wire, n);
    CHECK_EQ_INT(t.replies, 1);
    CHECK_EQ_INT(t.last_reply.seq, 7);
    CHECK_EQ_INT(t.last_reply.len, strlen(text));
    CHECK(memcmp(t.last_reply.text, text, strlen(text)) == 0);
}

static void test_resync_after_garbage(void)
{
    uint8_t stream[4096];
    size_t n = 0u;
    uint32_t seed = 99u;
    /* Garbage with no zero, garbage with zeros, and garbage longer than any
     * frame, each followed by a good frame. */
    for (int round = 0; round < 3; ++round) {
        const size_t junk = round == 2 ? 600u : 37u;
        for (size_t i = 0u; i < junk; ++i) {
            stream[n++] = round == 1 ? (uint8_t)lcg(&seed) : (uint8_t)(1u + lcg(&seed) % 255u);
        }
        const tlm_record r = sample_record((uint32_t)round);
        n += tlm_encode_record_I(&r, stream + n);
    }
    const tally t = decode_all(stream, n);
    CHECK_EQ_INT(t.records, 3);
    CHECK_EQ_INT(t.last.seq, 2);
    CHECK(t.bad_cobs + t.bad_crc + t.bad_other >= 3);
}

static void test_corruption_fails_crc(void)
{
    uint8_t wire[TLM_WIRE_MAX];
    const tlm_record r = sample_record(5u);
    const size_t n = tlm_encode_record_I(&r, wire);
    int detected = 0;
    int tried = 0;
    /* Every single-bit flip inside the frame that leaves no zero byte. */
    for (size_t i = 1u; i + 1u < n; ++i) {
        for (int bit = 0; bit < 8; ++bit) {
            uint8_t copy[TLM_WIRE_MAX];
            memcpy(copy, wire, n);
            copy[i] ^= (uint8_t)(1u << bit);
            if (copy[i] == 0u) {
                continue;
            }
            tried++;
            detected += decode_all(copy, n).records == 0;
        }
    }
    CHECK(tried > 500);
    CHECK_EQ_INT(detected, tried);
}

static void test_truncated_frame_costs_one(void)
{
    uint8_t stream[3 * TLM_WIRE_MAX];
    size_t n = 0u;
    tlm_record r = sample_record(1u);
    n += tlm_encode_record_I(&r, stream + n);
    r.seq = 2u;
    const size_t second = tlm_encode_record_I(&r, stream + n);
    n += second / 2u; /* the ring filled: only half was queued */
    r.seq = 3u;
    n += tlm_encode_record_I(&r, stream + n);
    const tally t = decode_all(stream, n);
    CHECK_EQ_INT(t.records, 2);
    CHECK_EQ_INT(t.last.seq, 3);
}

static void test_wrong_length_with_good_crc(void)
{
    /* A 'T' payload of the wrong length with a valid CRC is still refused. */
    uint8_t payload[20] = {TLM_TYPE_TELEMETRY, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14};
    const uint32_t crc = crc32_I(payload, 16u);
    for (int i = 0; i < 4; ++i) {
        payload[16 + i] = (uint8_t)(crc >> (8 * i));
    }
    tlm_record rec;
    tlm_reply reply;
    CHECK_EQ_INT(tlm_decode_payload(payload, 20u, &rec, &reply), TLM_FRAME_BAD_LENGTH);
    payload[0] = 'X';
    const uint32_t crc2 = crc32_I(payload, 16u);
    for (int i = 0; i < 4; ++i) {
        payload[16 + i] = (uint8_t)(crc2 >> (8 * i));
    }
    CHECK_EQ_INT(tlm_decode_payload(payload, 20u, &rec, &reply), TLM_FRAME_BAD_TYPE);
}

int main(void)
{
    RUN_TEST(test_crc32_check_value);
    RUN_TEST(test_cobs_round_trip);
    RUN_TEST(test_cobs_rejects_bad_input);
    RUN_TEST(test_record_round_trip_bit_exact);
    RUN_TEST(test_reply_round_trip);
    RUN_TEST(test_resync_after_garbage);
    RUN_TEST(test_corruption_fails_crc);
    RUN_TEST(test_truncated_frame_costs_one);
    RUN_TEST(test_wrong_length_with_good_crc);
    return harness_finish("test_fw_telemetry");
}
