/* ARM semihosting for the bench image: text to the host, exit status. */
#ifndef BENCH_FIXED_SEMIHOST_H
#define BENCH_FIXED_SEMIHOST_H

#include <stdint.h>

/* Context: main only (a BKPT trap into the debugger, QEMU here). */
void sh_puts(const char *text);
void sh_put_u32(uint32_t v);
void sh_put_hex32(uint32_t v);
__attribute__((noreturn)) void sh_exit(int status);

#endif
