#include "command_input.h"

#include "hal.h"

command_input_result command_input_poll(line_buffer *lb, const command_limits *lim, command *c,
                                        int *error, const char **why)
{
    uint8_t byte;
    if (hal_uart_read(&byte, 1u) != 1u) {
        return COMMAND_INPUT_EMPTY;
    }
    int status;
    if (!line_buffer_push(lb, byte, &status)) {
        return COMMAND_INPUT_MORE;
    }
    if (status == CMD_OK) {
        status = command_parse(lb->buf, lb->len, lim, c);
        *why = "command rejected";
    } else {
        *why = "line rejected";
    }
    line_buffer_clear(lb);
    *error = status;
    return status == CMD_OK ? COMMAND_INPUT_READY : COMMAND_INPUT_REJECTED;
}
