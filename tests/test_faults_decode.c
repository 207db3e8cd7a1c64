/*
 * rollsim decode on damaged telemetry: streams forged with the board's own
 * encoder (firmware/codec/telemetry.c), then damaged the ways a serial capture
 * is: garbage before, between and inside frames, a flipped bit (CRC), a
 * frame cut short, frames lost (a gap in seq), frames repeated, seq
 * wrapping past 2^32. The decoder must resynchronise, write every good
 * frame once, count each kind of defect right, name byte offsets, and exit
 * 1 (defects, or nothing usable: no file left) as documented. It reads its
 * input once (a pipe and a FIFO work), and every log it writes reads back
 * through riglog_read: a capture whose time base breaks is cut into
 * numbered logs.
 *
 * Runs the rollsim next to this test binary (build/VARIANT/rollsim).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "harness.h"
#include "riglog.h"
#include "telemetry.h"

static char rollsim[1024];
static char dir[64];
static char in_path[128], out_path[128], err_path[128];

/* The stream being forged. */
static uint8_t stream[1u << 22];
static size_t stream_len;

static void put(const void *bytes, size_t n)
{
    if (stream_len + n <= sizeof stream) {
        memcpy(stream + stream_len, bytes, n);
        stream_len += n;
    }
}

static void put_record(uint32_t seq, uint32_t tick)
{
    tlm_record r;
    memset(&r, 0, sizeof r);
    r.servo_mode = 0;
    r.period_us = 1000;
    r.seq = seq;
    r.tick = tick;
    r.enc_position = (int32_t)(tick % 4096u) - 2920;
    r.phi_meas = -1.12f + 1e-3f * (float)(tick % 1000u);
    uint8_t wire[TLM_WIRE_MAX];
    put(wire, tlm_encode_record_I(&r, wire));
}

/* Record seq with one data bit flipped after the CRC was computed. */
static void put_record_bad_crc(uint32_t seq)
{
    const size_t at = stream_len;
    put_record(seq, seq);
    const size_t wire_len = stream_len - at;
    uint8_t payload[TLM_PAYLOAD_MAX];
    const long n = cobs_decode_I(stream + at + 1u, wire_len - 2u, payload, sizeof payload);
    stream_len = at;
    if (n != (long)TLM_TELEMETRY_PAYLOAD) {
        return;
    }
    payload[18] ^= 0x10u; /* a bit of phi_meas */
    uint8_t wire[TLM_WIRE_MAX];
    const uint8_t zero = 0;
    put(&zero, 1);
    put(wire, cobs_encode_I(payload, (size_t)n, wire));
    put(&zero, 1);
}

static void put_reply(const char *text)
{
    uint8_t wire[TLM_WIRE_MAX];
    put(wire, tlm_encode_reply(7, text, strlen(text), wire));
}

static int write_stream(void)
{
    FILE *f = fopen(in_path, "wb");
    if (f == NULL) {
        return -1;
    }
    const size_t n = fwrite(stream, 1, stream_len, f);
    return fclose(f) == 0 && n == stream_len ? 0 : -1;
}

static void remove_parts(void);

/*
 * rollsim decode IN --out OUT, stderr to a file; the exit status (-1 when
 * it did not exit within 20 s: a decoder waiting for a second read of a
 * FIFO). stdin_fd >= 0 becomes its standard input.
 */
static int run_decode_from(const char *in, const char *out, int stdin_fd)
{
    unlink(out_path);
    remove_parts();
    fflush(NULL);
    const pid_t pid = fork();
    if (pid == 0) {
        alarm(20);
        const int fd = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0 || dup2(fd, 2) < 0) {
            _exit(127);
        }
        const int null_fd = open("/dev/null", O_WRONLY);
        if (null_fd >= 0) {
            dup2(null_fd, 1);
        }
        if (stdin_fd >= 0) {
            dup2(stdin_fd, 0);
            close(stdin_fd);
        }
        execl(rollsim, rollsim, "decode", in, "--out", out, (char *)NULL);
        _exit(127);
    }
    return pid;
}

static int wait_decode(int pid)
{
    int status;
    if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) {
        return -1;
    }
    return WEXITSTATUS(status);
}

static int run_decode(void)
{
    return wait_decode(run_decode_from(in_path, out_path, -1));
}

/* OUT-K.csv beside OUT */
static void part_name(char *p, size_t cap, size_t k)
{
    snprintf(p, cap, "%.*s-%zu.csv", (int)(strlen(out_path) - 4u), out_path, k);
}

static void remove_parts(void)
{
    for (size_t k = 1; k < 64; ++k) {
        char p[160];
        part_name(p, sizeof p, k);
        unlink(p);
    }
}

static char stderr_text[1u << 16];

static const char *decode_stderr(void)
{
    FILE *f = fopen(err_path, "r");
    stderr_text[0] = '\0';
    if (f != NULL) {
        const size_t n = fread(stderr_text, 1, sizeof stderr_text - 1u, f);
        stderr_text[n] = '\0';
        fclose(f);
    }
    return stderr_text;
}

static bool says(const char *fragment)
{
    const bool ok = strstr(decode_stderr(), fragment) != NULL;
    if (!ok) {
        fprintf(stderr, "  stderr lacks '%s':\n%s\n", fragment, stderr_text);
    }
    return ok;
}

/* The summary line's counts: "N frames written, R replies, D dropped,
 * U duplicated, C CRC failures, S resyncs". */
typedef struct {
    long written, replies, dropped, duplicated, crc, resyncs;
} summary;

static bool read_summary(summary *s)
{
    const char *p = strstr(decode_stderr(), " frames written, ");
    if (p == NULL) {
        fprintf(stderr, "  no summary line:\n%s\n", stderr_text);
        return false;
    }
    while (p > stderr_text && p[-1] != ' ') {
        --p;
    }
    return sscanf(p, "%ld frames written, %ld replies, %ld dropped, %ld duplicated, %ld CRC "
                     "failures, %ld resyncs",
                  &s->written, &s->replies, &s->dropped, &s->duplicated, &s->crc,
                  &s->resyncs) == 6;
}

/* Each log written is one rig_read accepts: the one output, or the
 * numbered parts; how many (0: none, or one the reader refuses). */
static size_t logs_written(void)
{
    char err[RIGLOG_ERR_LEN];
    riglog log;
    if (access(out_path, F_OK) == 0) {
        const int ok = riglog_read(out_path, &log, err) == 0;
        if (!ok) {
            fprintf(stderr, "  %s\n", err);
        }
        riglog_free(&log);
        return ok ? 1u : 0u;
    }
    size_t k = 1;
    for (;; ++k) {
        char p[160];
        part_name(p, sizeof p, k);
        if (access(p, F_OK) != 0) {
            return k - 1u;
        }
        if (riglog_read(p, &log, err) != 0) {
            fprintf(stderr, "  %s\n", err);
            return 0;
        }
        riglog_free(&log);
    }
}

/* The seq column (5th) of one CSV, appended to seqs. */
static size_t csv_seqs_of(const char *path, uint32_t *seqs, size_t n, size_t cap)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return n;
    }
    char line[1024];
    while (fgets(line, sizeof line, f) != NULL) {
        if (line[0] == '#' || line[0] == 't') {
            continue;
        }
        char *field = line;
        for (int i = 0; i < 4 && field != NULL; ++i) {
            field = strchr(field, ',');
            field = field != NULL ? field + 1 : NULL;
        }
        if (field != NULL && n < cap) {
            seqs[n++] = (uint32_t)strtoul(field, NULL, 10);
        }
    }
    fclose(f);
    return n;
}

/* The seq column of everything written, parts in order. */
static size_t csv_seqs(uint32_t *seqs, size_t cap)
{
    size_t n = csv_seqs_of(out_path, seqs, 0, cap);
    for (size_t k = 1; k < 64; ++k) {
        char p[160];
        part_name(p, sizeof p, k);
        n = csv_seqs_of(p, seqs, n, cap);
    }
    return n;
}

static void reset_stream(void)
{
    stream_len = 0;
}

static void test_clean_stream(void)
{
    reset_stream();
    for (uint32_t i = 0; i < 500; ++i) {
        put_record(i, i);
    }
    put_reply("ok status mode=off");
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(run_decode(), 0);
    summary s;
    if (CHECK(read_summary(&s))) {
        CHECK_EQ_INT(s.written, 500);
        CHECK_EQ_INT(s.replies, 1);
        CHECK_EQ_INT(s.dropped + s.duplicated + s.crc + s.resyncs, 0);
    }
    riglog log;
    char err[RIGLOG_ERR_LEN];
    if (CHECK(riglog_read(out_path, &log, err) == 0)) {
        CHECK_EQ_INT(log.n, 500);
        CHECK_NEAR(log.sample_hz, 1000.0, 1e-9);
        riglog_free(&log);
    } else {
        fprintf(stderr, "  %s\n", err);
    }
}

/* Garbage first, between frames, a CRC failure, a cut frame: every good
 * frame is written once, each bad one counted at its byte offset. */
static void test_resync_after_garbage(void)
{
    reset_stream();
    /* A COBS code promising 254 bytes that never come: not a frame. */
    put("\xffgarbage before the first delimiter", 35);
    put_record(0, 0);
    put_record(1, 1);
    const size_t garbage_at = stream_len;
    put("\x00\x05\x01\x02\x03\x04\x05\x06\x07", 9); /* a zero, then bytes that are no frame */
    put_record(2, 2);
    const size_t crc_at = stream_len;
    put_record_bad_crc(3);
    const size_t cut_at = stream_len;
    put_record(4, 4);
    stream_len = cut_at + 3u; /* frame 4 cut to its type byte: the next 0x00 ends it */
    for (uint32_t i = 5; i < 10; ++i) {
        put_record(i, i);
    }
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(run_decode(), 1);
    summary s;
    if (CHECK(read_summary(&s))) {
        CHECK_EQ_INT(s.written, 8);      /* 0 1 2 5 6 7 8 9 */
        CHECK_EQ_INT(s.crc, 1);
        CHECK_EQ_INT(s.dropped, 2);      /* seq 3 and 4 never arrived whole */
        CHECK_EQ_INT(s.duplicated, 0);
        CHECK_EQ_INT(s.resyncs, 4);      /* leading garbage, garbage, CRC, cut */
    }
    char where[64];
    snprintf(where, sizeof where, "byte 0: garbage");
    CHECK(says(where));
    snprintf(where, sizeof where, "byte %zu: garbage", garbage_at + 1u);
    CHECK(says(where));
    snprintf(where, sizeof where, "byte %zu: CRC failure", crc_at + 1u);
    CHECK(says(where));
    snprintf(where, sizeof where, "byte %zu: ", cut_at + 1u);
    CHECK(says(where));
    /* frames 3 and 4 lost: the time base breaks once, two logs */
    CHECK_EQ_INT(logs_written(), 2);
    CHECK(says("cut into 2 logs"));
    uint32_t seqs[16];
    const size_t n = csv_seqs(seqs, 16);
    CHECK_EQ_INT(n, 8);
    const uint32_t want[] = {0, 1, 2, 5, 6, 7, 8, 9};
    for (size_t i = 0; i < n && i < 8; ++i) {
        CHECK_EQ_INT(seqs[i], want[i]);
    }
}

/* Lost frames: the gaps are added up; repeated frames: counted, not
 * written. */
static void test_dropped_and_duplicated_counted(void)
{
    reset_stream();
    const uint32_t seq[] = {100, 101, 102, 105, 106, 106, 106, 107, 103, 110, 111, 111, 112};
    for (size_t i = 0; i < sizeof seq / sizeof seq[0]; ++i) {
        put_record(seq[i], seq[i]);
    }
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(run_decode(), 1);
    summary s;
    if (CHECK(read_summary(&s))) {
        CHECK_EQ_INT(s.dropped, 2 + 2);     /* 103 104, then 108 109 */
        CHECK_EQ_INT(s.duplicated, 2 + 1 + 1); /* 106 twice, 103 late, 111 */
        CHECK_EQ_INT(s.written, 9);
        CHECK_EQ_INT(s.resyncs + s.crc, 0);
    }
    CHECK(says("frames missing before this one"));
    CHECK(says("frame repeated"));
    CHECK_EQ_INT(logs_written(), 3); /* a break after 102 and after 107 */
    uint32_t out[32];
    const size_t n = csv_seqs(out, 32);
    CHECK_EQ_INT(n, 9);
    for (size_t i = 1; i < n; ++i) {
        CHECK(out[i] > out[i - 1]);
    }
}

/* seq counts frames since boot in 32 bits: across the wrap nothing is lost
 * or repeated. */
static void test_seq_wraps(void)
{
    reset_stream();
    const uint32_t seq[] = {0xFFFFFFFDu, 0xFFFFFFFEu, 0xFFFFFFFFu, 0u, 1u, 2u};
    for (size_t i = 0; i < 6; ++i) {
        put_record(seq[i], 1000u + (uint32_t)i);
    }
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(run_decode(), 0);
    summary s;
    if (CHECK(read_summary(&s))) {
        CHECK_EQ_INT(s.written, 6);
        CHECK_EQ_INT(s.dropped + s.duplicated, 0);
    }
}

/* Nothing usable: exit 1, a reason, and no output file. */
static void test_nothing_usable(void)
{
    reset_stream();
    for (int i = 0; i < 1000; ++i) {
        const uint8_t b = (uint8_t)(i * 37 + 11);
        put(&b, 1);
    }
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(run_decode(), 1);
    CHECK(says("no telemetry frame"));
    CHECK(access(out_path, F_OK) != 0);

    reset_stream();
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(run_decode(), 1);
    CHECK(says("no telemetry frame"));
    CHECK(access(out_path, F_OK) != 0);

    reset_stream();
    put_reply("ok status");
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(run_decode(), 1);
    CHECK(access(out_path, F_OK) != 0);

    unlink(in_path);
    CHECK_EQ_INT(run_decode(), 1);
    CHECK(says(in_path));
    CHECK(access(out_path, F_OK) != 0);
}

/* A long capture that is nothing but garbage with no delimiter at all:
 * bounded memory (one frame buffer), still exit 1. */
static void test_long_garbage_without_delimiter(void)
{
    reset_stream();
    memset(stream, 0xA5, sizeof stream);
    stream_len = sizeof stream;
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(run_decode(), 1);
    CHECK(access(out_path, F_OK) != 0);
}


static void put_clean(uint32_t n)
{
    reset_stream();
    for (uint32_t i = 0; i < n; ++i) {
        put_record(i, i);
    }
}

/* A pipe on standard input: read once, every frame written (on main the
 * second pass found the pipe empty: a header counting 300 frames, 0 rows). */
static void test_pipe_read_once(void)
{
    put_clean(300);
    int fds[2];
    if (!CHECK(pipe(fds) == 0)) {
        return;
    }
    fcntl(fds[1], F_SETFD, FD_CLOEXEC); /* the decoder must see the end of the pipe */
    const int pid = run_decode_from("/dev/stdin", out_path, fds[0]);
    close(fds[0]);
    CHECK(write(fds[1], stream, stream_len) == (ssize_t)stream_len);
    close(fds[1]);
    CHECK_EQ_INT(wait_decode(pid), 0);
    uint32_t seqs[512];
    CHECK_EQ_INT(csv_seqs(seqs, 512), 300);
    CHECK_EQ_INT(logs_written(), 1);
}

/* A FIFO (on main the second open waited for a writer that never came). */
static void test_fifo_read_once(void)
{
    put_clean(300);
    char fifo[128];
    snprintf(fifo, sizeof fifo, "%s/capture.fifo", dir);
    if (!CHECK(mkfifo(fifo, 0644) == 0)) {
        return;
    }
    const int pid = run_decode_from(fifo, out_path, -1);
    const int fd = open(fifo, O_WRONLY);
    CHECK(fd >= 0 && write(fd, stream, stream_len) == (ssize_t)stream_len);
    if (fd >= 0) {
        close(fd);
    }
    CHECK_EQ_INT(wait_decode(pid), 0);
    uint32_t seqs[512];
    CHECK_EQ_INT(csv_seqs(seqs, 512), 300);
    unlink(fifo);
}

static void put_timed(uint32_t seq, uint32_t tick, uint16_t period_us)
{
    tlm_record r;
    memset(&r, 0, sizeof r);
    r.period_us = period_us;
    r.seq = seq;
    r.tick = tick;
    r.enc_position = (int32_t)(seq % 100u);
    uint8_t wire[TLM_WIRE_MAX];
    put(wire, tlm_encode_record_I(&r, wire));
}

/* The decimation changes, the tick goes back, the period changes: each
 * break starts a new log and every log reads back (on main one CSV that
 * the reader refused: "irregular time"). */
static void test_time_base_breaks(void)
{
    reset_stream();
    uint32_t seq = 0;
    for (uint32_t i = 0; i < 50; ++i) {
        put_timed(seq++, 1000u + i, 1000);          /* every tick */
    }
    for (uint32_t i = 0; i < 50; ++i) {
        put_timed(seq++, 1100u + 4u * i, 1000);     /* decimate 4 */
    }
    for (uint32_t i = 0; i < 50; ++i) {
        put_timed(seq++, 10u + 4u * i, 1000);       /* the tick went back (a reset) */
    }
    for (uint32_t i = 0; i < 50; ++i) {
        put_timed(seq++, 500u + 4u * i, 500);       /* another control period */
    }
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(run_decode(), 1);
    CHECK_EQ_INT(logs_written(), 4);
    CHECK(says("breaks 3 times"));
    uint32_t seqs[256];
    CHECK_EQ_INT(csv_seqs(seqs, 256), 200);
    char p[160];
    part_name(p, sizeof p, 2);
    riglog log;
    char err[RIGLOG_ERR_LEN];
    if (CHECK(riglog_read(p, &log, err) == 0)) {
        CHECK_NEAR(log.sample_hz, 250.0, 1e-9);
        CHECK_NEAR(log.t_s[49], 49 * 4e-3, 1e-12);
        riglog_free(&log);
    }
}

/* The 32-bit tick wrapping is no break: one log, time running on. */
static void test_tick_wrap_is_regular(void)
{
    reset_stream();
    for (uint32_t i = 0; i < 40; ++i) {
        put_timed(i, 0xFFFFFFF0u + 2u * i, 1000);
    }
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(run_decode(), 0);
    riglog log;
    char err[RIGLOG_ERR_LEN];
    if (CHECK(riglog_read(out_path, &log, err) == 0)) {
        CHECK_EQ_INT(log.n, 40);
        CHECK_NEAR(log.t_s[39], 39 * 2e-3, 1e-12);
        riglog_free(&log);
    } else {
        fprintf(stderr, "  %s\n", err);
    }
}

/* decode X --out X: refused before anything is read, X intact (on main
 * the capture was replaced by its CSV, exit 0). */
static void test_output_is_input(void)
{
    put_clean(20);
    CHECK(write_stream() == 0);
    CHECK_EQ_INT(wait_decode(run_decode_from(in_path, in_path, -1)), 2);
    CHECK(says("same file"));
    struct stat st;
    CHECK(stat(in_path, &st) == 0 && (size_t)st.st_size == stream_len);
}

int main(int argc, char **argv)
{
    (void)argc;
    char self[1024];
    snprintf(self, sizeof self, "%s", argv[0]);
    /* build/VARIANT/tests/test_faults_decode -> build/VARIANT/rollsim */
    char *tests_dir = dirname(self);
    snprintf(rollsim, sizeof rollsim, "%s/../rollsim", tests_dir);
    if (access(rollsim, X_OK) != 0) {
        fprintf(stderr, "%s: not found (build rollsim first)\n", rollsim);
        return 1;
    }
    snprintf(dir, sizeof dir, "/tmp/faults_decode.XXXXXX");
    if (mkdtemp(dir) == NULL) {
        perror("mkdtemp");
        return 1;
    }
    snprintf(in_path, sizeof in_path, "%s/capture.bin", dir);
    snprintf(out_path, sizeof out_path, "%s/decoded.csv", dir);
    snprintf(err_path, sizeof err_path, "%s/stderr.txt", dir);
    RUN_TEST(test_clean_stream);
    RUN_TEST(test_resync_after_garbage);
    RUN_TEST(test_dropped_and_duplicated_counted);
    RUN_TEST(test_seq_wraps);
    RUN_TEST(test_nothing_usable);
    RUN_TEST(test_long_garbage_without_delimiter);
    RUN_TEST(test_pipe_read_once);
    RUN_TEST(test_fifo_read_once);
    RUN_TEST(test_time_base_breaks);
    RUN_TEST(test_tick_wrap_is_regular);
    RUN_TEST(test_output_is_input);
    unlink(in_path);
    unlink(out_path);
    remove_parts();
    unlink(err_path);
    rmdir(dir);
    return harness_finish("test_faults_decode");
}
