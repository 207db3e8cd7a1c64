/*
 * fw_host_replay: the host build of the board's firmware (the application,
 * the model, main's start-up order) on a replay log, through the fake HAL:
 * the same inputs the emulated board gets (hal/replay: everything before
 * tick 0 and tick k see sample k), the telemetry bytes written to a file.
 * qemu-test compares them with the emulator's.
 *
 *   fw_host_replay IN.rrpl OUT.bin
 */
#include <stdio.h>
#include <stdlib.h>

#include "app.h"
#include "hal.h"
#include "host/hal_fake.h"
#include "replay_file.h"
#include "tool_output.h"

static app the_app;

static void control_tick(void)
{
    app_control_tick(&the_app);
}

typedef struct {
    const uint8_t *data;
    size_t len;
} bytes;

static int fill_bytes(FILE *f, const void *ctx)
{
    const bytes *b = ctx;
    return fwrite(b->data, 1, b->len, f) == b->len ? 0 : -1;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: fw_host_replay IN.rrpl OUT.bin\n");
        return 2;
    }
    replay_log log;
    char err[REPLAY_ERR_LEN];
    if (replay_read(argv[1], &log, err) != 0) {
        fprintf(stderr, "fw_host_replay: %s\n", err);
        return 1;
    }
    /* The emulated board: its RCC never locks, so it runs on the HSI. */
    hal_fake_reset();
    hal_fake_clock_fallback(true);
    hal_fake_encoder_set_position(log.counts[0]);

    /* firmware/main.c, in its order. */
    hal_clock_status clock;
    hal_clock_init(&clock);
    int status = hal_servo_init(20000u) | hal_encoder_init() | hal_uart_init(921600u);
    hal_fake_encoder_set_position(log.counts[0]);
    app_init(&the_app);
    the_app.cfg.sysclk_hz = clock.sysclk_hz;
    status |= hal_watchdog_start(100u) | hal_tick_start(the_app.cfg.control_hz, control_tick);
    if (status != 0) {
        fprintf(stderr, "fw_host_replay: the fake HAL refused the board's configuration\n");
        return 1;
    }
    if (the_app.cfg.control_hz != log.header.sample_hz) {
        fprintf(stderr, "fw_host_replay: %s: sampled at %u Hz, the firmware ticks at %u Hz\n",
                argv[1], (unsigned)log.header.sample_hz, (unsigned)the_app.cfg.control_hz);
        return 1;
    }
    for (uint32_t k = 0; k < log.header.count; ++k) {
        hal_fake_encoder_set_position(log.counts[k]);
        hal_fake_tick_fire();
        app_background(&the_app);
    }
    size_t len;
    const uint8_t *tx = hal_fake_uart_tx(&len);
    int rc = 0;
    if (tool_write_atomic(argv[2], fill_bytes, &(bytes){tx, len}, err) != 0) {
        fprintf(stderr, "fw_host_replay: %s\n", err);
        rc = 1;
    }
    replay_free(&log);
    return rc;
}
