#ifndef HAL_UART_H
#define HAL_UART_H

#include <stddef.h>
#include <stdint.h>

/* Telemetry and command port: 8N1 at baud, interrupt-driven both ways
 * through ring buffers. Returns HAL_OK or HAL_EINVAL. */
int hal_uart_init(uint32_t baud);

/* Queue up to len bytes for transmission without blocking; returns how many
 * were queued (the rest did not fit and is the caller's to drop or retry).
 * Context: any, one writer at a time (I). */
size_t hal_uart_write_I(const uint8_t *data, size_t len);

/* Take up to cap received bytes; returns how many. Context: main loop. */
size_t hal_uart_read(uint8_t *data, size_t cap);

/* Bytes dropped because the receive ring was full, since init. */
uint32_t hal_uart_rx_overflows(void);

#endif
