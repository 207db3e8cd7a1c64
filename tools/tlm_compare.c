/*
 * tlm_compare: decode the telemetry of the emulated board and of the host
 * build on the same replay log, and require them to be the same, tick by
 * tick and bit for bit; say where the first difference is.
 *
 *   tlm_compare BOARD.bin HOST.bin TICKS [--wrap]
 *
 * Checks, each reported: both streams decode without a bad frame; each has
 * exactly TICKS records with seq 0..TICKS-1 and no drop flag (a frame the
 * board lost shows as a gap); every field of every record is identical
 * (floats compared as bits, except that any two NaNs are equal: a NaN's
 * sign and payload are the platform's, ARM's default NaN is positive and
 * x86's negative; the NaN fields are counted and printed); the command replies are the same, in order;
 * and the run exercised the predictions (a release, an active shadow,
 * matured look-ahead errors) and two servo modes with torque, so identity
 * means something. Prints "tlm_compare: P/T checks ok"; exit 0 when all pass.
 */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "telemetry.h"

#define MAX_REPLIES 64u

typedef struct {
    tlm_record *rec;
    size_t n;
    tlm_reply replies[MAX_REPLIES];
    size_t n_replies;
    size_t bad_frames;
    uint64_t first_bad_offset;
} stream;

static int load(const char *path, stream *s)
{
    memset(s, 0, sizeof *s);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        perror(path);
        return -1;
    }
    size_t cap = 4096;
    s->rec = malloc(cap * sizeof *s->rec);
    static tlm_stream dec;
    tlm_stream_init(&dec);
    int c;
    while (s->rec != NULL && (c = fgetc(f)) != EOF) {
        tlm_frame_kind kind;
        tlm_record r;
        tlm_reply reply;
        uint64_t start;
        if (!tlm_stream_push(&dec, (uint8_t)c, &kind, &r, &reply, &start)) {
            continue;
        }
        if (kind == TLM_FRAME_RECORD) {
            if (s->n == cap) {
                cap *= 2;
                tlm_record *grown = realloc(s->rec, cap * sizeof *s->rec);
                if (grown == NULL) {
                    free(s->rec);
                    s->rec = NULL;
                    break;
                }
                s->rec = grown;
            }
            s->rec[s->n++] = r;
        } else if (kind == TLM_FRAME_REPLY) {
            if (s->n_replies < MAX_REPLIES) {
                s->replies[s->n_replies] = reply;
            }
            s->n_replies++;
        } else {
            if (s->bad_frames++ == 0) {
                s->first_bad_offset = start;
            }
        }
    }
    fclose(f);
    if (s->rec == NULL) {
        fprintf(stderr, "%s: out of memory\n", path);
        return -1;
    }
    return 0;
}

static uint32_t bits(float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

/* The first field where a and b differ, or NULL; *va, *vb its values. */
static const char *first_difference(const tlm_record *a, const tlm_record *b, double *va,
                                    double *vb, uint32_t *ba, uint32_t *bb)
{
#define INT_FIELD(f)                                                                              \
    if (a->f != b->f) {                                                                           \
        *va = (double)a->f;                                                                       \
        *vb = (double)b->f;                                                                       \
        *ba = (uint32_t)a->f;                                                                     \
        *bb = (uint32_t)b->f;                                                                     \
        return #f;                                                                                \
    }
#define FLOAT_FIELD(f)                                                                            \
    if (bits(a->f) != bits(b->f) && !(isnan(a->f) && isnan(b->f))) {                              \
        *va = (double)a->f;                                                                       \
        *vb = (double)b->f;                                                                       \
        *ba = bits(a->f);                                                                         \
        *bb = bits(b->f);                                                                         \
        return #f;                                                                                \
    }
    INT_FIELD(seq)
    INT_FIELD(tick)
    INT_FIELD(servo_mode)
    INT_FIELD(period_us)
    INT_FIELD(enc_position)
    FLOAT_FIELD(phi_meas)
    FLOAT_FIELD(rate)
    FLOAT_FIELD(x1)
    FLOAT_FIELD(x2)
    FLOAT_FIELD(phi_pred)
    FLOAT_FIELD(xvb_r)
    FLOAT_FIELD(xvb_l)
    FLOAT_FIELD(cl)
    FLOAT_FIELD(innovation)
    FLOAT_FIELD(lookahead)
    FLOAT_FIELD(lookahead_err)
    FLOAT_FIELD(torque_Nm)
    INT_FIELD(flags)
#undef INT_FIELD
#undef FLOAT_FIELD
    return NULL;
}

static int passed, total;

static void check(int ok, const char *what)
{
    ++total;
    passed += ok != 0;
    printf("  %s: %s\n", ok ? "ok  " : "FAIL", what);
}

static int complete(const char *name, const stream *s, size_t ticks)
{
    int ok = s->n == ticks;
    for (size_t k = 0; ok && k < s->n; ++k) {
        if (s->rec[k].seq != k || (s->rec[k].flags & TLM_FLAG_TLM_DROPPED) != 0u) {
            printf("  %s: record %zu has seq %" PRIu32 " flags 0x%" PRIx32 "\n", name, k,
                   s->rec[k].seq, s->rec[k].flags);
            ok = 0;
        }
    }
    if (s->n != ticks) {
        printf("  %s: %zu records for %zu ticks\n", name, s->n, ticks);
    }
    return ok;
}

int main(int argc, char **argv)
{
    const int wrap = argc == 5 && strcmp(argv[4], "--wrap") == 0;
    if (argc != 4 && !wrap) {
        fprintf(stderr, "usage: tlm_compare BOARD.bin HOST.bin TICKS [--wrap]\n");
        return 2;
    }
    const size_t ticks = (size_t)strtoul(argv[3], NULL, 10);
    stream board, host;
    if (load(argv[1], &board) != 0 || load(argv[2], &host) != 0) {
        return 1;
    }
    if (board.bad_frames != 0) {
        printf("  board: %zu bad frames, the first at byte %" PRIu64 "\n", board.bad_frames,
               board.first_bad_offset);
    }
    check(board.bad_frames == 0 && host.bad_frames == 0, "every frame decodes (COBS, CRC)");
    check(complete("board", &board, ticks), "board: one record per tick, none dropped");
    check(complete("host", &host, ticks), "host: one record per tick, none dropped");

    const size_t n = board.n < host.n ? board.n : host.n;
    size_t k = 0;
    const char *field = NULL;
    double va = 0, vb = 0;
    uint32_t ba = 0, bb = 0;
    for (; k < n && field == NULL; ++k) {
        field = first_difference(&board.rec[k], &host.rec[k], &va, &vb, &ba, &bb);
    }
    if (field != NULL) {
        --k;
        printf("  first difference: record %zu (tick %" PRIu32 "), field %s: board %.9g (0x%08" PRIx32
               "), host %.9g (0x%08" PRIx32 ")\n",
               k, board.rec[k].tick, field, va, ba, vb, bb);
    }
    check(field == NULL && n > 0, "board and host bit-identical in every field of every tick");

    int same_replies = board.n_replies == host.n_replies && board.n_replies <= MAX_REPLIES;
    for (size_t i = 0; same_replies && i < board.n_replies; ++i) {
        const tlm_reply *a = &board.replies[i], *b = &host.replies[i];
        same_replies = a->seq == b->seq && a->len == b->len && memcmp(a->text, b->text, a->len) == 0;
        if (!same_replies) {
            printf("  reply %zu differs: board \"%.*s\", host \"%.*s\"\n", i, (int)a->len, a->text,
                   (int)b->len, b->text);
        }
    }
    if (board.n_replies != host.n_replies) {
        printf("  %zu replies from the board, %zu from the host\n", board.n_replies, host.n_replies);
    }
    check(same_replies, "the same command replies, in the same order");

    size_t nans = 0;
    for (size_t i = 0; i < board.n; ++i) {
        const tlm_record *r = &board.rec[i];
        const float v[] = {r->phi_meas,   r->rate,      r->x1,        r->x2,
                           r->phi_pred,   r->xvb_r,     r->xvb_l,     r->cl,
                           r->innovation, r->lookahead, r->lookahead_err, r->torque_Nm};
        for (size_t j = 0; j < sizeof v / sizeof v[0]; ++j) {
            nans += isnan(v[j]) != 0;
        }
    }
    if (nans != 0) {
        printf("  board: %zu NaN fields (equal to the host's NaNs but for sign and payload)\n", nans);
    }

    size_t releases = 0, shadow = 0, matured = 0, torque = 0;
    uint32_t modes = 0;
    for (size_t i = 0; i < board.n; ++i) {
        releases += (board.rec[i].flags & TLM_FLAG_RELEASE) != 0u;
        shadow += (board.rec[i].flags & TLM_FLAG_SHADOW_ACTIVE) != 0u;
        matured += (board.rec[i].flags & TLM_FLAG_LOOKAHEAD_ERR) != 0u;
        if (board.rec[i].torque_Nm != 0.0f && board.rec[i].servo_mode < 32u) {
            ++torque;
            modes |= 1u << board.rec[i].servo_mode;
        }
    }
    int n_modes = 0;
    for (; modes != 0u; modes &= modes - 1u) {
        ++n_modes;
    }
    printf("  board: %zu records, %zu release, %zu shadow ticks, %zu matured look-aheads, "
           "%zu ticks with torque in %d servo modes, %zu replies\n",
           board.n, releases, shadow, matured, torque, n_modes, board.n_replies);
    if (wrap) {
        int32_t lo = 0, hi = 0;
        for (size_t i = 0; i < board.n; ++i) {
            lo = board.rec[i].enc_position < lo ? board.rec[i].enc_position : lo;
            hi = board.rec[i].enc_position > hi ? board.rec[i].enc_position : hi;
        }
        const int32_t end = board.n > 0 ? board.rec[board.n - 1].enc_position : 0;
        printf("  board: encoder from %ld to %ld counts, %ld at the end\n", (long)lo, (long)hi,
               (long)end);
        check(hi > 65536 && end < hi - 65536, "the position passed the 16-bit range up and back down");
    } else {
        check(releases >= 1 && shadow > ticks / 2 && matured > ticks / 2 && torque > ticks / 4 &&
                  n_modes >= 2,
              "the run exercised release, shadow, look-ahead and two servo modes");
    }
    printf("tlm_compare: %d/%d checks ok\n", passed, total);
    free(board.rec);
    free(host.rec);
    return passed == total ? 0 : 1;
}
