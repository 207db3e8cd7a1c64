/*
 * rollsim decode: telemetry bytes from the board (firmware/codec/telemetry.h) to
 * rig-log CSVs with the on-board estimate and predictions as extra
 * columns, so that a flight log goes straight into identify and trace.
 *
 * The input is read once, front to back (a pipe, a FIFO or standard input
 * work as a file does); the valid frames are kept in memory (about 80 bytes
 * each) and written when the input ends. The stream's defects are reported
 * on stderr with byte offsets: garbage or a cut frame (resync), a CRC
 * failure, frames missing (a gap in seq) or repeated (seq not increasing:
 * the repeat is not written).
 *
 * Every log written reads back through the project's rig-log reader: a
 * capture whose time base breaks (frames dropped, the decimation or the
 * period changed, the tick went back) is cut there into numbered logs
 * OUT-1.csv, OUT-2.csv, ..., and decode says so.
 */
#include "decode.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "commands.h"
#include "numtext.h"

#define DEFECTS_SHOWN 10
#define ENCODER_CPR 16384
/* Logs one capture may be cut into; beyond, decode refuses the capture. */
#define MAX_PARTS 1000u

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
            "  IN.bin        telemetry bytes as the board sent them (UART capture); a\n"
            "                pipe, a FIFO or - (standard input) too: read once\n"
            "  --out FILE    rig-log CSV: t_s,enc_counts,u_Nm and the on-board columns\n"
            "                (docs/protocol.md); written atomically; - for standard\n"
            "                output. A capture whose time base breaks is cut there into\n"
            "                FILE-1.csv, FILE-2.csv, ... (each a regular rig log)\n"
            "  --replies     print the command replies found in the stream\n"
            "  --from-release  only the first release: from the wing's last still frame\n"
            "                before the board flagged it (t_s = 0 there, the log's first\n"
            "                angle the release angle) up to the next release: the run\n"
            "                identify and trace expect\n"
            "\n"
            "Exit status: 0 a clean stream; 1 the stream had defects (resyncs, CRC\n"
            "failures, dropped or duplicated frames: counted on stderr, the logs hold\n"
            "every good frame once), or the input could not be read, held no telemetry\n"
            "frame, or the output could not be written (nothing is left behind);\n"
            "2 bad command line.\n");
}

static void defect(decode_capture *c, unsigned long long offset, const char *what)
{
    decode_stats *st = &c->st;
    if (c->name != NULL && st->defects_shown < DEFECTS_SHOWN) {
        fprintf(stderr, "%s: byte %llu: %s\n", c->name, offset, what);
    } else if (c->name != NULL && st->defects_shown == DEFECTS_SHOWN) {
        fprintf(stderr, "%s: (further defects only counted)\n", c->name);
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

static void write_row(FILE *out, const tlm_record *r, uint16_t period_us, uint64_t ticks)
{
    char t[NUMTEXT_LEN];
    format_double((double)ticks * (double)period_us / 1e6, t);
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

void decode_init(decode_capture *c, const char *name, FILE *replies)
{
    memset(c, 0, sizeof *c);
    c->name = name;
    c->replies = replies;
    tlm_stream_init(&c->s);
}

void decode_free(decode_capture *c)
{
    free(c->rec);
    c->rec = NULL;
    c->n = c->cap = 0u;
}

static void keep(decode_capture *c, const tlm_record *r)
{
    if (c->n == c->cap) {
        const size_t cap = c->cap == 0u ? 4096u : 2u * c->cap;
        tlm_record *grown = realloc(c->rec, cap * sizeof *grown);
        if (grown == NULL) {
            c->out_of_memory = true;
            return;
        }
        c->rec = grown;
        c->cap = cap;
    }
    c->rec[c->n++] = *r;
}

static void take_frame(decode_capture *c, tlm_frame_kind kind, const tlm_record *rec,
                       const tlm_reply *reply, uint64_t start)
{
    decode_stats *st = &c->st;
    if (kind == TLM_FRAME_REPLY) {
        st->replies++;
        if (c->replies != NULL) {
            fprintf(c->replies, "reply %u: %.*s\n", (unsigned)reply->seq, (int)reply->len,
                    reply->text);
        }
        return;
    }
    if (kind != TLM_FRAME_RECORD) {
        st->resyncs++;
        st->crc_failures += kind == TLM_FRAME_BAD_CRC;
        defect(c, (unsigned long long)start, frame_defect(kind));
        return;
    }
    if (c->have_seq && (int32_t)(rec->seq - c->last_seq) <= 0) {
        st->duplicated++;
        defect(c, (unsigned long long)start, "frame repeated (seq not increasing): not written");
        return;
    }
    if (c->have_seq && rec->seq != c->last_seq + 1u) {
        st->dropped += rec->seq - c->last_seq - 1u;
        defect(c, (unsigned long long)start, "frames missing before this one (gap in seq)");
    }
    c->have_seq = true;
    c->last_seq = rec->seq;
    if (rec->period_us == 0u || !isfinite(rec->torque_Nm)) {
        /* No time column, or a torque no rig log may hold: a gap instead. */
        st->unusable++;
        defect(c, (unsigned long long)start,
               rec->period_us == 0u ? "control period 0: frame not written"
                                    : "torque not finite: frame not written");
        return;
    }
    st->records++;
    keep(c, rec);
}

void decode_feed(decode_capture *c, const uint8_t *data, size_t len)
{
    for (size_t i = 0u; i < len && !c->out_of_memory; ++i) {
        tlm_frame_kind kind;
        tlm_record rec;
        tlm_reply reply;
        uint64_t start;
        if (tlm_stream_push(&c->s, data[i], &kind, &rec, &reply, &start)) {
            take_frame(c, kind, &rec, &reply, start);
        }
    }
}

void decode_finish(decode_capture *c)
{
    if (c->s.len > 0u || c->s.overflow) {
        c->st.resyncs++;
        defect(c, (unsigned long long)c->s.frame_start, "the input ends inside a frame: skipped");
    }
}

/* The last frame before rec[i] in which the wing had not moved since the
 * frame before it, looking back at most DECODE_RECENT frames: where the
 * release began. */
static size_t last_still(const decode_capture *c, size_t i)
{
    const size_t oldest = i + 1u > DECODE_RECENT ? i + 1u - DECODE_RECENT : 0u;
    for (size_t k = i; k > oldest + 1u; --k) {
        if (c->rec[k - 1u].enc_position == c->rec[k - 2u].enc_position) {
            return k - 1u;
        }
    }
    return oldest;
}

bool decode_select(const decode_capture *c, bool from_release, size_t *first, size_t *n)
{
    *first = 0u;
    *n = c->n;
    if (!from_release) {
        return true;
    }
    size_t k = 0u;
    while (k < c->n && (c->rec[k].flags & TLM_FLAG_RELEASE) == 0u) {
        ++k;
    }
    if (k == c->n) {
        return false;
    }
    *first = last_still(c, k);
    size_t end = k + 1u;
    while (end < c->n && (c->rec[end].flags & TLM_FLAG_RELEASE) == 0u) {
        ++end;
    }
    *n = end - *first;
    return true;
}

size_t decode_split(const decode_capture *c, size_t first, size_t n, decode_segment *seg,
                    size_t max)
{
    size_t count = 0u;
    decode_segment cur = {first, 0u, 0u, 0u};
    for (size_t i = first; i < first + n; ++i) {
        const tlm_record *r = &c->rec[i];
        if (cur.n > 0u) {
            const tlm_record *prev = &c->rec[i - 1u];
            const uint32_t step = r->tick - prev->tick; /* a 2^32 wrap is a step like any */
            const bool regular = r->period_us == cur.period_us && (int32_t)step > 0 &&
                                 (cur.n == 1u || step == cur.decimation);
            if (regular) {
                cur.decimation = step;
                cur.n++;
                continue;
            }
            if (count < max) {
                seg[count] = cur;
            }
            count++;
        }
        cur = (decode_segment){i, 1u, 0u, r->period_us};
    }
    if (cur.n > 0u) {
        if (count < max) {
            seg[count] = cur;
        }
        count++;
    }
    for (size_t k = 0u; k < count && k < max; ++k) {
        if (seg[k].n == 1u) {
            /* One row has no step of its own: its neighbours' or 1. */
            seg[k].decimation = k > 0u ? seg[k - 1u].decimation
                                       : (k + 1u < count && k + 1u < max ? seg[k + 1u].decimation : 1u);
            seg[k].decimation = seg[k].decimation == 0u ? 1u : seg[k].decimation;
        }
    }
    return count;
}

int decode_write(FILE *out, const decode_capture *c, const decode_segment *seg, const char *source,
                 size_t part, size_t parts)
{
    const decode_stats *st = &c->st;
    char hz[NUMTEXT_LEN];
    snprintf(hz, sizeof hz, "%.10g", 1e6 / ((double)seg->period_us * (double)seg->decimation));
    fprintf(out,
            "# rollrig-log 1\n"
            "# sample_hz=%s\n"
            "# encoder_cpr=%d\n"
            "# source=rollsim decode ",
            hz, ENCODER_CPR);
    for (const char *ch = source; *ch != '\0'; ++ch) {
        /* a path is free text: a control byte would end the comment line */
        fputc((unsigned char)*ch < 0x20u ? '?' : *ch, out);
    }
    fprintf(out,
            "\n# part=%zu of %zu: frames %zu..%zu of the capture\n"
            "# frames=%llu dropped=%llu duplicated=%llu crc_failures=%llu resyncs=%llu "
            "unusable=%llu\n"
            "t_s,enc_counts,u_Nm,tick,seq,servo_mode,phi_meas_rad,rate_radps,x1,x2,"
            "phi_pred_rad,xvb_r,xvb_l,cl,innovation_rad,lookahead_rad,lookahead_err_rad,flags\n",
            part, parts, seg->first + 1u, seg->first + seg->n, st->records, st->dropped,
            st->duplicated, st->crc_failures, st->resyncs, st->unusable);
    uint64_t ticks = 0u;
    for (size_t i = seg->first; i < seg->first + seg->n; ++i) {
        if (i > seg->first) {
            ticks += (uint32_t)(c->rec[i].tick - c->rec[i - 1u].tick);
        }
        write_row(out, &c->rec[i], seg->period_us, ticks);
    }
    return ferror(out);
}

/* ---- the command ------------------------------------------------------ */

static int parse_args(int argc, char **argv, decode_options *o)
{
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc && o->out_path == NULL) {
            o->out_path = argv[++i];
        } else if (strcmp(argv[i], "--replies") == 0) {
            o->print_replies = true;
        } else if (strcmp(argv[i], "--from-release") == 0) {
            o->from_release = true;
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 1;
        } else if ((argv[i][0] != '-' || strcmp(argv[i], "-") == 0) && o->in_path == NULL) {
            o->in_path = argv[i];
        } else {
            fprintf(stderr, "rollsim decode: unexpected argument '%s' (--out, --replies, "
                            "--from-release, --help)\n", argv[i]);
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

/* Read the whole input once into c; 0, or -1 after a message. */
static int read_input(const decode_options *o, decode_capture *c)
{
    const bool is_stdin = strcmp(o->in_path, "-") == 0;
    FILE *in = is_stdin ? stdin : fopen(o->in_path, "rb");
    if (in == NULL) {
        fprintf(stderr, "rollsim decode: %s: %s\n", o->in_path, strerror(errno));
        return -1;
    }
    static uint8_t chunk[1u << 16];
    size_t n;
    while ((n = fread(chunk, 1u, sizeof chunk, in)) > 0u && !c->out_of_memory) {
        decode_feed(c, chunk, n);
    }
    decode_finish(c);
    const bool failed = ferror(in) != 0;
    if (!is_stdin) {
        fclose(in);
    }
    if (failed || c->out_of_memory) {
        fprintf(stderr, "rollsim decode: %s: %s\n", o->in_path,
                failed ? "read error" : "out of memory for the frames");
        return -1;
    }
    return 0;
}

/* OUT.csv -> OUT-K.csv (OUT -> OUT-K without an extension). */
static int part_path(char out[ATOMIC_PATH_MAX], const char *path, size_t k)
{
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(path, '.');
    const size_t stem = dot != NULL && (slash == NULL || dot > slash + 1) ? (size_t)(dot - path)
                                                                          : strlen(path);
    const int len = snprintf(out, ATOMIC_PATH_MAX, "%.*s-%zu%s", (int)stem, path, k, path + stem);
    return len > 0 && len < ATOMIC_PATH_MAX ? 0 : -1;
}

static int write_one(const decode_options *o, const decode_capture *c, const decode_segment *seg)
{
    atomic_file af;
    FILE *out = atomic_open(&af, o->out_path);
    if (out == NULL) {
        fprintf(stderr, "rollsim decode: %s: %s\n", o->out_path, strerror(errno));
        return -1;
    }
    if (decode_write(out, c, seg, o->in_path, 1u, 1u) != 0) {
        atomic_abort(&af);
        fprintf(stderr, "rollsim decode: %s: write failed\n", o->out_path);
        return -1;
    }
    if (atomic_commit(&af) != 0) {
        fprintf(stderr, "rollsim decode: %s: %s\n", o->out_path, strerror(errno));
        return -1;
    }
    return 0;
}

/* The numbered logs, together or none. */
static int write_parts(const decode_options *o, const decode_capture *c, const decode_segment *seg,
                       size_t parts)
{
    /* The set's directory: OUT's ("." without a slash, "/" for /OUT). */
    char dir[ATOMIC_PATH_MAX];
    const char *slash = strrchr(o->out_path, '/');
    const char *base = slash != NULL ? slash + 1 : o->out_path;
    if (slash == NULL) {
        strcpy(dir, ".");
    } else {
        const int len = slash == o->out_path ? 1 : (int)(slash - o->out_path);
        snprintf(dir, sizeof dir, "%.*s", len, o->out_path);
    }
    char first[ATOMIC_PATH_MAX], last[ATOMIC_PATH_MAX];
    if (part_path(first, o->out_path, 1u) != 0 || part_path(last, o->out_path, parts) != 0) {
        fprintf(stderr, "rollsim decode: %s: path too long for the numbered logs\n", o->out_path);
        return -1;
    }
    for (size_t k = 1u; k <= parts; ++k) {
        char p[ATOMIC_PATH_MAX];
        part_path(p, o->out_path, k);
        const char *outputs[] = {p};
        if (atomic_check_distinct("decode", &o->in_path, 1, outputs, 1) != 0) {
            return -1;
        }
    }
    atomic_set set;
    const char *set_dir = atomic_set_begin(&set, dir);
    if (set_dir == NULL) {
        fprintf(stderr, "rollsim decode: %s: %s\n", dir, strerror(errno));
        return -1;
    }
    for (size_t k = 1u; k <= parts; ++k) {
        char name[ATOMIC_PATH_MAX], p[ATOMIC_PATH_MAX + 64];
        part_path(name, base, k);
        snprintf(p, sizeof p, "%s/%s", set_dir, name);
        atomic_file af;
        FILE *out = atomic_open(&af, p);
        if (out == NULL || decode_write(out, c, &seg[k - 1u], o->in_path, k, parts) != 0 ||
            atomic_commit(&af) != 0) {
            fprintf(stderr, "rollsim decode: %s: %s: no log written\n", dir, strerror(errno));
            if (out != NULL) {
                atomic_abort(&af);
            }
            atomic_set_abort(&set);
            return -1;
        }
    }
    if (atomic_set_commit(&set) != 0) {
        fprintf(stderr, "rollsim decode: %s: %s: no log written\n", dir, strerror(errno));
        return -1;
    }
    fprintf(stderr,
            "rollsim decode: %s: the time base breaks %zu times (frames dropped, the decimation "
            "or the period changed, the tick went back): cut into %zu logs, %s .. %s, each "
            "regular\n",
            o->in_path, parts - 1u, parts, first, last);
    return 0;
}

int cmd_decode(int argc, char **argv)
{
    decode_options o = {0};
    const int args = parse_args(argc, argv, &o);
    if (args != 0) {
        return args > 0 ? 0 : 2;
    }
    const char *outputs[] = {o.out_path};
    if (atomic_check_distinct("decode", &o.in_path, 1, outputs, 1) != 0) {
        return 2;
    }
    const bool to_stdout = strcmp(o.out_path, "-") == 0;
    decode_capture c;
    decode_init(&c, o.in_path, o.print_replies ? (to_stdout ? stderr : stdout) : NULL);
    int status = read_input(&o, &c) != 0 ? 1 : 0;
    size_t first = 0u, n = 0u;
    if (status == 0 && c.n == 0u) {
        fprintf(stderr, "rollsim decode: %s: no telemetry frame in %s\n", o.in_path,
                c.st.resyncs > 0u ? "the garbage" : "the input");
        status = 1;
    }
    if (status == 0 && !decode_select(&c, o.from_release, &first, &n)) {
        fprintf(stderr, "rollsim decode: %s: --from-release: no release flagged in the stream\n",
                o.in_path);
        status = 1;
    }
    static decode_segment seg[MAX_PARTS];
    const size_t parts = status == 0 ? decode_split(&c, first, n, seg, MAX_PARTS) : 0u;
    if (parts > MAX_PARTS) {
        fprintf(stderr, "rollsim decode: %s: the time base breaks %zu times: more than the %u "
                        "logs decode cuts a capture into\n", o.in_path, parts - 1u, MAX_PARTS);
        status = 1;
    } else if (parts > 1u && to_stdout) {
        fprintf(stderr, "rollsim decode: %s: the time base breaks %zu times: %zu logs do not go "
                        "to one standard output; give --out a file name\n",
                o.in_path, parts - 1u, parts);
        status = 1;
    }
    if (status == 0) {
        status = (parts == 1u ? write_one(&o, &c, &seg[0]) : write_parts(&o, &c, seg, parts)) != 0;
    }
    if (status == 0) {
        const decode_stats *st = &c.st;
        fprintf(stderr,
                "%s: %zu frames written, %llu replies, %llu dropped, %llu duplicated, "
                "%llu CRC failures, %llu resyncs, %llu unusable\n",
                o.in_path, n, st->replies, st->dropped, st->duplicated, st->crc_failures,
                st->resyncs, st->unusable);
        const bool clean = st->resyncs == 0u && st->dropped == 0u && st->duplicated == 0u &&
                           st->unusable == 0u && parts == 1u;
        status = clean ? 0 : 1;
    }
    decode_free(&c);
    return status;
}
