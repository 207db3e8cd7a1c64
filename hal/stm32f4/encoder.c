/*
 * Quadrature encoder on a 16-bit timer in encoder mode 3 (x4: both edges of
 * both channels; RM0090 18.3.12). The counter wraps at 2^16; the firmware
 * unwraps it.
 */
#include "hal_encoder.h"

#include "board.h"
#include "hal_errors.h"

typedef struct {
    tim_regs *tim;
    rcc_gate gate;
    board_pin pin_a;
    board_pin pin_b;
    uint32_t filter;
} encoder_config;

static const encoder_config config = {
    .tim = BOARD_ENCODER_TIM,
    .gate = BOARD_ENCODER_GATE,
    .pin_a = BOARD_ENCODER_PIN_A,
    .pin_b = BOARD_ENCODER_PIN_B,
    .filter = BOARD_ENCODER_FILTER,
};

int hal_encoder_init(void)
{
    rcc_enable(config.gate);
    board_pin_alternate(config.pin_a, GPIO_PULL_UP);
    board_pin_alternate(config.pin_b, GPIO_PULL_UP);
    tim_regs *tim = config.tim;
    tim->CR1 = 0;
    tim->CCMR1 = TIM_CCMR1_CC1S_TI1 | TIM_CCMR1_CC2S_TI2 |
                 (config.filter << TIM_CCMR1_IC1F_SHIFT) | (config.filter << TIM_CCMR1_IC2F_SHIFT);
    tim->CCER = 0; /* both inputs non-inverted */
    tim->SMCR = TIM_SMCR_SMS_ENCODER3;
    tim->PSC = 0;
    tim->ARR = 0xFFFFu;
    tim->EGR = TIM_EGR_UG;
    tim->CNT = 0;
    tim->CR1 = TIM_CR1_CEN;
    return HAL_OK;
}

uint16_t hal_encoder_count_I(void)
{
    return (uint16_t)config.tim->CNT;
}
