/*
 * fw_replay: the control application on a rig log, on the host, through
 * the fake HAL: one log sample per control tick (the encoder reads the
 * sample), commands injected on the UART at given times, and the telemetry
 * bytes written to a file, as the board would have sent them.
 * `rollsim decode` turns that file into a CSV with the on-board estimate
 * and predictions.
 *
 *   fw_replay LOG.csv OUT.bin [--hold S] [--commands FILE]
 *
 * --hold S       hold the first sample for S seconds first (a log that
 *                starts at the release has no rest to detect it from)
 * --commands F   lines "T_S COMMAND ...": the command (fw_commands.h) is
 *                received just before the tick at log time T_S (after the
 *                hold); lines must be in time order, '#' starts a comment
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "atomic_file.h"
#include "host/flash_fake.h"
#include "host/hal_fake.h"
#include "numtext.h"
#include "riglog.h"

#define MAX_SCRIPT 1024u
#define MAX_SCRIPT_LINE 128u

typedef struct {
    double t_s;
    char line[MAX_SCRIPT_LINE + 1u]; /* with its '\n' */
} scripted;

static app the_app;
static scripted script[MAX_SCRIPT];

static void usage(FILE *f)
{
    fprintf(f, "usage: fw_replay LOG.csv OUT.bin [--hold S] [--commands FILE]\n");
}

/* Read "T_S COMMAND" lines; returns the count or -1 after a message. */
static long read_script(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "fw_replay: %s: %s\n", path, strerror(errno));
        return -1;
    }
    char text[512];
    long n = 0;
    long line_no = 0;
    double last = -INFINITY;
    while (fgets(text, sizeof text, f) != NULL) {
        line_no++;
        const size_t len = strcspn(text, "\r\n");
        const bool whole = text[len] != '\0' || feof(f);
        text[len] = '\0';
        const char *s = text + strspn(text, " ");
        if (!whole) {
            fprintf(stderr, "fw_replay: %s:%ld: line too long\n", path, line_no);
            fclose(f);
            return -1;
        }
        if (*s == '\0' || *s == '#') {
            continue;
        }
        const size_t tlen = strcspn(s, " ");
        double t;
        if (parse_number(s, tlen, &t) != NUMPARSE_OK || !(t >= last)) {
            fprintf(stderr, "fw_replay: %s:%ld: expected a time (s, not decreasing) first\n",
                    path, line_no);
            fclose(f);
            return -1;
        }
        const char *cmd = s + tlen + strspn(s + tlen, " ");
        if (strlen(cmd) >= MAX_SCRIPT_LINE || n == (long)MAX_SCRIPT) {
            fprintf(stderr, "fw_replay: %s:%ld: %s\n", path, line_no,
                    n == (long)MAX_SCRIPT ? "too many commands" : "command too long");
            fclose(f);
            return -1;
        }
        script[n].t_s = t;
        snprintf(script[n].line, sizeof script[n].line, "%s\n", cmd);
        last = t;
        n++;
    }
    fclose(f);
    return n;
}

static int write_output(const char *path)
{
    size_t len;
    const uint8_t *tx = hal_fake_uart_tx(&len);
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        fprintf(stderr, "fw_replay: %s: %s\n", path, strerror(errno));
        return -1;
    }
    if (fwrite(tx, 1u, len, f) != len) {
        fprintf(stderr, "fw_replay: %s: write failed\n", path);
        atomic_abort(&af);
        return -1;
    }
    if (atomic_commit(&af) != 0) {
        fprintf(stderr, "fw_replay: %s: %s\n", path, strerror(errno));
        return -1;
    }
    return 0;
}

/* The timer counts 16 bits: between two ticks the wing may move less than
 * half its range, or the firmware reads the step the wrong way round. */
static bool counter_follows(const char *path, const riglog *log, const int32_t *counts)
{
    for (size_t i = 1u; i < log->n; ++i) {
        const double step = (double)counts[i] - (double)counts[i - 1u];
        if (fabs(step) > 32767.0) {
            fprintf(stderr,
                    "fw_replay: %s: sample %zu (t = %.9g s): a step of %.0f counts in one tick, "
                    "more than the 16-bit encoder counter can follow (32767)\n",
                    path, i + 1u, log->t_s[i], step);
            return false;
        }
    }
    return true;
}

int main(int argc, char **argv)
{
    const char *log_path = NULL, *out_path = NULL, *script_path = NULL;
    double hold_s = 0.0;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--hold") == 0 && i + 1 < argc) {
            if (parse_number_str(argv[++i], &hold_s) != NUMPARSE_OK || !(hold_s >= 0.0) ||
                hold_s > 60.0) {
                fprintf(stderr, "fw_replay: --hold: '%s' is not a time of 0..60 s\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--commands") == 0 && i + 1 < argc) {
            script_path = argv[++i];
        } else if (argv[i][0] != '-' && log_path == NULL) {
            log_path = argv[i];
        } else if (argv[i][0] != '-' && out_path == NULL) {
            out_path = argv[i];
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (log_path == NULL || out_path == NULL) {
        usage(stderr);
        return 2;
    }
    const long n_script = script_path != NULL ? read_script(script_path) : 0;
    if (n_script < 0) {
        return 1;
    }
    riglog log;
    char err[RIGLOG_ERR_LEN];
    if (riglog_read(log_path, &log, err) != 0) {
        fprintf(stderr, "fw_replay: %s\n", err);
        return 1;
    }
    hal_fake_reset();
    /* The emulated board's parameter sectors read 0 (QEMU fills what the
     * image does not load with zeros): the twin's too, so that both boot
     * alike and their status replies compare equal. */
    flash_fake_fill(0x00u);
    const app_config cfg = app_config_default();
    app_init(&the_app, &cfg);
    const double hz = (double)cfg.control_hz;
    if (fabs(log.sample_hz - hz) > 1e-6 * hz) {
        fprintf(stderr, "fw_replay: %s: sampled at %g Hz, the firmware ticks at %g Hz\n",
                log_path, log.sample_hz, hz);
        riglog_free(&log);
        return 1;
    }
    if (log.encoder_cpr != 0 && log.encoder_cpr != (long)the_app.cfg.counts_per_rev) {
        fprintf(stderr, "fw_replay: %s: encoder_cpr=%ld, the firmware counts %lu per rev\n",
                log_path, log.encoder_cpr, (unsigned long)the_app.cfg.counts_per_rev);
        riglog_free(&log);
        return 1;
    }
    const double counts_per_rad = (double)the_app.cfg.counts_per_rev / (2.0 * 3.14159265358979);
    /* enc_counts logs convert back exactly; phi_rad logs are quantised
     * here as the encoder would. */
    int32_t *counts = malloc((log.n > 0u ? log.n : 1u) * sizeof *counts);
    bool usable = counts != NULL;
    if (!usable) {
        fprintf(stderr, "fw_replay: out of memory\n");
    } else if (riglog_counts(log_path, &log, counts_per_rad, counts, err) != 0) {
        fprintf(stderr, "fw_replay: %s\n", err);
        usable = false;
    } else {
        usable = counter_follows(log_path, &log, counts);
    }
    if (!usable) {
        free(counts);
        riglog_free(&log);
        return 1;
    }
    const size_t hold_ticks = (size_t)lround(hold_s * hz);
    long next = 0;
    for (size_t k = 0u; k < hold_ticks + log.n; ++k) {
        const size_t sample = k < hold_ticks ? 0u : k - hold_ticks;
        const double t = k < hold_ticks ? -1.0 : log.t_s[sample] - log.t_s[0];
        while (next < n_script && k >= hold_ticks && script[next].t_s <= t + 0.5 / hz) {
            hal_fake_uart_inject_str(script[next].line);
            app_background(&the_app);
            next++;
        }
        hal_fake_encoder_set_position(counts[sample]);
        app_control_tick(&the_app);
        app_background(&the_app);
    }
    free(counts);
    riglog_free(&log);
    if (next < n_script) {
        fprintf(stderr, "fw_replay: %s: %ld commands come after the end of the log\n",
                script_path, n_script - next);
    }
    return write_output(out_path) == 0 ? 0 : 1;
}
