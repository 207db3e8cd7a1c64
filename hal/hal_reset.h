/*
 * Why the chip last restarted, and how many restarts since power-on: for
 * the status and counters replies, so that a watchdog reset (or a storm of
 * them) is seen rather than inferred from a re-zeroed encoder.
 */
#ifndef HAL_RESET_H
#define HAL_RESET_H

#include <stdint.h>

/* Reset flags; a restart may set several (on the STM32F4 every reset pulls
 * the NRST pin, so a power-on or watchdog reset also sets HAL_RESET_PIN). */
#define HAL_RESET_POWER_ON (1u << 0)        /* power-on / power-down */
#define HAL_RESET_BROWN_OUT (1u << 1)       /* supply below the brown-out level */
#define HAL_RESET_WATCHDOG (1u << 2)        /* independent watchdog */
#define HAL_RESET_WINDOW_WATCHDOG (1u << 3)
#define HAL_RESET_SOFTWARE (1u << 4)        /* SYSRESETREQ, e.g. a debugger's reset */
#define HAL_RESET_LOW_POWER (1u << 5)       /* entering a low-power mode not allowed */
#define HAL_RESET_PIN (1u << 6)             /* the NRST pin */

typedef struct {
    uint32_t flags;    /* HAL_RESET_*; 0 when the chip kept none (QEMU) */
    uint32_t restarts; /* since the last power-on or brown-out (0 after one) */
} hal_reset_info;

/* The first call reads the chip's reset flags, clears them (so that the
 * next restart reports its own) and counts this restart in memory that a
 * reset keeps and a power loss does not; later calls return the same.
 * Call it at boot, before the watchdog starts. Context: main. */
hal_reset_info hal_reset_cause(void);

#endif
