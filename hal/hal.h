/*
 * The whole contract between the control firmware and a chip: plain
 * functions, implemented by hal/cortex-m/ (the core) with a chip's drivers
 * (hal/stm32f4/, hal/stm32f2/) on a board's pin map (boards/NAME/),
 * hal/host/ (fakes for host tests) and hal/replay/ (the emulated board fed
 * from a rig log). Nothing above this boundary touches a register.
 *
 * Errors are negative HAL_E* codes; functions that cannot fail return void.
 *
 * A suffix says where a function may run, for the whole tree:
 *   _I  safe in any interrupt, the HardFault handler included: bounded,
 *       never waits, and touches only its arguments, or shared state
 *       atomically or under hal_critical_enter_I (hal_servo_off_I,
 *       crc32_I, tlm_encode_record_I).
 *   _T  a step of the control tick on state the tick owns: bounded, no
 *       validation, no double arithmetic; called from the tick, or from
 *       main while the tick is stopped (servo_start_T, predictor_flush_T).
 *   none: main (or the context its comment names), e.g. encoder_init.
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
