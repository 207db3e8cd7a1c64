/*
 * rollsim console: a terminal for the board over its serial line. Lines
 * typed (or read from a script) go to the board; its replies, which come
 * back inside the telemetry stream (docs/protocol.md), are shown as they
 * arrive; every byte the board sends can be captured into a file for
 * `rollsim decode`. `load PARAMS_FILE` puts a parameter file onto the board
 * and checks what the board says it holds.
 *
 * One thread, one poll() loop over the device and the input; a command
 * waits for its reply (replies come in order) before the next is sent, so
 * a script's line numbers name the command that failed.
 */
#define _DEFAULT_SOURCE /* cfmakeraw, B921600 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"
#include "commands.h"
#include "console_reply.h"
#include "numtext.h"
#include "param_keys.h"
#include "paramfile.h"
#include "telemetry.h"

#define INPUT_LINE_MAX 512u
#define PROGRESS_PERIOD_S 0.5

typedef struct {
    const char *device;
    const char *script;
    const char *capture;
    double timeout_s;
} console_options;

typedef struct {
    int fd;
    tlm_stream stream;
    atomic_file af;
    FILE *capture;
    bool capture_failed;
    bool capture_started;  /* a frame delimiter has been seen */
    long long captured;       /* bytes in the capture */
    long long captured_whole; /* of which up to the last delimiter */
    unsigned long long frames;
    unsigned long long dropped;
    unsigned long long crc_failures;
    bool device_gone; /* the device closed or failed: nothing more to read */
    bool synced;      /* a frame delimiter has been seen: frames start there */
    bool heard;       /* a valid frame has come: the board's UART is up */
    bool have_seq;
    uint32_t last_seq;
    bool have_reply;
    char reply_text[TLM_REPLY_TEXT_MAX + 1];
    size_t reply_len;
    double next_progress;
    bool progress_on_tty;
    bool progress_shown;
    /* input */
    int in_fd;
    const char *in_name;
    char in_buf[INPUT_LINE_MAX];
    size_t in_len;
    char line[INPUT_LINE_MAX + 1];
    bool in_eof;
    long line_no;
} console;

static volatile sig_atomic_t interrupted;

static void on_interrupt(int sig)
{
    (void)sig;
    interrupted = 1;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rollsim console DEVICE [--script FILE] [--capture OUT.bin] [--timeout S]\n"
            "\n"
            "  DEVICE          the board's serial line (/dev/ttyUSB0, a QEMU -serial pty),\n"
            "                  set to raw 921600 8N1\n"
            "  --script FILE   commands from FILE, one per line ('#' comments), instead\n"
            "                  of the terminal\n"
            "  --capture FILE  every byte the board sends (telemetry and replies) into\n"
            "                  FILE, for rollsim decode: whole frames only, written\n"
            "                  atomically when the console ends (Ctrl-C included),\n"
            "                  with a progress line\n"
            "  --timeout S     wait at most S s for each reply (default 2), and for a\n"
            "                  board just reset to be heard from before the first line\n"
            "\n"
            "Lines go to the board (docs/protocol.md) and its replies are printed;\n"
            "the console's own commands:\n"
            "  load PARAMS_FILE  the file's set as param lines, each read back from the\n"
            "                    board's reply and compared bit for bit, then commit\n"
            "  wait S            send nothing for S s (the capture goes on); a device\n"
            "                    that goes away meanwhile ends the console\n"
            "  quit              end (as does the end of the input, or Ctrl-C)\n"
            "\n"
            "Exit status: 0 every command answered ok (every load read back equal);\n"
            "1 a command refused or unanswered, a read-back that differs, a device or\n"
            "script that cannot be opened, or a capture that could not be written;\n"
            "2 bad usage.\n");
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int parse_args(int argc, char **argv, console_options *o)
{
    *o = (console_options){.timeout_s = 2.0};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 1;
        }
        if ((strcmp(a, "--script") == 0 || strcmp(a, "--capture") == 0 ||
             strcmp(a, "--timeout") == 0) &&
            i + 1 >= argc) {
            fprintf(stderr, "rollsim console: %s needs a value\n", a);
            return -1;
        }
        if (strcmp(a, "--script") == 0) {
            o->script = argv[++i];
        } else if (strcmp(a, "--capture") == 0) {
            o->capture = argv[++i];
        } else if (strcmp(a, "--timeout") == 0) {
            ++i;
            if (parse_number_str(argv[i], &o->timeout_s) != NUMPARSE_OK ||
                !(o->timeout_s > 0.0 && o->timeout_s <= 3600.0)) {
                fprintf(stderr, "rollsim console: --timeout: '%s' is not 0 < S <= 3600\n",
                        argv[i]);
                return -1;
            }
        } else if (a[0] != '-' && o->device == NULL) {
            o->device = a;
        } else {
            fprintf(stderr, "rollsim console: unexpected argument '%s'\n", a);
            return -1;
        }
    }
    if (o->device == NULL) {
        fprintf(stderr, "rollsim console: no DEVICE given\n");
        return -1;
    }
    return 0;
}

/* Raw 921600 8N1, no flow control, reads that do not block. */
static int open_device(const char *path)
{
    const int fd = open(path, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) {
        fprintf(stderr, "rollsim console: %s: cannot open: %s\n", path, strerror(errno));
        return -1;
    }
    struct termios tio;
    if (tcgetattr(fd, &tio) != 0) {
        fprintf(stderr, "rollsim console: %s: not a serial device (%s)\n", path, strerror(errno));
        close(fd);
        return -1;
    }
    cfmakeraw(&tio);
    tio.c_cflag &= ~(tcflag_t)(CSTOPB | PARENB | CRTSCTS);
    tio.c_cflag |= CLOCAL | CREAD | CS8;
    tio.c_cc[VMIN] = 1;
    tio.c_cc[VTIME] = 0;
    if (cfsetispeed(&tio, B921600) != 0 || cfsetospeed(&tio, B921600) != 0 ||
        tcsetattr(fd, TCSANOW, &tio) != 0) {
        fprintf(stderr, "rollsim console: %s: cannot set 921600 8N1: %s\n", path,
                strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

static void progress(console *c, bool final)
{
    if (c->capture == NULL) {
        return;
    }
    const double t = now_s();
    if (!final && (!c->progress_on_tty || t < c->next_progress)) {
        return;
    }
    c->next_progress = t + PROGRESS_PERIOD_S;
    fprintf(stderr, "%scapture: %llu frames, %llu dropped, %llu CRC failures%s",
            c->progress_on_tty ? "\r" : "", c->frames, c->dropped, c->crc_failures,
            final || !c->progress_on_tty ? "\n" : "");
    c->progress_shown = !final && c->progress_on_tty;
}

/* A reply line on stdout, on a line of its own below the progress line. */
static void show_reply(console *c, const char *text, size_t len)
{
    if (c->progress_shown) {
        fputc('\n', stderr);
        c->progress_shown = false;
    }
    printf("< %.*s\n", (int)len, text);
    fflush(stdout);
}

static void take_frame(console *c, tlm_frame_kind kind, const tlm_record *rec,
                       const tlm_reply *reply)
{
    c->heard = c->heard || kind == TLM_FRAME_RECORD || kind == TLM_FRAME_REPLY;
    if (kind == TLM_FRAME_RECORD) {
        c->frames++;
        if (c->have_seq && rec->seq > c->last_seq + 1u) {
            c->dropped += rec->seq - c->last_seq - 1u;
        }
        c->have_seq = true;
        c->last_seq = rec->seq;
    } else if (kind == TLM_FRAME_REPLY) {
        const size_t mark = sizeof TLM_REPLY_CONTINUED - 1u;
        show_reply(c, reply->text, reply->len);
        /* the rest of a long reply: shown, but not the answer to the next line */
        if (reply->len >= mark && memcmp(reply->text, TLM_REPLY_CONTINUED, mark) == 0) {
            return;
        }
        memcpy(c->reply_text, reply->text, reply->len);
        c->reply_text[reply->len] = '\0';
        c->reply_len = reply->len;
        c->have_reply = true;
    } else if (kind == TLM_FRAME_BAD_CRC) {
        c->crc_failures++;
    }
}

/* The capture holds whole frames: it starts at the first delimiter seen
 * (the console may open the line in the middle of a frame) and, at the
 * end, is cut after the last one (finish_capture). */
static void capture_bytes(console *c, const uint8_t *buf, size_t n)
{
    if (c->capture == NULL || c->capture_failed) {
        return;
    }
    size_t from = 0u;
    if (!c->capture_started) {
        const uint8_t *zero = memchr(buf, 0, n);
        if (zero == NULL) {
            return;
        }
        from = (size_t)(zero - buf);
        c->capture_started = true;
    }
    if (fwrite(buf + from, 1u, n - from, c->capture) != n - from) {
        c->capture_failed = true;
        return;
    }
    c->captured += n - from;
    for (size_t i = n; i > from; --i) {
        if (buf[i - 1u] == 0u) {
            c->captured_whole = c->captured - (n - i);
            break;
        }
    }
}

/* Everything the device has now. Returns -1 when it went away. */
static int receive(console *c)
{
    uint8_t buf[4096];
    for (;;) {
        const ssize_t n = read(c->fd, buf, sizeof buf);
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
            return 0;
        }
        if (n <= 0) {
            fprintf(stderr, "rollsim console: %s: %s\n", "device",
                    n == 0 ? "closed" : strerror(errno));
            c->device_gone = true;
            return -1;
        }
        capture_bytes(c, buf, (size_t)n);
        for (ssize_t i = 0; i < n; ++i) {
            /* the line opened mid-frame: its tail is no CRC failure */
            if (!c->synced) {
                c->synced = buf[i] == 0u;
                continue;
            }
            tlm_frame_kind kind;
            tlm_record rec;
            tlm_reply reply;
            uint64_t start;
            if (tlm_stream_push(&c->stream, buf[i], &kind, &rec, &reply, &start)) {
                take_frame(c, kind, &rec, &reply);
            }
        }
    }
}

/*
 * Receive until deadline, or until a reply arrived (want_reply), or until
 * the input has a byte (watch_input). Returns 1 when the awaited event
 * came, 0 at the deadline, -1 when the device went away or Ctrl-C.
 */
static int pump(console *c, double deadline, bool want_reply, bool watch_input)
{
    for (;;) {
        if (interrupted) {
            return -1;
        }
        if (want_reply && c->have_reply) {
            return 1;
        }
        const double left = deadline - now_s();
        if (left <= 0.0) {
            return 0;
        }
        struct pollfd p[2] = {{.fd = c->fd, .events = POLLIN}, {.fd = c->in_fd, .events = POLLIN}};
        const double wait_s = left < PROGRESS_PERIOD_S ? left : PROGRESS_PERIOD_S;
        const int r = poll(p, watch_input ? 2u : 1u, (int)(wait_s * 1000.0) + 1);
        if (r < 0 && errno != EINTR) {
            fprintf(stderr, "rollsim console: poll: %s\n", strerror(errno));
            return -1;
        }
        if (r > 0 && (p[0].revents & (POLLIN | POLLHUP | POLLERR)) != 0 && receive(c) != 0) {
            return -1;
        }
        progress(c, false);
        if (watch_input && r > 0 && (p[1].revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
            return 1;
        }
    }
}

static int send_line(console *c, const char *line)
{
    char out[INPUT_LINE_MAX + 2];
    const int n = snprintf(out, sizeof out, "%s\n", line);
    size_t done = 0u;
    while (done < (size_t)n) {
        const ssize_t w = write(c->fd, out + done, (size_t)n - done);
        if (w > 0) {
            done += (size_t)w;
        } else if (w < 0 && (errno == EAGAIN || errno == EINTR)) {
            if (pump(c, now_s() + 0.01, false, false) < 0) {
                return -1;
            }
        } else {
            fprintf(stderr, "rollsim console: %s: write: %s\n", "device", strerror(errno));
            return -1;
        }
    }
    return 0;
}

/* Where a message about the current input line points: "SCRIPT:LINE: ". */
static void where(const console *c)
{
    fprintf(stderr, "rollsim console: %s:%ld: ", c->in_name, c->line_no);
}

/* Send line, wait for its reply into *r. Returns 0 for an ok reply, 1
 * for a refusal or an unreadable reply, -1 for no reply (or Ctrl-C). */
static int exchange(console *c, const char *line, double timeout_s, console_reply *r)
{
    c->have_reply = false;
    if (send_line(c, line) != 0) {
        return -1;
    }
    const int got = pump(c, now_s() + timeout_s, true, false);
    if (got <= 0) {
        if (!interrupted) {
            where(c);
            fprintf(stderr, "no reply to '%s' within %g s\n", line, timeout_s);
        }
        return -1;
    }
    c->have_reply = false;
    if (console_reply_parse(c->reply_text, c->reply_len, r) != 0) {
        where(c);
        fprintf(stderr, "'%s': reply not understood: %s\n", line, c->reply_text);
        return 1;
    }
    if (!r->ok) {
        where(c);
        fprintf(stderr, "the board refused '%s'\n", line);
        return 1;
    }
    return 0;
}

static uint32_t float_bits(float f)
{
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    return b;
}

/* One param line of the load: key, the text sent, the binary32 the board
 * must echo. */
typedef struct {
    char key[CONSOLE_REPLY_WORD_MAX + 1];
    char value[32];
    uint32_t expect;
} load_item;

#define LOAD_MAX (4u + MODEL_MAX_COEFFS + PARAM_SCALAR_KEY_COUNT + 4u)

static void item_real(load_item *it, const char *key, float v)
{
    snprintf(it->key, sizeof it->key, "%s", key);
    snprintf(it->value, sizeof it->value, "0x%08x", (unsigned)float_bits(v));
    it->expect = float_bits(v);
}

/* Every field of *p as param lines (model/param_keys.h), in an order the
 * board accepts: an envelope bound marks the envelope, so has_envelope 0
 * comes after them. */
static size_t load_items(const model_params *p, load_item *items)
{
    size_t n = 0u;
    load_item *it = &items[n++];
    snprintf(it->key, sizeof it->key, "structure");
    snprintf(it->value, sizeof it->value, "%d", p->form == MODEL_CL_STATIC ? 1 : 0);
    it->expect = float_bits(p->form == MODEL_CL_STATIC ? 1.0f : 0.0f);
    it = &items[n++];
    snprintf(it->key, sizeof it->key, "order");
    snprintf(it->value, sizeof it->value, "%u", (unsigned)p->order);
    it->expect = float_bits((float)p->order);
    /* T is a double on the board too, sent in its shortest exact decimal
     * (which the board's parser rounds correctly); the echo is its binary32. */
    it = &items[n++];
    snprintf(it->key, sizeof it->key, "T_s");
    for (int digits = 1; digits <= 17; ++digits) {
        snprintf(it->value, sizeof it->value, "%.*g", digits, p->T_s);
        if (strtod(it->value, NULL) == p->T_s) {
            break;
        }
    }
    it->expect = float_bits((float)p->T_s);
    for (size_t i = 0u; i < MODEL_MAX_COEFFS; ++i) {
        char key[8];
        snprintf(key, sizeof key, "e%u", (unsigned)i);
        item_real(&items[n++], key, (float)p->e[i]);
    }
    for (size_t i = 0u; i < PARAM_SCALAR_KEY_COUNT; ++i) {
        real_t v;
        memcpy(&v, (const unsigned char *)p + param_scalar_keys[i].offset, sizeof v);
        item_real(&items[n++], param_scalar_keys[i].name, (float)v);
    }
    if (p->has_envelope) {
        item_real(&items[n++], "envelope_xvbr_min", (float)p->envelope_r.min);
        item_real(&items[n++], "envelope_xvbr_max", (float)p->envelope_r.max);
        item_real(&items[n++], "envelope_xvbl_min", (float)p->envelope_l.min);
        item_real(&items[n++], "envelope_xvbl_max", (float)p->envelope_l.max);
    } else {
        it = &items[n++];
        snprintf(it->key, sizeof it->key, "has_envelope");
        snprintf(it->value, sizeof it->value, "0");
        it->expect = float_bits(0.0f);
    }
    return n;
}

/* load PARAMS_FILE. Returns 0, 1 (refused, differs, bad file), -1 (lost). */
static int load(console *c, const char *path, double timeout_s)
{
    model_params p;
    char err[PARAMFILE_ERR_LEN];
    if (paramfile_read(path, &p, err) != 0) {
        where(c);
        fprintf(stderr, "load: %s\n", err);
        return 1;
    }
    load_item items[LOAD_MAX];
    const size_t n = load_items(&p, items);
    for (size_t i = 0u; i < n; ++i) {
        char line[sizeof items[i].key + sizeof items[i].value + 8u];
        snprintf(line, sizeof line, "param %.31s %.31s", items[i].key, items[i].value);
        console_reply r;
        const int rc = exchange(c, line, timeout_s, &r);
        if (rc != 0) {
            return rc;
        }
        if (!r.has_param || strcmp(r.key, items[i].key) != 0 || r.bits != items[i].expect) {
            where(c);
            fprintf(stderr, "load: %s: %s: the board read back '%s', the file has 0x%08x\n",
                    path, items[i].key, c->reply_text, (unsigned)items[i].expect);
            return 1;
        }
    }
    console_reply r;
    const int rc = exchange(c, "commit", timeout_s, &r);
    if (rc == 0) {
        printf("load: %s: %u values read back equal, committed\n", path, (unsigned)n);
        fflush(stdout);
    }
    return rc;
}

/* The next input line into c->line (without '\n'), while the device keeps
 * being read. Returns 1 with a line, 0 at the end of the input, -1 on
 * Ctrl-C or a lost device, 2 for a line too long. */
static int next_line(console *c)
{
    for (;;) {
        const char *nl = memchr(c->in_buf, '\n', c->in_len);
        if (nl != NULL || (c->in_eof && c->in_len > 0u)) {
            const size_t len = nl != NULL ? (size_t)(nl - c->in_buf) : c->in_len;
            const size_t used = nl != NULL ? len + 1u : len;
            c->line_no++;
            memcpy(c->line, c->in_buf, len);
            c->line[len] = '\0';
            if (len > 0u && c->line[len - 1u] == '\r') {
                c->line[len - 1u] = '\0';
            }
            memmove(c->in_buf, c->in_buf + used, c->in_len - used);
            c->in_len -= used;
            return 1;
        }
        if (c->in_eof) {
            return 0;
        }
        if (c->in_len == INPUT_LINE_MAX) {
            c->line_no++;
            return 2;
        }
        const int w = pump(c, now_s() + 3600.0, false, true);
        if (w < 0) {
            return -1;
        }
        if (w == 0) {
            continue;
        }
        const ssize_t n = read(c->in_fd, c->in_buf + c->in_len, INPUT_LINE_MAX - c->in_len);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            c->in_eof = true;
        } else {
            c->in_len += (size_t)n;
        }
    }
}

/* One input line. Returns 0 done, 1 failed (go on), -1 stop now, 3 quit. */
static int run_line(console *c, const char *line, double timeout_s)
{
    while (*line == ' ' || *line == '\t') {
        ++line;
    }
    if (*line == '\0' || *line == '#') {
        return 0;
    }
    if (strcmp(line, "quit") == 0) {
        return 3;
    }
    if (strncmp(line, "load ", 5u) == 0) {
        return load(c, line + 5, timeout_s);
    }
    if (strncmp(line, "wait ", 5u) == 0) {
        double s;
        if (parse_number_str(line + 5, &s) != NUMPARSE_OK || !(s >= 0.0 && s <= 86400.0)) {
            where(c);
            fprintf(stderr, "wait: '%s' is not a time of 0..86400 s\n", line + 5);
            return 1;
        }
        if (pump(c, now_s() + s, false, false) >= 0) {
            return 0;
        }
        if (!c->device_gone || interrupted) {
            return -1;
        }
        /* A board that goes away while nothing is asked of it (an emulated
         * board at the end of its log) ends the capture, not a command. */
        where(c);
        fprintf(stderr, "wait: the device went away; the capture ends there\n");
        return 3;
    }
    console_reply r;
    return exchange(c, line, timeout_s, &r);
}

static int finish_capture(console *c)
{
    if (c->capture == NULL) {
        return 0;
    }
    progress(c, true);
    if (!c->capture_failed &&
        (fflush(c->capture) != 0 || ftruncate(fileno(c->capture), (off_t)c->captured_whole) != 0)) {
        c->capture_failed = true;
    }
    if (c->capture_failed) {
        fprintf(stderr, "rollsim console: %s: write failed; nothing written\n", c->af.path);
        atomic_abort(&c->af);
        return 1;
    }
    if (atomic_commit(&c->af) != 0) {
        fprintf(stderr, "rollsim console: %s: %s\n", c->af.path, strerror(errno));
        return 1;
    }
    return 0;
}

int cmd_console(int argc, char **argv)
{
    console_options o;
    const int args = parse_args(argc, argv, &o);
    if (args != 0) {
        if (args < 0) {
            usage(stderr);
        }
        return args < 0 ? 2 : 0;
    }
    static console c;
    memset(&c, 0, sizeof c);
    c.in_fd = 0;
    c.in_name = "stdin";
    if (o.script != NULL) {
        c.in_fd = open(o.script, O_RDONLY);
        c.in_name = o.script;
        if (c.in_fd < 0) {
            fprintf(stderr, "rollsim console: %s: cannot open: %s\n", o.script, strerror(errno));
            return 1;
        }
    }
    c.fd = open_device(o.device);
    if (c.fd < 0) {
        if (o.script != NULL) {
            close(c.in_fd);
        }
        return 1;
    }
    tlm_stream_init(&c.stream);
    if (o.capture != NULL) {
        c.capture = atomic_open(&c.af, o.capture);
        if (c.capture == NULL) {
            fprintf(stderr, "rollsim console: %s: %s\n", o.capture, strerror(errno));
            close(c.fd);
            if (o.script != NULL) {
                close(c.in_fd);
            }
            return 1;
        }
        c.progress_on_tty = isatty(2) != 0;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);

    /* A board just reset drops what comes before its UART is set up: the
     * first line waits until it has been heard from (at most the reply
     * timeout; a board on the rig streams all the time). */
    const double deadline = now_s() + o.timeout_s;
    while (!c.heard && !interrupted && !c.device_gone && now_s() < deadline) {
        (void)pump(&c, fmin(deadline, now_s() + 0.05), false, false);
    }
    int failed = 0;
    for (;;) {
        const int got = next_line(&c);
        if (got == 0 || got < 0) {
            break;
        }
        if (got == 2) {
            where(&c);
            fprintf(stderr, "line longer than %u bytes\n", INPUT_LINE_MAX);
            failed = 1;
            break;
        }
        const int rc = run_line(&c, c.line, o.timeout_s);
        if (rc == 3) {
            break;
        }
        if (rc != 0) {
            failed = 1;
        }
        if (rc < 0) {
            break;
        }
    }
    if (interrupted) {
        fprintf(stderr, "rollsim console: interrupted; ending cleanly\n");
    }
    failed |= finish_capture(&c);
    close(c.fd);
    if (o.script != NULL) {
        close(c.in_fd);
    }
    return failed ? 1 : 0;
}
