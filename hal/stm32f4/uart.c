/*
 * USART1, 8N1, interrupt-driven both ways through rings. Each ring has one
 * producer and one consumer (transmit: the single writer and the USART
 * interrupt; receive: the interrupt and the main loop), so the indices need
 * no lock: each side writes only its own index, and the barrier orders the
 * data before the index that publishes it.
 */
#include "hal_uart.h"

#include "board.h"
#include "uart_rx_loss.h"
#include "clock_tree.h"
#include "hal_critical.h"
#include "hal_errors.h"
#include "regs_core.h"

/* Worst baud-rate error accepted, in parts per thousand. The receiver
 * tolerates 3.75 % at 16x oversampling (RM0090 table 143); 2.5 % here leaves
 * the rest to the other end. 921600 baud on the 16 MHz HSI fallback is 2.1 %
 * off (BRR 17) and still passes; on the 84 MHz PLL it is 0.2 %. */
#define MAX_BAUD_ERROR_PERMILLE 25u

typedef struct {
    usart_regs *usart;
    rcc_gate gate;
    uint32_t irq;
    uint32_t priority;
    board_pin tx;
    board_pin rx;
} uart_config;

static const uart_config config = {
    .usart = BOARD_UART,
    .gate = BOARD_UART_GATE,
    .irq = BOARD_UART_IRQ,
    .priority = BOARD_PRIO_UART,
    .tx = BOARD_UART_PIN_TX,
    .rx = BOARD_UART_PIN_RX,
};

typedef struct {
    uint8_t tx[BOARD_UART_TX_RING];
    uint8_t rx[BOARD_UART_RX_RING];
    volatile uint32_t tx_head; /* written by the writer */
    volatile uint32_t tx_tail; /* written by the interrupt */
    volatile uint32_t rx_head; /* written by the interrupt */
    volatile uint32_t rx_tail; /* written by the main loop */
    volatile uint32_t rx_overflows;
    volatile uart_rx_loss rx_loss; /* written by the interrupt, cleared by the main loop */
} uart_state;

static uart_state state;

void BOARD_UART_HANDLER(void);

static void memory_barrier(void)
{
    __asm volatile("dmb" ::: "memory");
}

int hal_uart_init(uint32_t baud)
{
    const uint32_t pclk = board_bus_hz(config.gate.bus);
    if (baud == 0u || baud > pclk / 16u) {
        return HAL_EINVAL;
    }
    /* Oversampling by 16: BRR holds pclk / baud as 12.4 fixed point. */
    const uint32_t brr = (pclk + baud / 2u) / baud;
    const uint32_t actual = pclk / brr;
    const uint32_t error = actual > baud ? actual - baud : baud - actual;
    if ((uint64_t)error * 1000u > (uint64_t)baud * MAX_BAUD_ERROR_PERMILLE) {
        return HAL_EINVAL;
    }
    state.tx_head = state.tx_tail = 0;
    state.rx_head = state.rx_tail = 0;
    state.rx_overflows = 0;
    state.rx_loss.pending = false;
    rcc_enable(config.gate);
    board_pin_alternate(config.tx, 0u);
    board_pin_alternate(config.rx, GPIO_PULL_UP);
    usart_regs *u = config.usart;
    u->CR1 = 0;
    u->CR2 = 0;
    u->CR3 = 0;
    u->BRR = brr;
    u->CR1 = USART_CR1_UE | USART_CR1_TE | USART_CR1_RE | USART_CR1_RXNEIE;
    nvic_enable_irq(config.irq, config.priority);
    return HAL_OK;
}

size_t hal_uart_write_I(const uint8_t *data, size_t len)
{
    const uint32_t head = state.tx_head;
    const uint32_t free_bytes = BOARD_UART_TX_RING - (head - state.tx_tail);
    const size_t n = len < free_bytes ? len : free_bytes;
    for (size_t i = 0; i < n; ++i) {
        state.tx[(head + (uint32_t)i) & (BOARD_UART_TX_RING - 1u)] = data[i];
    }
    memory_barrier();
    state.tx_head = head + (uint32_t)n;
    if (n > 0u) {
        /* The interrupt clears TXEIE when the ring runs dry; set it under the
         * mask so that its read-modify-write cannot undo the interrupt's.
         * Then pend the interrupt by hand: it starts the transfer at once,
         * and an emulator that never raises TXE (QEMU before 8.2) still gets
         * every byte, because the handler sends while TXE reads set. */
        const uint32_t saved = hal_critical_enter_I();
        config.usart->CR1 |= USART_CR1_TXEIE;
        hal_critical_exit_I(saved);
        NVIC->ISPR[config.irq >> 5] = 1u << (config.irq & 31u);
    }
    return n;
}

size_t hal_uart_read_byte(uint8_t *byte, uint32_t *loss)
{
    const uint32_t tail = state.rx_tail;
    if (state.rx_head == tail) {
        return 0u;
    }
    memory_barrier();
    *byte = state.rx[tail & (BOARD_UART_RX_RING - 1u)];
    const uint32_t saved = hal_critical_enter_I();
    *loss = uart_rx_loss_take(&state.rx_loss, tail);
    hal_critical_exit_I(saved);
    memory_barrier();
    state.rx_tail = tail + 1u;
    return 1u;
}

uint32_t hal_uart_rx_overflows(void)
{
    return state.rx_overflows;
}

void board_uart_receive(uint8_t byte)
{
    const uint32_t head = state.rx_head;
    if (head - state.rx_tail < BOARD_UART_RX_RING) {
        state.rx[head & (BOARD_UART_RX_RING - 1u)] = byte;
        memory_barrier();
        state.rx_head = head + 1u;
    } else {
        state.rx_overflows = state.rx_overflows + 1u;
        uart_rx_loss_note(&state.rx_loss, head, HAL_UART_RX_OVERFLOW);
    }
}

bool board_uart_tx_idle_I(void)
{
    return state.tx_head == state.tx_tail && (config.usart->SR & USART_SR_TC) != 0u;
}

void BOARD_UART_HANDLER(void)
{
    usart_regs *u = config.usart;
    const uint32_t sr = u->SR;
    if ((sr & (USART_SR_RXNE | USART_SR_ORE)) != 0u) {
        const uint8_t byte = (uint8_t)u->DR; /* SR then DR also clears ORE, FE, NF */
        if ((sr & (USART_SR_FE | USART_SR_NF)) != 0u) {
            /* A damaged byte is not stored: its line is discarded instead. */
            uart_rx_loss_note(&state.rx_loss, state.rx_head,
                                (sr & USART_SR_FE) != 0u ? HAL_UART_RX_FRAMING : HAL_UART_RX_NOISE);
        } else {
            board_uart_receive(byte);
        }
        if ((sr & USART_SR_ORE) != 0u) {
            uart_rx_loss_note(&state.rx_loss, state.rx_head, HAL_UART_RX_OVERFLOW);
        }
    }
    if ((u->CR1 & USART_CR1_TXEIE) == 0u) {
        return;
    }
    /* The data register is double-buffered: on the chip this sends one or
     * two bytes; under QEMU, where TXE is always set, the whole ring. */
    uint32_t tail = state.tx_tail;
    while ((u->SR & USART_SR_TXE) != 0u && tail != state.tx_head) {
        memory_barrier();
        u->DR = state.tx[tail & (BOARD_UART_TX_RING - 1u)];
        ++tail;
        state.tx_tail = tail;
    }
    if (tail == state.tx_head) {
        u->CR1 &= ~USART_CR1_TXEIE;
    }
}
