/*
 * The main loop's command input, shared by both board applications: lines
 * from the UART, at most COMMAND_LOOP_BYTES bytes per pass of the
 * background so the loop returns quickly, and one request in flight: while
 * the tick has not taken the last one, the next line waits. Context: main.
 */
#ifndef FIRMWARE_COMMAND_LOOP_H
#define FIRMWARE_COMMAND_LOOP_H

#include <stdint.h>

#include "command_input.h"
#include "mailbox.h"

#define COMMAND_LOOP_BYTES 64u

/* The next line to answer: COMMAND_INPUT_READY (*c) or _REJECTED (*err,
 * *why), as command_input_poll; COMMAND_INPUT_EMPTY when no byte waits, a
 * request is pending in m, or *bytes_left (counted down per byte) is
 * spent. Start each pass with *bytes_left = COMMAND_LOOP_BYTES. */
command_input_result command_loop_next(line_buffer *rx, const mailbox *m, const command_limits *lim,
                                       uint32_t *bytes_left, command *c, int *err,
                                       const char **why);

#endif
