/*
 * The control application, independent of the chip. The board's main.c,
 * the emulator image and the host tests all drive it through these calls
 * and reach the hardware only through hal/.
 */
#ifndef FIRMWARE_APP_H
#define FIRMWARE_APP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "app_state.h"

/* The rig's configuration: APP_CONTROL_HZ, app_defaults.h's encoder,
 * rate and torque, the release detector's defaults at that rate, and
 * the PLL's clock (a board passes the clock that runs). Context: any. */
app_config app_config_default(void);

/* Reset *a to the safe state (servo off, shadow idle) under the
 * configuration *c, copied (nothing writes the app's copy afterwards),
 * with the newest parameter set saved in flash (param_store.h), or the
 * default preset when none is valid, and take why the chip restarted
 * (hal_reset_cause: call it before the watchdog starts). Context: main,
 * before the tick starts. */
void app_init(app *a, const app_config *c);

/*
 * Make the parameter set stored on the board (param_block.h) the active
 * one. A block that fails any check is refused: the default set stays,
 * APP_FAULT_PARAMS latches (servo off, start refused until reset) and
 * status reports the code ("block=crc"). Returns PARAM_BLOCK_OK or the
 * negative code. Context: main, after app_init, before the tick starts.
 */
int app_load_param_block(app *a, const uint8_t *block, size_t len);

/* One control period: encoder, estimate, model, look-ahead, servo, and
 * the tick's record queued for the main loop (firmware/tick_ring.h).
 * Never blocks. Context: control-timer interrupt (the only interrupt that
 * uses the FPU). */
void app_control_tick(app *a);

/* The tick records queued since the last call, in order: the shadow
 * (firmware/shadow.h) follows each, and each the decimation keeps is
 * framed and written to the UART; then commands in, replies out,
 * bookkeeping. Returns quickly (at most a ring of records and 64 command
 * bytes a call). Context: main loop. */
void app_background(app *a);

/* The loop is healthy: ticks are arriving on time. The main loop refreshes
 * the watchdog only when true. A latched fault does not make it unhealthy:
 * the servo is already off, and a watchdog reset would clear the latch and
 * re-zero the encoder, losing both the fault and the absolute angle.
 * Context: main loop. */
bool app_healthy(const app *a);

#endif
