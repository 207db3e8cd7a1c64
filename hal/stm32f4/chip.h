/*
 * What the STM32F4 drivers give a board's pin map (boards/NAME/board.h)
 * and each other beyond the hal/ headers: pins, the peripherals' clock enables
 * behind one helper, their interrupt numbers, and the hooks of an emulator
 * backend (hal/replay). The STM32F2 has the same registers for all of it
 * (RM0033).
 */
#ifndef HAL_STM32F4_CHIP_H
#define HAL_STM32F4_CHIP_H

#include <stdbool.h>
#include <stdint.h>

#include "regs_core.h"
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

/* A peripheral's clock enable: its bus and its bit in that bus's RCC
 * enable register (RM0090 7.3.13, 7.3.14). */
typedef struct {
    board_bus bus;
    uint32_t bit;
} rcc_gate;

#define RCC_GATE_TIM1 {BOARD_BUS_APB2, 1u << 0}
#define RCC_GATE_TIM3 {BOARD_BUS_APB1, 1u << 1}
#define RCC_GATE_TIM5 {BOARD_BUS_APB1, 1u << 3}
#define RCC_GATE_USART1 {BOARD_BUS_APB2, 1u << 4}

/* Device interrupt numbers (RM0090 table 61, RM0033 table 20). */
#define IRQ_USART1 37u
#define IRQ_TIM5 50u

/* The drivers' own choices. NVIC priorities (0 is the most urgent): the
 * UART outranks the control tick, since its handler moves one byte and
 * returns, and the ring must keep draining while a long tick runs. */
#define BOARD_PRIO_UART 1u
#define BOARD_PRIO_TICK 2u
#define BOARD_PRIO_PENDSV 15u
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

/* Priority bits the STM32F2 and F4 implement: 4 (16 levels, upper nibble). */
#define NVIC_PRIO_BITS 4u

static inline void nvic_enable_irq(uint32_t irq, uint32_t priority)
{
    NVIC->IP[irq] = (uint8_t)(priority << (8u - NVIC_PRIO_BITS));
    NVIC->ICPR[irq >> 5] = 1u << (irq & 31u);
    NVIC->ISER[irq >> 5] = 1u << (irq & 31u);
}

static inline void nvic_disable_irq(uint32_t irq)
{
    NVIC->ICER[irq >> 5] = 1u << (irq & 31u);
    __asm volatile("dsb\n\tisb" ::: "memory");
}

/* Clock the peripheral behind gate, or the GPIO port; its registers may be
 * written on return. Context: init (main). */
void rcc_enable(rcc_gate gate);
void rcc_enable_gpio(const gpio_regs *port);

/* Configure pin for its alternate function (push-pull, high speed). */
void board_pin_alternate(board_pin pin, uint32_t pull);
/* Configure pin as a push-pull output driven to level first. */
void board_pin_output(board_pin pin, int level);
/* Drive an output pin; atomic (BSRR). Context: any (I). */
void board_pin_write_I(board_pin pin, int level);

/* A byte into the receive ring, as the USART interrupt puts it there. One
 * producer: the USART interrupt, or an emulator backend feeding recorded
 * commands where the line has no input (hal/replay). Context: that
 * producer's interrupt. */
void board_uart_receive(uint8_t byte);

/* The transmit ring is empty and the last byte has left the shift register.
 * Context: any (I). */
bool board_uart_tx_idle_I(void);

/* An emulator backend may define this to pace its recorded inputs by the
 * control tick (hal/replay); the tick interrupt calls it before the handler
 * and skips the handler when it returns false. Undefined on the board (a
 * weak reference: the tick checks for NULL). Context: tick interrupt (T). */
bool board_tick_begin_T(void) __attribute__((weak));

#endif
