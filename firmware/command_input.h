/*
 * Commands from the UART, for both applications (app.c,
 * fixed/app_q_main.c): one received byte at a time into a line buffer,
 * and each completed line parsed (fw_commands.h). The caller executes a
 * command or replies to a rejected line. Context: main loop.
 */
#ifndef FIRMWARE_COMMAND_INPUT_H
#define FIRMWARE_COMMAND_INPUT_H

#include "fw_commands.h"

typedef enum {
    COMMAND_INPUT_EMPTY,    /* no byte was waiting */
    COMMAND_INPUT_MORE,     /* a byte taken, no line ended */
    COMMAND_INPUT_READY,    /* a line ended and parsed: the command is *c */
    COMMAND_INPUT_REJECTED, /* a line ended and was refused: *error, *why */
} command_input_result;

/* Take at most one byte from the UART. On COMMAND_INPUT_READY, *c is the
 * command (its own copy: lb is ready for the next line); on
 * COMMAND_INPUT_REJECTED, *error is the negative enum command_error and
 * *why names the step that refused it ("line rejected": too long or a bad
 * byte; "line discarded: bytes lost (CAUSE)": the UART lost or damaged
 * bytes inside the line, which is dropped whole up to its newline;
 * "command rejected": the parser). */
command_input_result command_input_poll(line_buffer *lb, const command_limits *lim, command *c,
                                        int *error, const char **why);

#endif
