/*
 * rollsim decode's round trip (host-sim/decode.h): whatever the capture,
 * every log decode writes reads back through the project's rig-log reader
 * with one sample per frame written, and the logs together hold every kept
 * frame once, in order.
 *
 * The input is a script, so that the fuzzer reaches valid frames (random
 * bytes almost never pass the CRC): each 12-byte step forges one telemetry
 * record with the board's encoder (seq and tick steps, control period,
 * torque bits, release flag taken from the bytes: drops, repeats, ticks
 * going back, wrapping, decimation and period changes all reachable), or,
 * when its first byte says so, puts its bytes raw into the stream
 * (garbage, cut frames).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "decode.h"
#include "fuzz.h"
#include "riglog.h"

const char fuzz_target_name[] = "decode";

#define STEP 12u

static uint32_t u32_at(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void forge(decode_capture *c, const uint8_t *p, uint32_t *seq, uint32_t *tick)
{
    if ((p[0] & 0x0Fu) == 0x0Fu) {
        decode_feed(c, p + 1, STEP - 1u);
        return;
    }
    /* mostly regular steps, sometimes anything */
    *seq += (p[0] & 0x10u) ? (uint32_t)(int8_t)p[1] : 1u;
    *tick += (p[0] & 0x20u) ? u32_at(p + 2) : (uint32_t)(p[1] & 0x03u) + 1u;
    tlm_record r;
    memset(&r, 0, sizeof r);
    r.seq = *seq;
    r.tick = *tick;
    r.period_us = (p[0] & 0x40u) ? (uint16_t)(p[6] | p[7] << 8) : 1000u;
    r.enc_position = (int32_t)u32_at(p + 8) >> (p[0] & 0x07u);
    uint32_t bits = u32_at(p + 6);
    memcpy(&r.torque_Nm, &bits, sizeof bits);
    if ((p[0] & 0x80u) == 0u) {
        r.torque_Nm = (float)(int8_t)p[7] * 0.01f;
    }
    r.flags = (p[11] & 0x01u) ? TLM_FLAG_RELEASE : 0u;
    uint8_t wire[TLM_WIRE_MAX];
    decode_feed(c, wire, tlm_encode_record_I(&r, wire));
}

static void round_trip(const decode_capture *c, bool from_release)
{
    size_t first, n;
    if (!decode_select(c, from_release, &first, &n)) {
        return;
    }
    enum { MAX_SEGMENTS = 256 };
    static decode_segment seg[MAX_SEGMENTS];
    const size_t parts = decode_split(c, first, n, seg, MAX_SEGMENTS);
    size_t rows = 0u;
    for (size_t k = 0u; k < parts && k < MAX_SEGMENTS; ++k) {
        FUZZ_REQUIRE(seg[k].first == first + rows && seg[k].n > 0u);
        rows += seg[k].n;
        char *text = NULL;
        size_t len = 0u;
        FILE *out = open_memstream(&text, &len);
        FUZZ_REQUIRE(out != NULL);
        FUZZ_REQUIRE(decode_write(out, c, &seg[k], "fuzz\ninput", k + 1u, parts) == 0);
        fclose(out);
        riglog log;
        char err[RIGLOG_ERR_LEN];
        const int rc = riglog_parse("decoded.csv", text, len, &log, err);
        if (rc != 0) {
            fprintf(stderr, "decode wrote a log its reader refuses: %s\n", err);
        }
        FUZZ_REQUIRE(rc == 0);
        FUZZ_REQUIRE(rc != 0 || log.n == seg[k].n);
        if (rc == 0) {
            riglog_free(&log);
        }
        free(text);
    }
    FUZZ_REQUIRE(parts > MAX_SEGMENTS || rows == n);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    decode_capture c;
    decode_init(&c, NULL, NULL);
    uint32_t seq = 0u, tick = 0u;
    for (size_t i = 0u; i + STEP <= size; i += STEP) {
        forge(&c, data + i, &seq, &tick);
    }
    decode_finish(&c);
    if (!c.out_of_memory) {
        round_trip(&c, false);
        round_trip(&c, true);
    }
    decode_free(&c);
    return 0;
}
