/*
 * Test-side controls of the host fake HAL (hal_fake.c): what the firmware
 * reads is scripted here, what it writes is recorded here, and faults are
 * injected here. Host only (single-threaded: a "tick" is a plain call).
 */
#ifndef HAL_HOST_HAL_FAKE_H
#define HAL_HOST_HAL_FAKE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal.h"

/* Everything back to power-up: counter 0, no output, no faults, no
 * recorded bytes, unlimited UART transmit room. */
void hal_fake_reset(void);

/* ---- encoder */
/* The hardware counter the next reading returns. */
void hal_fake_encoder_set(uint16_t raw);
/* Set from a 32-bit position, wrapped to 16 bits as the timer does. */
void hal_fake_encoder_set_position(int32_t counts);
/* Fault: readings freeze at the current value while stuck. */
void hal_fake_encoder_stuck(bool stuck);
/* Fault: the next reading only is off by `counts` (a glitch). */
void hal_fake_encoder_glitch(int32_t counts);
uint32_t hal_fake_encoder_reads(void);

/* ---- servo */
int32_t hal_fake_servo_duty(void);   /* last duty set, 0 after off */
bool hal_fake_servo_enabled(void);   /* false after hal_servo_off_I */
uint32_t hal_fake_servo_pwm_hz(void);

/* ---- UART */
/* Received bytes the firmware will read. Returns how many fit (the fake's
 * receive ring holds HAL_FAKE_RX_CAP; the rest count as overflows). */
#define HAL_FAKE_RX_CAP 4096u
size_t hal_fake_uart_inject(const uint8_t *data, size_t len);
size_t hal_fake_uart_inject_str(const char *s);
/* A byte received with a framing or noise error (HAL_UART_RX_FRAMING or
 * _NOISE): the driver drops it; the next byte injected follows the loss. */
void hal_fake_uart_inject_damaged(uint32_t cause);
/* Transmit room: at most `room` bytes accepted until the next drain;
 * SIZE_MAX (the default) for unlimited. */
void hal_fake_uart_tx_room(size_t room);
/* Everything transmitted since the reset (or the last take). */
const uint8_t *hal_fake_uart_tx(size_t *len);
void hal_fake_uart_tx_clear(void);
/* Let the transmitter empty its ring: the room is back to its limit. */
void hal_fake_uart_drain(void);

/* ---- clock, cycles, tick, watchdog, critical sections */
void hal_fake_clock_fallback(bool fell_back);
/* Each hal_cycles_I() call advances the counter by this much (default 1). */
void hal_fake_cycles_per_call(uint32_t cycles);
void hal_fake_cycles_advance(uint32_t cycles);
/* Call the handler given to hal_tick_start, once. */
void hal_fake_tick_fire(void);
uint32_t hal_fake_tick_rate(void);
uint32_t hal_fake_watchdog_refreshes(void);
/* What hal_reset_cause() reports (HAL_RESET_* flags; 0 and 0, as in QEMU,
 * after hal_fake_reset). */
void hal_fake_set_reset_cause(uint32_t flags, uint32_t restarts);
/* Depth of hal_critical_enter_I nesting now (0 when balanced) and the
 * most ever reached. */
int hal_fake_critical_depth(void);
int hal_fake_critical_max_depth(void);

#endif
