/*
 * The HAL behind the control tick for the instruction count (bench_fw.c).
 * The board's own UART driver and critical sections (hal/stm32f4/uart.c,
 * critical.c) are linked as they are; the rest does the same work as the
 * board drivers (the servo compare value, the cycle counter read) with
 * plain memory in place of the peripherals, so the image runs on any QEMU
 * machine. The encoder reads the count the bench sets from its plant model.
 */
#include <stdint.h>

#include "fw_hal_bench.h"
#include "hal_clock.h"
#include "hal_encoder.h"
#include "hal_halt.h"
#include "hal_reset.h"
#include "hal_servo.h"
#include "semihost.h"

#define SERVO_PERIOD_COUNTS 8400u /* 168 MHz / 20 kHz */

volatile uint16_t bench_encoder_raw;
volatile uint32_t bench_servo_compare;
volatile uint32_t bench_servo_enabled;

/* The UART handler of hal/stm32f4/uart.c (its name: the board's board.mk). */
void BOARD_UART_HANDLER(void);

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

/* The UART never enables its interrupt here: the handler is called outside
 * the timed tick, and sends the whole ring (QEMU's USART always reads TXE
 * set). */
void bench_uart_drain(void)
{
    BOARD_UART_HANDLER();
}

void hal_halt_I(enum hal_halt_reason reason)
{
    semihost_write0("bench_fw: halted\n");
    semihost_exit((uint32_t)reason + 1u);
}

/* No reset flags to read off the chip here (as under QEMU on the board). */
hal_reset_info hal_reset_cause(void)
{
    return (hal_reset_info){0u, 0u};
}
