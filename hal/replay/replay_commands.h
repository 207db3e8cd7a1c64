/*
 * Recorded commands for the emulated board: a text file of lines
 * "TICK COMMAND ...", TICK >= 1 and increasing, each command received on
 * the UART so that the control tick TICK is the first to act on it, as
 * tools/fw_replay does with a command script at TICK / rate seconds.
 * Context: init, then the tick interrupt.
 */
#ifndef HAL_REPLAY_REPLAY_COMMANDS_H
#define HAL_REPLAY_REPLAY_COMMANDS_H

#include <stdint.h>

/* Largest command file: a few dozen commands. */
#define REPLAY_COMMANDS_MAX 2048u

/* Read the whole file. Returns HAL_OK or HAL_EIO after a message. */
int replay_commands_load(const char *path);

/* Tick `tick` is about to run: receive the commands of tick + 1, for the
 * main loop to take in before that tick. Halts the board on a line out of
 * order or without a tick. */
void replay_commands_before_tick_T(uint32_t tick);

#endif
