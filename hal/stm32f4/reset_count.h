/*
 * The restart count of hal_reset_cause(), kept in RAM that startup neither
 * copies nor zeroes (.noinit): it survives a system reset and holds garbage
 * after a power-on. Pure, no register access, so that the host tests run
 * it as the board does.
 */
#ifndef HAL_STM32F4_RESET_COUNT_H
#define HAL_STM32F4_RESET_COUNT_H

#include <stdint.h>

typedef struct {
    uint32_t magic;
    uint32_t restarts;
    uint32_t check; /* ~restarts: garbage rarely matches both */
} reset_record;

/* Count a restart with HAL_RESET_* flags into rec and return the restarts
 * since power-on: 0 after a power-on or brown-out, or when rec is not a
 * record (first boot, RAM lost); else one more than the record held
 * (saturating). rec is left a valid record. */
uint32_t reset_count_restart(reset_record *rec, uint32_t flags);

#endif
