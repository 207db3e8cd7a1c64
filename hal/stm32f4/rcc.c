/* Peripheral clock enables (RM0090 7.3.10, 7.3.13, 7.3.14). Each enable is
 * read back once before the peripheral is touched: RM0090 2.2.2's erratum
 * (the first access after an enable may be lost). */
#include "chip.h"

#include "regs_rcc.h"

void rcc_enable(rcc_gate gate)
{
    volatile uint32_t *enable = gate.bus == BOARD_BUS_APB1 ? &RCC->APB1ENR : &RCC->APB2ENR;
    *enable |= gate.bit;
    (void)*enable;
}

void rcc_enable_gpio(const gpio_regs *port)
{
    /* Ports are 0x400 apart from GPIOA; AHB1ENR bit n enables port n. */
    const uint32_t index = ((uint32_t)(uintptr_t)port - (uint32_t)(uintptr_t)GPIOA) / 0x400u;
    RCC->AHB1ENR |= 1u << index;
    (void)RCC->AHB1ENR;
}
