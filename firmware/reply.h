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

#include "servo.h"
#include "text_out.h"

/* "ok what" */
void reply_text_ok(text_out *t, const char *what);

/* "err CODE NAME: what", and " detail" when detail is not 0. */
void reply_text_error(text_out *t, int code, const char *what, int32_t detail);

/* "ok status" image_tag " mode=M armed=A faults=0x...": the head of the
 * status reply (image_tag "" or e.g. " fixed=q31"). */
void reply_text_status_head(text_out *t, const char *image_tag, servo_mode mode,
                            servo_mode armed, uint32_t faults);

/* " cmd_ok=N cmd_err=N rx_overflows=N reply_drops=N": the main loop's own
 * counters, the tail of the counters reply. */
void reply_text_command_counts(text_out *t, uint32_t cmd_ok, uint32_t cmd_errors,
                               uint32_t reply_drops);

/*
 * Frame t as reply *seq (then the next number) and queue it on the UART.
 * Returns false when the UART had no room: the reply is lost, cut short
 * (the next frame's leading zero closes it). tick_writes_uart: the tick
 * writes telemetry frames itself (the FPU-less image), so the write is one
 * critical section and frames never interleave; else main is the UART's
 * only writer.
 */
bool reply_send(uint16_t *seq, const text_out *t, bool tick_writes_uart);

#endif
