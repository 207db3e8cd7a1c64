/* GPIO configuration for the pins of board.h. Context: init (main), except
 * board_pin_write_I. */
#include "chip.h"

static void set_field2(volatile uint32_t *reg, uint32_t pin, uint32_t value)
{
    *reg = (*reg & ~(0x3u << (2u * pin))) | (value << (2u * pin));
}

void board_pin_alternate(board_pin pin, uint32_t pull)
{
    rcc_enable_gpio(pin.port);
    volatile uint32_t *afr = &pin.port->AFR[pin.pin >> 3];
    const uint32_t shift = 4u * (pin.pin & 7u);
    *afr = (*afr & ~(0xFu << shift)) | ((uint32_t)pin.af << shift);
    set_field2(&pin.port->OSPEEDR, pin.pin, GPIO_SPEED_HIGH);
    set_field2(&pin.port->PUPDR, pin.pin, pull);
    pin.port->OTYPER &= ~(1u << pin.pin);
    set_field2(&pin.port->MODER, pin.pin, GPIO_MODE_AF);
}

void board_pin_output(board_pin pin, int level)
{
    rcc_enable_gpio(pin.port);
    board_pin_write_I(pin, level);
    pin.port->OTYPER &= ~(1u << pin.pin);
    set_field2(&pin.port->MODER, pin.pin, GPIO_MODE_OUTPUT);
}

void board_pin_write_I(board_pin pin, int level)
{
    pin.port->BSRR = level ? (1u << pin.pin) : (1u << (pin.pin + 16u));
}
