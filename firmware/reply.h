/*
 * The replies to commands (fw_commands.h), for both applications (app.c,
 * fixed/app_q_main.c): their text, "ok NAME ..." or "err CODE NAME: what
 * [detail]", and their frame on the UART (telemetry.h, type 'R'). Main-loop
 * code: on the FPU-less image it may use soft float, so nothing here is
 * called from a tick. Context: main loop.
 */
#ifndef FIRMWARE_REPLY_H
#define FIRMWARE_REPLY_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_commands.h"
#include "servo.h"
#include "text_out.h"

/* "ok what" */
void reply_text_ok(text_out *t, const char *what);

/* "err CODE NAME: what", " detail" when detail is not 0, and " | LINE"
 * with the refused line (refused->buf[0..ended_len)) when refused is not
 * NULL, so that a script can tell which of its lines failed. */
void reply_text_error(text_out *t, int code, const char *what, int32_t detail,
                      const line_buffer *refused);

/* Append " | LINE", the refused line, to an error text built further by
 * the caller (reply_text_error with refused NULL, then details). */
void reply_text_refused(text_out *t, const line_buffer *refused);

/* "ok param KEY 0xBITS": the value as the board holds it (binary32), for
 * the host to check what it sent against. */
void reply_text_param(text_out *t, const char *key, float value);

/* What the status reply reports. Fields an image does not have are left
 * out of the text: block_error (NULL: none), horizon and stride (has_lookahead
 * false). */
typedef struct {
    const char *image_tag; /* "" or e.g. " fixed=q31", after "ok status" */
    servo_mode mode;
    servo_mode armed;
    uint32_t faults;
    const char *block_error; /* the stored parameter block's refusal */
    bool shadow_active;
    uint32_t slot;
    uint32_t control_hz;
    bool has_lookahead;
    uint32_t horizon_steps;
    uint32_t stride;
    uint32_t decimation;
    uint32_t phi_bits;  /* binary32 bits, rad */
    uint32_t rate_bits; /* binary32 bits, rad/s */
    bool float_bits;    /* phi and rate as 0x bits, not decimal */
    bool has_reset;
    uint32_t reset_flags; /* HAL_RESET_* of the last restart */
} reply_status_values;

/* "ok status[tag] mode=M armed=A faults=0x... [block=E] shadow=N slot=N hz=N
 * [horizon=N stride=N] decimate=N phi=F rate=F [reset=CAUSE]", F a decimal
 * of nine significant digits (-1.12000000e+00: reads back to the same
 * float), or its 0x bits with float_bits. CAUSE names the flag that says
 * most: power-on, brown-out, watchdog, window-watchdog, software,
 * low-power, pin (every reset pulls the pin, so it is named only alone),
 * or unknown (no flag kept). */
void reply_text_status(text_out *t, const reply_status_values *v);

/* What the counters reply reports; lookahead_matured only with
 * has_lookahead. */
typedef struct {
    uint32_t ticks;
    uint32_t sent;
    uint32_t dropped;
    uint32_t enc_jumps;
    uint32_t releases;
    bool has_lookahead;
    uint32_t lookahead_matured;
    uint32_t shadow_faults;
    uint32_t overruns;
    uint32_t cycles_max;
    uint32_t cmd_ok;
    uint32_t cmd_errors;
    uint32_t reply_drops;
    bool has_reset;
    uint32_t restarts;  /* since the last power-on or brown-out */
} reply_counter_values;

/* "ok counters ticks=N sent=N dropped=N jumps=N releases=N [matured=N]
 * shadow_faults=N overruns=N cycles_max=N cmd_ok=N cmd_err=N
 * rx_overflows=N reply_drops=N [restarts=N]" (rx_overflows: the UART
 * driver's). */
void reply_text_counters(text_out *t, const reply_counter_values *v);

/*
 * Frame t as reply *seq (then the next number) and queue it on the UART;
 * a text longer than TLM_REPLY_TEXT_MAX as several frames, cut between
 * words, each after the first beginning with TLM_REPLY_CONTINUED (the
 * longest status and counters replies take two).
 * Returns false when the UART had no room: the reply is lost, cut short
 * (the next frame's leading zero closes it). tick_writes_uart: the tick
 * writes telemetry frames itself (the FPU-less image), so the write is one
 * critical section and frames never interleave; else main is the UART's
 * only writer.
 */
bool reply_send(uint16_t *seq, const text_out *t, bool tick_writes_uart);

#endif
