/* ARM semihosting (bkpt 0xab): text output and exit, for the QEMU bench. */
#ifndef BENCH_SEMIHOST_H
#define BENCH_SEMIHOST_H

#include <stdint.h>

void semihost_write(const char *text);
/* Print v in decimal. */
void semihost_write_u32(uint32_t v);
/* Print num / den with two decimals, rounded. */
void semihost_write_ratio(uint64_t num, uint64_t den);
__attribute__((noreturn)) void semihost_exit(int status);

#endif
