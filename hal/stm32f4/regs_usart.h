/* USART (RM0090 section 30.6). */
#ifndef HAL_STM32F4_REGS_USART_H
#define HAL_STM32F4_REGS_USART_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    volatile uint32_t SR;
    volatile uint32_t DR;
    volatile uint32_t BRR;
    volatile uint32_t CR1;
    volatile uint32_t CR2;
    volatile uint32_t CR3;
    volatile uint32_t GTPR;
} usart_regs;
_Static_assert(offsetof(usart_regs, DR) == 0x04, "USART DR");
_Static_assert(offsetof(usart_regs, CR1) == 0x0C, "USART CR1");
_Static_assert(offsetof(usart_regs, GTPR) == 0x18, "USART GTPR");

#define USART1 ((usart_regs *)0x40011000u)

#define USART_SR_FE (1u << 1)
#define USART_SR_NF (1u << 2)
#define USART_SR_ORE (1u << 3)
#define USART_SR_RXNE (1u << 5)
#define USART_SR_TC (1u << 6)
#define USART_SR_TXE (1u << 7)
#define USART_CR1_RE (1u << 2)
#define USART_CR1_TE (1u << 3)
#define USART_CR1_RXNEIE (1u << 5)
#define USART_CR1_TXEIE (1u << 7)
#define USART_CR1_UE (1u << 13)

#endif
