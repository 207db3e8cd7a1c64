#include "command_input.h"

#include "hal.h"

/* The reply's reason for a line that lost bytes, by HAL_UART_RX_* causes. */
static const char *lost_why(uint32_t causes)
{
    if ((causes & HAL_UART_RX_OVERFLOW) != 0u) {
        return "line discarded: bytes lost (receive overflow)";
    }
    if ((causes & HAL_UART_RX_FRAMING) != 0u) {
        return "line discarded: bytes lost (framing error)";
    }
    return "line discarded: bytes lost (noise error)";
}

command_input_result command_input_poll(line_buffer *lb, const command_limits *lim, command *c,
                                        int *error, const char **why)
{
    uint8_t byte;
    uint32_t loss;
    if (hal_uart_read_byte(&byte, &loss) != 1u) {
        return COMMAND_INPUT_EMPTY;
    }
    /* Bytes lost before this one belong to the line it is in: the tail of
     * one command and the head of the next must not merge into a third. */
    lb->lost |= loss;
    int status;
    if (!line_buffer_push(lb, byte, &status)) {
        return COMMAND_INPUT_MORE;
    }
    if (status == CMD_OK) {
        status = command_parse(lb->buf, lb->len, lim, c);
        *why = "command rejected";
    } else {
        *why = status == CMD_ELOST ? lost_why(lb->lost) : "line rejected";
    }
    line_buffer_clear(lb);
    *error = status;
    return status == CMD_OK ? COMMAND_INPUT_READY : COMMAND_INPUT_REJECTED;
}
