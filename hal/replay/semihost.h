/*
 * ARM semihosting (the "Semihosting for AArch32 and AArch64" spec, v2):
 * the few calls the replay backend needs. Only under an emulator or a
 * debugger that services BKPT 0xAB; on a bare board it faults.
 * Context: any (the emulator services the call synchronously).
 */
#ifndef HAL_REPLAY_SEMIHOST_H
#define HAL_REPLAY_SEMIHOST_H

#include <stddef.h>
#include <stdint.h>

/* Open path for binary reading; a handle >= 0, or -1. */
int32_t semihost_open_read(const char *path);

/* Read up to len bytes; returns how many were read (0 at end of file). */
size_t semihost_read(int32_t handle, void *buf, size_t len);

void semihost_close(int32_t handle);

/* The emulator's command line for the program (QEMU: the arg= values of
 * -semihosting-config joined by spaces) into buf, NUL-terminated.
 * Returns 0 or -1. */
int semihost_cmdline(char *buf, size_t cap);

/* Text to the emulator's console. */
void semihost_write0(const char *text);

/* A decimal number to the emulator's console. */
void semihost_write_uint(uint32_t value);

/* End the emulation with status (SYS_EXIT_EXTENDED, ADP_Stopped_ApplicationExit). */
_Noreturn void semihost_exit(uint32_t status);

#endif
