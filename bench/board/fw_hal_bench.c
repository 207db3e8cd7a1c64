/*
 * The HAL behind the control tick for the instruction count (bench_fw.c):
 * the same work as the board drivers in hal/stm32f4 (the UART ring copy, the
 * servo compare value, the cycle counter read) with plain memory in place of
 * the peripherals, so the image runs on any QEMU machine. The encoder reads
 * the count the bench sets from its plant model.
 */
#include <stddef.h>
#include <stdint.h>

#include "fw_hal_bench.h"
#include "hal_clock.h"
#include "hal_critical.h"
#include "hal_encoder.h"
#include "hal_halt.h"
#include "hal_servo.h"
#include "hal_uart.h"
#include "semihost.h"

#define TX_RING 1024u /* a power of two, as the board's */
#define SERVO_PERIOD_COUNTS 8400u /* 168 MHz / 20 kHz */

volatile uint16_t bench_encoder_raw;
volatile uint32_t bench_servo_compare;
volatile uint32_t bench_servo_enabled;
static struct {
    uint8_t tx[TX_RING];
    uint32_t tx_head;
    uint32_t tx_tail;
} uart;

#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

uint32_t hal_cycles_I(void)
{
    return SYST_CVR;
}

uint16_t hal_encoder_count_I(void)
{
    return bench_encoder_raw;
}

void hal_servo_set_I(int32_t duty)
{
    uint32_t magnitude = duty < 0 ? 0u - (uint32_t)duty : (uint32_t)duty;
    if (magnitude > (uint32_t)HAL_SERVO_DUTY_MAX) {
        magnitude = (uint32_t)HAL_SERVO_DUTY_MAX;
    }
    bench_servo_compare = magnitude * SERVO_PERIOD_COUNTS / (uint32_t)HAL_SERVO_DUTY_MAX;
    bench_servo_enabled = 1u;
}

void hal_servo_off_I(void)
{
    bench_servo_compare = 0u;
    bench_servo_enabled = 0u;
}

/* The board's enqueue; the bytes drain at once (bench_uart_drain). */
size_t hal_uart_write_I(const uint8_t *data, size_t len)
{
    const uint32_t head = uart.tx_head;
    const uint32_t free_bytes = TX_RING - (head - uart.tx_tail);
    const size_t n = len < free_bytes ? len : free_bytes;
    for (size_t i = 0; i < n; ++i) {
        uart.tx[(head + (uint32_t)i) & (TX_RING - 1u)] = data[i];
    }
    __asm volatile("dmb" ::: "memory");
    uart.tx_head = head + (uint32_t)n;
    return n;
}

void bench_uart_drain(void)
{
    uart.tx_tail = uart.tx_head;
}

size_t hal_uart_read(uint8_t *data, size_t cap)
{
    (void)data;
    (void)cap;
    return 0u;
}

uint32_t hal_uart_rx_overflows(void)
{
    return 0u;
}

uint32_t hal_critical_enter_I(void)
{
    uint32_t primask;
    __asm volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
    return primask;
}

void hal_critical_exit_I(uint32_t saved)
{
    __asm volatile("msr primask, %0" ::"r"(saved) : "memory");
}

void hal_halt_I(enum hal_halt_reason reason)
{
    semihost_write("bench_fw: halted\n");
    semihost_exit((int)reason + 1);
}
