#include "replay_commands.h"

#include <stdbool.h>
#include <stddef.h>

#include "board.h"
#include "hal_errors.h"
#include "hal_halt.h"
#include "semihost.h"

typedef struct {
    char text[REPLAY_COMMANDS_MAX + 1u];
    size_t len;
    size_t next;        /* offset of the next line not yet received */
    uint32_t last_tick; /* tick of the last line received */
} command_file;

static command_file commands;

int replay_commands_load(const char *path)
{
    const int32_t handle = semihost_open_read(path);
    if (handle < 0) {
        semihost_write0("roll-replay: cannot open the command file\n");
        return HAL_EIO;
    }
    commands.len = semihost_read(handle, commands.text, sizeof commands.text);
    semihost_close(handle);
    if (commands.len > REPLAY_COMMANDS_MAX) {
        semihost_write0("roll-replay: command file too long\n");
        return HAL_EIO;
    }
    commands.text[commands.len] = '\0';
    return HAL_OK;
}

/* The tick number at the start of the line at `at`; false if there is none. */
static bool line_tick(size_t at, uint32_t *tick, size_t *after)
{
    uint32_t value = 0;
    size_t i = at;
    while (i < commands.len && commands.text[i] >= '0' && commands.text[i] <= '9' &&
           value <= (UINT32_MAX - 9u) / 10u) {
        value = 10u * value + (uint32_t)(commands.text[i] - '0');
        ++i;
    }
    if (i == at || i >= commands.len || commands.text[i] != ' ') {
        return false;
    }
    *tick = value;
    *after = i + 1u;
    return true;
}

void replay_commands_before_tick_T(uint32_t tick)
{
    while (commands.next < commands.len) {
        uint32_t when;
        size_t start;
        if (!line_tick(commands.next, &when, &start) || when <= commands.last_tick ||
            when <= tick) {
            semihost_write0("roll-replay: command lines need increasing ticks >= 1\n");
            hal_halt_I(HAL_HALT_REPLAY_DATA);
        }
        if (when != tick + 1u) {
            return;
        }
        size_t i = start;
        while (i < commands.len && commands.text[i] != '\n') {
            board_uart_receive((uint8_t)commands.text[i]);
            ++i;
        }
        board_uart_receive((uint8_t)'\n');
        commands.next = i + 1u;
        commands.last_tick = when;
    }
}
