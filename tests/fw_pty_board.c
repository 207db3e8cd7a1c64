/*
 * fw_pty_board: the control application (the host build, through the fake
 * HAL) behind a pseudo-terminal, in real time, so that `rollsim console`
 * talks to it as to the board: it prints the terminal's name, then ticks
 * at the control rate, the fake UART's bytes in both directions through
 * the pty, the encoder reading a model of the wing (tests/fw_plant.h).
 *
 *   fw_pty_board [--seconds S] [--release-after S] [--expect PARAMS]
 *
 * --seconds S        run at most S seconds (default 20); it ends when the
 *                    host closes the terminal
 * --release-after S  hold the wing at -1.12 rad until S seconds after the
 *                    first byte from the host, then let it go (default 0.5)
 * --expect PARAMS    at the end, compare the active parameter set with the
 *                    file's, field by field, bit for bit: exit 1 if not equal
 *
 * Exit status: 0 ran (and equal), 1 not equal, 2 bad usage or no pty.
 */
#define _DEFAULT_SOURCE /* cfmakeraw; posix_openpt */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "app.h"
#include "fw_plant.h"
#include "host/hal_fake.h"
#include "numtext.h"
#include "paramfile.h"

#define PENDING_MAX (1u << 20)

static app the_app;
static fw_plant plant;
static uint8_t pending[PENDING_MAX];

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int open_pty(void)
{
    const int fd = posix_openpt(O_RDWR | O_NOCTTY);
    if (fd < 0 || grantpt(fd) != 0 || unlockpt(fd) != 0 || ptsname(fd) == NULL) {
        fprintf(stderr, "fw_pty_board: no pseudo-terminal: %s\n", strerror(errno));
        return -1;
    }
    struct termios tio;
    if (tcgetattr(fd, &tio) == 0) {
        cfmakeraw(&tio);
        tcsetattr(fd, TCSANOW, &tio);
    }
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
    return fd;
}

/* Fields that the parameter file and the board hold, compared by bits. */
static int compare_active(const char *path)
{
    model_params want;
    char err[PARAMFILE_ERR_LEN];
    if (paramfile_read(path, &want, err) != 0) {
        fprintf(stderr, "fw_pty_board: %s\n", err);
        return 1;
    }
    const model_params *got = &the_app.params[the_app.active_slot];
    int differ = 0;
#define SAME(field)                                                                  \
    do {                                                                             \
        if (memcmp(&got->field, &want.field, sizeof want.field) != 0) {              \
            fprintf(stderr, "fw_pty_board: active set: %s differs from %s\n", #field, \
                    path);                                                           \
            differ = 1;                                                              \
        }                                                                            \
    } while (0)
    SAME(form);
    SAME(order);
    SAME(T_s);
    SAME(e);
    SAME(rig);
    SAME(effects);
    SAME(has_envelope);
    if (want.has_envelope) {
        SAME(envelope_r);
        SAME(envelope_l);
    }
#undef SAME
    if (!differ) {
        printf("fw_pty_board: the active set equals %s bit for bit\n", path);
    }
    return differ;
}

int main(int argc, char **argv)
{
    double seconds = 20.0, release_after = 0.5;
    const char *expect = NULL;
    for (int i = 1; i < argc; ++i) {
        double *v = strcmp(argv[i], "--seconds") == 0         ? &seconds
                    : strcmp(argv[i], "--release-after") == 0 ? &release_after
                                                              : NULL;
        if (v != NULL && i + 1 < argc) {
            if (parse_number_str(argv[++i], v) != NUMPARSE_OK || !(*v >= 0.0 && *v <= 600.0)) {
                fprintf(stderr, "fw_pty_board: %s: '%s' is not 0..600 s\n", argv[i - 1], argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--expect") == 0 && i + 1 < argc) {
            expect = argv[++i];
        } else {
            fprintf(stderr, "usage: fw_pty_board [--seconds S] [--release-after S] [--expect PARAMS]\n");
            return 2;
        }
    }
    const int fd = open_pty();
    if (fd < 0) {
        return 2;
    }
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&the_app, &cfg);
    const uint32_t hz = cfg.control_hz;
    /* Held until the host has spoken: the release time is the test's. */
    if (fw_plant_init(&plant, "poly5_ic1", hz, 4u, -1.12f, UINT32_MAX) != MODEL_OK) {
        fprintf(stderr, "fw_pty_board: plant preset\n");
        return 2;
    }
    printf("%s\n", ptsname(fd));
    fflush(stdout);

    const double start = now_s();
    double first_byte = -1.0;
    uint64_t ticks = 0u;
    size_t pending_len = 0u;
    while (now_s() - start < seconds) {
        uint8_t in[256];
        const ssize_t n = read(fd, in, sizeof in);
        if (n > 0) {
            if (first_byte < 0.0) {
                first_byte = now_s();
                plant.hold_ticks = (uint32_t)lround(release_after * (double)hz);
            }
            hal_fake_uart_inject(in, (size_t)n);
        } else if (n < 0 && errno == EIO && first_byte >= 0.0) {
            break; /* the host hung up */
        }
        /* The ticks due by now, as the timer would have fired them. */
        const uint64_t due = (uint64_t)((now_s() - start) * (double)hz);
        for (; ticks < due; ++ticks) {
            fw_plant_loop_tick(&plant, &the_app);
        }
        size_t len;
        const uint8_t *tx = hal_fake_uart_tx(&len);
        if (len > PENDING_MAX - pending_len) {
            pending_len = 0u; /* nobody listens: a UART's bytes are gone */
        }
        if (len > 0u) {
            memcpy(pending + pending_len, tx, len);
            pending_len += len;
            hal_fake_uart_tx_clear();
        }
        if (pending_len > 0u) {
            const ssize_t w = write(fd, pending, pending_len);
            if (w > 0) {
                memmove(pending, pending + w, pending_len - (size_t)w);
                pending_len -= (size_t)w;
            }
        }
        const struct timespec pause = {0, 1000000};
        nanosleep(&pause, NULL);
    }
    close(fd);
    /* A commit is a request the tick takes up: let it. */
    for (int k = 0; k < 10; ++k) {
        fw_plant_loop_tick(&plant, &the_app);
    }
    return expect != NULL ? compare_active(expect) : 0;
}
