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

/* Why bytes were lost (or damaged and dropped) before a received byte. */
enum hal_uart_rx_loss {
    HAL_UART_RX_OVERFLOW = 1u, /* the receive ring was full, or the hardware overran */
    HAL_UART_RX_FRAMING = 2u,  /* a byte without its stop bit */
    HAL_UART_RX_NOISE = 4u,    /* a byte sampled with noise */
};

/* Take one received byte, if one is waiting (returns 1, else 0); *loss is
 * 0, or the HAL_UART_RX_* causes of bytes lost between the previous byte
 * taken and this one. Context: main loop. */
size_t hal_uart_read_byte(uint8_t *byte, uint32_t *loss);

/* Bytes dropped because the receive ring was full, since init. */
uint32_t hal_uart_rx_overflows(void);

#endif
