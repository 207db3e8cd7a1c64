/*
 * Instruction counting on QEMU with -icount shift=0: virtual time advances
 * exactly 1 ns per guest instruction, and SysTick on the core clock
 * (CLKSOURCE=1) counts virtual time. counter_calibrate() measures the ticks
 * of a block of COUNTER_CALIBRATION_NOPS NOPs, so that no figure depends on
 * the clock QEMU gives SysTick.
 */
#ifndef BENCH_COUNTER_H
#define BENCH_COUNTER_H

#include <stdint.h>

#define COUNTER_CALIBRATION_NOPS 50000u

#define COUNTER_SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define COUNTER_MASK 0x00FFFFFFu

/* Start SysTick free-running on the core clock, no interrupt. */
void counter_start(void);

static inline uint32_t ticks_now(void)
{
    return COUNTER_SYST_CVR;
}

/* SysTick counts down; a measured run must stay below 2^24 ticks. */
static inline uint32_t ticks_since(uint32_t start)
{
    return (start - ticks_now()) & COUNTER_MASK;
}

/* Ticks per COUNTER_CALIBRATION_NOPS instructions; prints the calibration. */
uint32_t counter_calibrate(void);

/* Print ticks / count as instructions, with two decimals. */
void counter_write_insns(uint32_t ticks, uint32_t count, uint32_t calibration);

/* One line: `what`, then ticks / count as instructions, then a newline. */
void counter_write_figure(const char *what, uint32_t ticks, uint32_t count, uint32_t calibration);

#endif
