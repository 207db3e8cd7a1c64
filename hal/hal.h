/*
 * The whole contract between the control firmware and a chip: plain
 * functions, implemented by hal/stm32f4/ (the board), hal/host/ (fakes for
 * host tests) and hal/replay/ (the emulated board fed from a rig log).
 * Nothing above this boundary touches a register.
 *
 * Errors are negative HAL_E* codes; functions that cannot fail return void.
 * An "I" suffix marks functions that may be called from any interrupt,
 * the HardFault handler included.
 */
#ifndef HAL_HAL_H
#define HAL_HAL_H

#include "hal_clock.h"
#include "hal_critical.h"
#include "hal_encoder.h"
#include "hal_reset.h"
#include "hal_servo.h"
#include "hal_tick.h"
#include "hal_uart.h"
#include "hal_watchdog.h"

#endif
