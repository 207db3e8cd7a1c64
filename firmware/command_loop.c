#include "command_loop.h"

command_input_result command_loop_next(line_buffer *rx, const mailbox *m, const command_limits *lim,
                                       uint32_t *bytes_left, command *c, int *err,
                                       const char **why)
{
    while (*bytes_left > 0u && !mailbox_pending(m)) {
        (*bytes_left)--;
        const command_input_result got = command_input_poll(rx, lim, c, err, why);
        if (got != COMMAND_INPUT_MORE) {
            return got;
        }
    }
    return COMMAND_INPUT_EMPTY;
}
