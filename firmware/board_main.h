/*
 * What both boards' main share (firmware/main.c, the M4F's;
 * firmware/fixed/main_m3.c, the FPU-less image's): the peripherals'
 * build-time options and the halt on a failed bring-up. Each main keeps
 * its own sequence, written out with its application's calls: one shared
 * sequence would make them calls through pointers, which the stack bound
 * and the M3's soft-float check must each be told about (FW_INDIRECT).
 *
 * Build-time options (defaults in brackets): FW_PWM_HZ [20000],
 * FW_UART_BAUD [921600], FW_WATCHDOG_MS [100].
 */
#ifndef FIRMWARE_BOARD_MAIN_H
#define FIRMWARE_BOARD_MAIN_H

#include "hal_errors.h"
#include "hal_halt.h"

#ifndef FW_PWM_HZ
#define FW_PWM_HZ 20000u
#endif
/* 921600 baud moves 92 kB/s: room for a frame of ~90 bytes every 1 ms. */
#ifndef FW_UART_BAUD
#define FW_UART_BAUD 921600u
#endif
/* Ten missed ticks at 1 kHz: long enough for a slow background pass, short
 * enough that a hung loop stops the servo within a tenth of a second. */
#ifndef FW_WATCHDOG_MS
#define FW_WATCHDOG_MS 100u
#endif

/* A peripheral that did not start halts the board (HAL_HALT_INIT), the
 * servo off. Context: main, at bring-up. */
static inline void board_require(int status)
{
    if (status != HAL_OK) {
        hal_halt_I(HAL_HALT_INIT);
    }
}

#endif
