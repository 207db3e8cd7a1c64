/*
 * The board's pin and timer map, as constants the drivers are built from
 * (the pattern of Zephyr's qdec_stm32: a const configuration apart from a
 * small runtime state, the configuration checked at build time).
 *
 *   encoder   TIM3 (16-bit) encoder mode x4: CH1 PA6, CH2 PA7 (AF2)
 *   servo     TIM1 CH1 PWM on PA8 (AF1), direction PB0, driver enable PB1
 *   telemetry USART1: TX PA9, RX PA10 (AF7)
 *   tick      TIM5 (32-bit) update interrupt
 *
 * Build-time options: BOARD_HSE_HZ (crystal, default 8 MHz),
 * STM32_EMULATED_TIMER_HZ (the timer input clock of an emulator whose timers
 * ignore the RCC: QEMU's netduinoplus2 runs TIM2..5 at 1 GHz).
 */
#ifndef HAL_STM32F4_BOARD_H
#define HAL_STM32F4_BOARD_H

#include <stdbool.h>
#include <stdint.h>

#include "regs_gpio.h"
#include "regs_tim.h"
#include "regs_usart.h"

typedef struct {
    gpio_regs *port;
    uint8_t pin; /* 0..15 */
    uint8_t af;  /* alternate function 0..15, unused for plain outputs */
} board_pin;

/* Bus a peripheral's clock comes from. */
typedef enum {
    BOARD_BUS_APB1 = 1,
    BOARD_BUS_APB2 = 2,
} board_bus;

#ifndef BOARD_HSE_HZ
#define BOARD_HSE_HZ 8000000u
#endif

/* NVIC priorities (0 is the most urgent). The UART outranks the control
 * tick: its handler moves one byte and returns, and the ring must keep
 * draining while a long tick runs. */
#define BOARD_PRIO_UART 1u
#define BOARD_PRIO_TICK 2u
#define BOARD_PRIO_PENDSV 15u

#define BOARD_ENCODER_TIM TIM3
#define BOARD_ENCODER_BUS BOARD_BUS_APB1
#define BOARD_ENCODER_RCC_BIT (1u << 1) /* APB1ENR TIM3EN */
#define BOARD_ENCODER_PIN_A {GPIOA, 6u, 2u}
#define BOARD_ENCODER_PIN_B {GPIOA, 7u, 2u}
/* Input filter fDTS/32, N = 8 (IC1F = 0xF is the strongest): rejects
 * glitches shorter than ~1.5 us at 168 MHz, far below the ~20 us edge
 * spacing of a 16384-count encoder at 10 rev/s. */
#define BOARD_ENCODER_FILTER 0xFu

#define BOARD_SERVO_TIM TIM1
#define BOARD_SERVO_BUS BOARD_BUS_APB2
#define BOARD_SERVO_RCC_BIT (1u << 0) /* APB2ENR TIM1EN */
#define BOARD_SERVO_PIN_PWM {GPIOA, 8u, 1u}
#define BOARD_SERVO_PIN_DIR {GPIOB, 0u, 0u}
#define BOARD_SERVO_PIN_ENABLE {GPIOB, 1u, 0u}

#define BOARD_UART USART1
#define BOARD_UART_BUS BOARD_BUS_APB2
#define BOARD_UART_RCC_BIT (1u << 4) /* APB2ENR USART1EN */
#define BOARD_UART_IRQ 37u
#define BOARD_UART_PIN_TX {GPIOA, 9u, 7u}
#define BOARD_UART_PIN_RX {GPIOA, 10u, 7u}

#define BOARD_TICK_TIM TIM5
#define BOARD_TICK_BUS BOARD_BUS_APB1
#define BOARD_TICK_RCC_BIT (1u << 3) /* APB1ENR TIM5EN */
#define BOARD_TICK_IRQ 50u

_Static_assert(BOARD_ENCODER_FILTER <= 0xFu, "ICxF is a 4-bit field");
_Static_assert(BOARD_PRIO_UART < BOARD_PRIO_TICK, "the UART must preempt the tick");
_Static_assert(BOARD_PRIO_PENDSV < 16u && BOARD_PRIO_TICK < BOARD_PRIO_PENDSV,
               "4 priority bits, PendSV least urgent");

/* Bytes of the UART rings (powers of two). The transmit ring holds well over
 * one control period of telemetry, so a burst never drops a frame while the
 * line drains at its own pace. */
#ifndef BOARD_UART_TX_RING
#define BOARD_UART_TX_RING 8192u
#endif
#define BOARD_UART_RX_RING 256u
_Static_assert((BOARD_UART_TX_RING & (BOARD_UART_TX_RING - 1u)) == 0u, "TX ring: power of two");
_Static_assert((BOARD_UART_RX_RING & (BOARD_UART_RX_RING - 1u)) == 0u, "RX ring: power of two");

/* A byte into the receive ring, as the USART interrupt puts it there. One
 * producer: the USART interrupt, or an emulator backend feeding recorded
 * commands where the line has no input (hal/replay). Context: that
 * producer's interrupt (I). */
void board_uart_receive(uint8_t byte);

/* The transmit ring is empty and the last byte has left the shift register.
 * Context: any (I). */
bool board_uart_tx_idle_I(void);

/* An emulator backend may define this to pace its recorded inputs by the
 * control tick (hal/replay); the tick interrupt calls it before the handler
 * and skips the handler when it returns false. Undefined on the board (a
 * weak reference: the tick checks for NULL). Context: tick interrupt (T). */
bool board_tick_begin_T(void) __attribute__((weak));

/* Reset paints the free stack with this word; the deepest word no longer
 * holding it marks how much stack the run has used. */
#define BOARD_STACK_PAINT 0x5AC4D3E1u

/* Bytes of the stack region (boards/netduinoplus2-f405/link.ld, _stack_size) written
 * since reset, and the region's size. Context: any (I). */
uint32_t board_stack_used_I(void);
uint32_t board_stack_size_I(void);

/* Configure pin for its alternate function (push-pull, high speed). */
void board_pin_alternate(board_pin pin, uint32_t pull);
/* Configure pin as a push-pull output driven to level first. */
void board_pin_output(board_pin pin, int level);
/* Drive an output pin; atomic (BSRR). Context: any (I). */
void board_pin_write_I(board_pin pin, int level);

#endif
