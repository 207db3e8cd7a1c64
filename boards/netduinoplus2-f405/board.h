/*
 * The Netduino Plus 2's pin and timer map, as constants the STM32F4
 * drivers are built from (the pattern of Zephyr's qdec_stm32: a const
 * configuration apart from a small runtime state, the configuration
 * checked at build time).
 *
 *   encoder   TIM3 (16-bit) encoder mode x4: CH1 PA6, CH2 PA7 (AF2)
 *   servo     TIM1 CH1 PWM on PA8 (AF1), direction PB0, driver enable PB1
 *   telemetry USART1: TX PA9, RX PA10 (AF7)
 *   tick      TIM5 (32-bit) update interrupt
 *
 * The interrupt handlers' names come from board.mk (TICK_IRQ, UART_IRQ),
 * the one place the build and the tests read them: BOARD_TICK_HANDLER,
 * BOARD_UART_HANDLER.
 *
 * Build-time option: BOARD_HSE_HZ (crystal, default 8 MHz).
 */
#ifndef BOARD_H
#define BOARD_H

#include "chip.h"
#include "stack_paint.h"

#if !defined(BOARD_TICK_HANDLER) || !defined(BOARD_UART_HANDLER)
#error "BOARD_TICK_HANDLER and BOARD_UART_HANDLER come from board.mk (chip_flags, hal/hal.mk)"
#endif

#ifndef BOARD_HSE_HZ
#define BOARD_HSE_HZ 8000000u
#endif

#define BOARD_ENCODER_TIM TIM3
#define BOARD_ENCODER_GATE RCC_GATE_TIM3
#define BOARD_ENCODER_PIN_A {GPIOA, 6u, 2u}
#define BOARD_ENCODER_PIN_B {GPIOA, 7u, 2u}
/* Input filter fDTS/32, N = 8 (IC1F = 0xF is the strongest): rejects
 * glitches shorter than ~1.5 us at 168 MHz, far below the ~20 us edge
 * spacing of a 16384-count encoder at 10 rev/s. */
#define BOARD_ENCODER_FILTER 0xFu

#define BOARD_SERVO_TIM TIM1
#define BOARD_SERVO_GATE RCC_GATE_TIM1
#define BOARD_SERVO_PIN_PWM {GPIOA, 8u, 1u}
#define BOARD_SERVO_PIN_DIR {GPIOB, 0u, 0u}
#define BOARD_SERVO_PIN_ENABLE {GPIOB, 1u, 0u}

#define BOARD_UART USART1
#define BOARD_UART_GATE RCC_GATE_USART1
#define BOARD_UART_IRQ IRQ_USART1
#define BOARD_UART_PIN_TX {GPIOA, 9u, 7u}
#define BOARD_UART_PIN_RX {GPIOA, 10u, 7u}

#define BOARD_TICK_TIM TIM5
#define BOARD_TICK_GATE RCC_GATE_TIM5
#define BOARD_TICK_IRQ IRQ_TIM5

_Static_assert(BOARD_ENCODER_FILTER <= 0xFu, "ICxF is a 4-bit field");

#endif
