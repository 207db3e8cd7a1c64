/* The bus and timer clocks hal_clock_init() left running, for the drivers
 * that derive prescalers from them. Context: any, after hal_clock_init(). */
#ifndef HAL_STM32F4_CLOCK_TREE_H
#define HAL_STM32F4_CLOCK_TREE_H

#include <stdint.h>

#include "chip.h"

/* Peripheral clock of bus (PCLK1 or PCLK2), Hz. */
uint32_t board_bus_hz(board_bus bus);

/* Input clock of the timers on bus: twice PCLK when the APB prescaler is
 * not 1 (RM0090 7.2), or STM32_EMULATED_TIMER_HZ under an emulator. */
uint32_t board_timer_hz(board_bus bus);

#endif
