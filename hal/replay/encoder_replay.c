/*
 * The emulated encoder: one recorded position per control tick, read from
 * the replay log (hal/replay/replay_format.h) named by the second word of
 * the semihosting command line; a third word names recorded commands
 * (replay_commands.h). Tick k (k = 0 .. count-1) sees sample k for as
 * many reads as it makes, and so does everything before tick 0. After the
 * last sample the tick interrupt still comes for END_GRACE_TICKS periods
 * without running the control handler, so that the main loop frames the
 * last ticks' records (firmware/tick_ring.h); then the tick stops and
 * PendSV (the least urgent exception) waits for the UART to drain, then
 * ends the emulation with status 0, so every frame of the last tick
 * reaches the host; it reports the stack high-water mark on the way out.
 */
#include "hal_encoder.h"

#include <stdbool.h>

#include "board.h"
#include "hal_errors.h"
#include "hal_halt.h"
#include "hal_tick.h"
#include "regs_core.h"
#include "replay_commands.h"
#include "replay_format.h"
#include "semihost.h"

/* Samples read per semihosting call: few calls, little RAM. */
#define CHUNK 256u
/* Spins the end-of-run drain may take; QEMU's UART sends at once, so the
 * ring empties in about as many spins as it holds bytes. */
#define DRAIN_SPINS 10000000u
/* Periods the main loop gets after the last tick: it completes every
 * queued record in one pass after each tick. */
#define END_GRACE_TICKS 3u

typedef struct {
    int32_t handle;
    uint32_t remaining; /* samples not yet read from the file */
    uint32_t used;      /* index in chunk[] of the current tick's sample */
    uint32_t filled;    /* samples in chunk[] */
    bool started;       /* tick 0 has begun */
    uint32_t grace;     /* periods since the last sample's tick */
    uint32_t tick;      /* the tick now running */
    int32_t position;   /* the sample of the current tick */
    int32_t chunk[CHUNK];
} replay_state;

static replay_state replay;

void PendSV_Handler(void);

static bool fill_chunk(void)
{
    const uint32_t want = replay.remaining < CHUNK ? replay.remaining : CHUNK;
    const size_t bytes = want * sizeof replay.chunk[0];
    if (semihost_read(replay.handle, replay.chunk, bytes) != bytes) {
        return false;
    }
    replay.remaining -= want;
    replay.filled = want;
    replay.used = 0;
    return true;
}

static int fail(const char *why)
{
    semihost_write0("roll-replay: ");
    semihost_write0(why);
    semihost_write0("\n");
    return HAL_EIO;
}

/* Split line at spaces into at most cap words; returns how many. */
static uint32_t split_words(char *line, const char **words, uint32_t cap)
{
    uint32_t n = 0;
    char *p = line;
    while (*p != '\0' && n < cap) {
        while (*p == ' ') {
            *p++ = '\0';
        }
        if (*p != '\0') {
            words[n++] = p;
        }
        while (*p != '\0' && *p != ' ') {
            ++p;
        }
    }
    return n;
}

int hal_encoder_init(void)
{
    static char cmdline[256];
    if (semihost_cmdline(cmdline, sizeof cmdline) != 0) {
        return fail("no semihosting command line (pass the log as arg=)");
    }
    const char *words[4];
    const uint32_t n = split_words(cmdline, words, 4u);
    if (n < 2u || n > 3u) {
        return fail("command line: PROGRAM LOG.rrpl [COMMANDS.txt]");
    }
    if (n == 3u && replay_commands_load(words[2]) != HAL_OK) {
        return HAL_EIO;
    }
    replay.handle = semihost_open_read(words[1]);
    if (replay.handle < 0) {
        return fail("cannot open the replay log");
    }
    replay_header h;
    if (semihost_read(replay.handle, &h, sizeof h) != sizeof h) {
        return fail("replay log shorter than its header");
    }
    if (h.magic != REPLAY_MAGIC || h.version != REPLAY_VERSION || h.count == 0u) {
        return fail("not a version-1 replay log with samples");
    }
    replay.remaining = h.count;
    if (!fill_chunk()) {
        return fail("replay log shorter than its sample count");
    }
    replay.position = replay.chunk[0];
    SCB->SHPR[SCB_SHPR_INDEX_PENDSV] = (uint8_t)(BOARD_PRIO_PENDSV << (8u - NVIC_PRIO_BITS));
    return HAL_OK;
}

/* Called by the tick interrupt before the control handler (hal/stm32f4
 * tick.c); false skips the handler. */
bool board_tick_begin_T(void)
{
    if (replay.started && ++replay.used == replay.filled) {
        if (replay.remaining == 0u) {
            replay.used--; /* stays at the last sample */
            if (++replay.grace == END_GRACE_TICKS) {
                hal_tick_stop();
                SCB->ICSR = SCB_ICSR_PENDSVSET;
            }
            return false;
        }
        if (!fill_chunk()) {
            hal_halt_I(HAL_HALT_REPLAY_DATA);
        }
    }
    replay.position = replay.chunk[replay.used];
    replay_commands_before_tick_T(replay.started ? ++replay.tick : 0u);
    replay.started = true;
    return true;
}

uint16_t hal_encoder_count_I(void)
{
    return (uint16_t)(uint32_t)replay.position;
}

void PendSV_Handler(void)
{
    for (uint32_t spin = 0; spin < DRAIN_SPINS; ++spin) {
        if (board_uart_tx_idle_I()) {
            semihost_close(replay.handle);
            semihost_write0("roll-replay: end of log; stack used ");
            semihost_write_uint(board_stack_used_I());
            semihost_write0(" of ");
            semihost_write_uint(board_stack_size_I());
            semihost_write0(" bytes\n");
            hal_halt_I(HAL_HALT_DONE);
        }
    }
    hal_halt_I(HAL_HALT_REPLAY_DATA);
}
