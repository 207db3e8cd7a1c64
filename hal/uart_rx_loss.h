/*
 * Where received bytes were lost, for both UART drivers (hal/stm32f4/uart.c
 * and the host fake): a loss is noted at the ring index of the byte that
 * will be stored after it (a full ring, a hardware overrun, a byte with a
 * framing or noise error, which is not stored). Losses that come before
 * the reader has passed the last one merge into one range: every byte in
 * it is reported as following a loss, which over-reports (a line between
 * two losses is discarded too) but never lets a damaged line through.
 * Header-only: the interrupt side must inline into the handler.
 */
#ifndef HAL_UART_RX_LOSS_H
#define HAL_UART_RX_LOSS_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint32_t from, to; /* ring indices, inclusive */
    uint32_t causes;   /* HAL_UART_RX_* bits */
    bool pending;
} uart_rx_loss;

/* Context: the receive interrupt (or with it masked). */
static inline void uart_rx_loss_note(volatile uart_rx_loss *l, uint32_t head, uint32_t cause)
{
    if (!l->pending) {
        l->from = head;
        l->causes = 0u;
        l->pending = true;
    }
    l->to = head;
    l->causes |= cause;
}

/* The causes to report with the byte at ring index i (0: none); the range
 * ends with its last byte. Context: main loop, with the receive interrupt
 * masked. */
static inline uint32_t uart_rx_loss_take(volatile uart_rx_loss *l, uint32_t i)
{
    if (!l->pending || i - l->from > l->to - l->from) {
        return 0u;
    }
    const uint32_t causes = l->causes;
    if (i == l->to) {
        l->pending = false;
    }
    return causes;
}

#endif
