/*
 * rollsim decode: telemetry bytes from the board (firmware/telemetry.h) to
 * a rig-log CSV with the on-board estimate and predictions as extra
 * columns, so that a flight log goes straight into identify and trace.
 *
 * Two passes over the input: the first counts frames and dates them
 * (control period, decimation), the second writes the rows. The stream's
 * defects are reported on stderr with byte offsets: garbage or a cut frame
 * (resync), a CRC failure, frames missing (a gap in seq) or repeated (seq
 * not increasing: the repeat is not written).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "commands.h"
#include "numtext.h"
#include "telemetry.h"

#define DEFECTS_SHOWN 10
/* Frames kept to look back from a release to the wing's last still frame:
 * longer than the release detector's 30 ms window at 1 kHz. */
#define RECENT 64u
#define ENCODER_CPR 16384

typedef struct {
    unsigned long long records;   /* valid telemetry frames */
    unsigned long long written;   /* records in the CSV */
    unsigned long long replies;
    unsigned long long resyncs;   /* invalid frames of any kind */
    unsigned long long crc_failures;
    unsigned long long dropped;   /* missing seq numbers */
    unsigned long long duplicated;/* seq not above the last written */
    unsigned defects_shown;
    uint16_t period_us;
    uint32_t decimation;          /* ticks between consecutive frames */
    bool period_changed;
    /* --from-release: the run from the first release to the next */
    bool have_release;
    uint32_t release_start_tick;  /* the wing's last still frame before it */
    bool have_run_end;
    uint32_t run_end_tick;        /* the next release, not included */
    uint32_t recent_tick[RECENT];
    int32_t recent_enc[RECENT];
    unsigned recent_n;
} decode_stats;

typedef struct {
    const char *in_path;
    const char *out_path;
    bool print_replies;
    bool from_release;
} decode_options;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rollsim decode IN.bin --out OUT.csv [--replies] [--from-release]\n"
            "\n"
            "  IN.bin        telemetry bytes as the board sent them (UART capture)\n"
            "  --out FILE    rig-log CSV: t_s,enc_counts,u_Nm and the on-board columns\n"
            "                (docs/protocol.md); written atomically\n"
            "  --replies     print the command replies found in the stream\n"
            "  --from-release  only the first release: from the wing's last still frame\n"
            "                before the board flagged it (t_s = 0 there, the log's first\n"
            "                angle the release angle) up to the next release: the run\n"
            "                identify and trace expect\n"
            "\n"
            "Exit status: 0 a clean stream; 1 the stream had defects (resyncs, CRC\n"
            "failures, dropped or duplicated frames: counted on stderr, the CSV holds\n"
            "every good frame once); 2 bad usage, unreadable input, no telemetry frame,\n"
            "or the output could not be written (nothing is left behind).\n");
}

static void defect(decode_stats *st, const char *path, unsigned long long offset, const char *what)
{
    if (st->defects_shown < DEFECTS_SHOWN) {
        fprintf(stderr, "%s: byte %llu: %s\n", path, offset, what);
    } else if (st->defects_shown == DEFECTS_SHOWN) {
        fprintf(stderr, "%s: (further defects only counted)\n", path);
    }
    st->defects_shown++;
}

static const char *frame_defect(tlm_frame_kind kind)
{
    switch (kind) {
    case TLM_FRAME_BAD_CRC:
        return "CRC failure: frame skipped";
    case TLM_FRAME_BAD_LENGTH:
        return "frame of a wrong length: skipped";
    case TLM_FRAME_BAD_TYPE:
        return "frame of an unknown type: skipped";
    case TLM_FRAME_BAD_COBS:
    default:
        return "garbage or a cut frame: resynchronised at the next delimiter";
    }
}

static void write_row(FILE *out, const tlm_record *r, uint16_t period_us, uint32_t tick0)
{
    char t[NUMTEXT_LEN];
    format_double((double)(r->tick - tick0) * (double)period_us / 1e6, t);
    const float values[] = {r->torque_Nm, r->phi_meas,   r->rate,      r->x1,
                            r->x2,        r->phi_pred,   r->xvb_r,     r->xvb_l,
                            r->cl,        r->innovation, r->lookahead, r->lookahead_err};
    fprintf(out, "%s,%ld", t, (long)r->enc_position);
    for (size_t i = 0u; i < sizeof values / sizeof values[0]; ++i) {
        char v[NUMTEXT_LEN];
        format_float(values[i], v);
        fprintf(out, ",%s", v);
        if (i == 0u) {
            fprintf(out, ",%lu,%lu,%u", (unsigned long)r->tick, (unsigned long)r->seq,
                    (unsigned)r->servo_mode);
        }
    }
    fprintf(out, ",%lu\n", (unsigned long)r->flags);
}

/* The last frame before the newest in which the wing had not moved since
 * the frame before it: where the release began. */
static uint32_t last_still_tick(const decode_stats *st)
{
    const unsigned n = st->recent_n < RECENT ? st->recent_n : RECENT;
    /* cppcheck's whole-program pass follows only the zeroed stats. */
    /* cppcheck-suppress knownConditionTrueFalse */
    for (unsigned back = 1u; back + 1u < n; ++back) {
        const unsigned i = (st->recent_n - 1u - back) % RECENT;
        const unsigned before = (st->recent_n - 2u - back) % RECENT;
        if (st->recent_enc[i] == st->recent_enc[before]) {
            return st->recent_tick[i];
        }
    }
    return st->recent_tick[(st->recent_n - n) % RECENT];
}

static void note_release(decode_stats *st, const tlm_record *r)
{
    st->recent_tick[st->recent_n % RECENT] = r->tick;
    st->recent_enc[st->recent_n % RECENT] = r->enc_position;
    st->recent_n++;
    if ((r->flags & TLM_FLAG_RELEASE) == 0u) {
        return;
    }
    if (!st->have_release) {
        st->have_release = true;
        st->release_start_tick = last_still_tick(st);
    } else if (!st->have_run_end) {
        st->have_run_end = true;
        st->run_end_tick = r->tick;
    }
}

static bool in_run(const decode_options *o, const decode_stats *st, uint32_t tick)
{
    if (!o->from_release) {
        return true;
    }
    return tick >= st->release_start_tick && (!st->have_run_end || tick < st->run_end_tick);
}

/*
 * One pass over the input; with out, the rows are written. Returns 0, or
 * -1 after printing why the input could not be read.
 */
static int pass(const decode_options *o, decode_stats *st, FILE *out)
{
    FILE *in = fopen(o->in_path, "rb");
    if (in == NULL) {
        fprintf(stderr, "rollsim decode: %s: %s\n", o->in_path, strerror(errno));
        return -1;
    }
    const bool report = out == NULL; /* defects are told once, in pass 1 */
    tlm_stream s;
    tlm_stream_init(&s);
    bool have_last = false;
    uint32_t last_seq = 0u, last_tick = 0u;
    static uint8_t chunk[1u << 16];
    size_t n;
    while ((n = fread(chunk, 1u, sizeof chunk, in)) > 0u) {
        for (size_t i = 0u; i < n; ++i) {
            tlm_frame_kind kind;
            tlm_record rec;
            tlm_reply reply;
            uint64_t start;
            if (!tlm_stream_push(&s, chunk[i], &kind, &rec, &reply, &start)) {
                continue;
            }
            if (kind == TLM_FRAME_REPLY) {
                if (report) {
                    st->replies++;
                    if (o->print_replies) {
                        printf("reply %u: %.*s\n", (unsigned)reply.seq, (int)reply.len,
                               reply.text);
                    }
                }
                continue;
            }
            if (kind != TLM_FRAME_RECORD) {
                if (report) {
                    st->resyncs++;
                    st->crc_failures += kind == TLM_FRAME_BAD_CRC;
                    defect(st, o->in_path, (unsigned long long)start, frame_defect(kind));
                }
                continue;
            }
            if (have_last && (int32_t)(rec.seq - last_seq) <= 0) {
                if (report) {
                    st->duplicated++;
                    defect(st, o->in_path, (unsigned long long)start,
                           "frame repeated (seq not increasing): not written");
                }
                continue;
            }
            if (report) {
                st->records++;
                if (have_last && rec.seq != last_seq + 1u) {
                    st->dropped += rec.seq - last_seq - 1u;
                    defect(st, o->in_path, (unsigned long long)start,
                           "frames missing before this one (gap in seq)");
                } else if (have_last && st->decimation == 0u) {
                    st->decimation = rec.tick - last_tick;
                }
                if (st->records == 1u) {
                    st->period_us = rec.period_us;
                } else if (rec.period_us != st->period_us) {
                    st->period_changed = true;
                }
                note_release(st, &rec);
            } else if (in_run(o, st, rec.tick)) {
                write_row(out, &rec, st->period_us, o->from_release ? st->release_start_tick : 0u);
                st->written++;
            }
            have_last = true;
            last_seq = rec.seq;
            last_tick = rec.tick;
        }
    }
    if (report && (s.len > 0u || s.overflow)) {
        st->resyncs++;
        defect(st, o->in_path, (unsigned long long)s.frame_start,
               "the file ends inside a frame: skipped");
    }
    const bool failed = ferror(in) != 0;
    fclose(in);
    if (failed) {
        fprintf(stderr, "rollsim decode: %s: read error\n", o->in_path);
        return -1;
    }
    return 0;
}

static int parse_args(int argc, char **argv, decode_options *o)
{
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            o->out_path = argv[++i];
        } else if (strcmp(argv[i], "--replies") == 0) {
            o->print_replies = true;
        } else if (strcmp(argv[i], "--from-release") == 0) {
            o->from_release = true;
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 1;
        } else if (argv[i][0] != '-' && o->in_path == NULL) {
            o->in_path = argv[i];
        } else {
            fprintf(stderr, "rollsim decode: unexpected argument '%s'\n", argv[i]);
            usage(stderr);
            return -1;
        }
    }
    if (o->in_path == NULL || o->out_path == NULL) {
        fprintf(stderr, "rollsim decode: an input file and --out are required\n");
        usage(stderr);
        return -1;
    }
    return 0;
}

int cmd_decode(int argc, char **argv)
{
    decode_options o = {0};
    const int args = parse_args(argc, argv, &o);
    if (args != 0) {
        return args > 0 ? 0 : 2;
    }
    decode_stats st = {0};
    if (pass(&o, &st, NULL) != 0) {
        return 2;
    }
    if (st.records == 0u) {
        fprintf(stderr, "rollsim decode: %s: no telemetry frame in %s\n", o.in_path,
                st.resyncs > 0u ? "the garbage" : "the file");
        return 2;
    }
    if (st.period_us == 0u || st.period_changed) {
        fprintf(stderr, "rollsim decode: %s: the control period is %s: no time column\n",
                o.in_path, st.period_changed ? "not the same in every frame" : "zero");
        return 2;
    }
    if (o.from_release && !st.have_release) {
        fprintf(stderr, "rollsim decode: %s: --from-release: no release flagged in the stream\n",
                o.in_path);
        return 2;
    }
    const uint32_t decimation = st.decimation == 0u ? 1u : st.decimation;
    atomic_file af;
    FILE *out = atomic_open(&af, o.out_path);
    if (out == NULL) {
        fprintf(stderr, "rollsim decode: %s: %s\n", o.out_path, strerror(errno));
        return 2;
    }
    char hz[NUMTEXT_LEN];
    snprintf(hz, sizeof hz, "%.10g", 1e6 / ((double)st.period_us * (double)decimation));
    fprintf(out,
            "# rollrig-log 1\n"
            "# sample_hz=%s\n"
            "# encoder_cpr=%d\n"
            "# source=rollsim decode %s\n"
            "# frames=%llu dropped=%llu duplicated=%llu crc_failures=%llu resyncs=%llu\n"
            "t_s,enc_counts,u_Nm,tick,seq,servo_mode,phi_meas_rad,rate_radps,x1,x2,"
            "phi_pred_rad,xvb_r,xvb_l,cl,innovation_rad,lookahead_rad,lookahead_err_rad,flags\n",
            hz, ENCODER_CPR, o.in_path, st.records, st.dropped, st.duplicated, st.crc_failures,
            st.resyncs);
    if (pass(&o, &st, out) != 0 || ferror(out) != 0) {
        atomic_abort(&af);
        return 2;
    }
    if (atomic_commit(&af) != 0) {
        fprintf(stderr, "rollsim decode: %s: %s\n", o.out_path, strerror(errno));
        return 2;
    }
    fprintf(stderr,
            "%s: %llu frames written, %llu replies, %llu dropped, %llu duplicated, "
            "%llu CRC failures, %llu resyncs\n",
            o.in_path, st.written, st.replies, st.dropped, st.duplicated, st.crc_failures,
            st.resyncs);
    if (st.dropped > 0u) {
        fprintf(stderr, "%s: the CSV has gaps where frames were dropped: identify and trace "
                        "need a regular time column\n", o.in_path);
    }
    const bool clean = st.resyncs == 0u && st.dropped == 0u && st.duplicated == 0u;
    return clean ? 0 : 1;
}
