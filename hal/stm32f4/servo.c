/*
 * Servo driver command: PWM on TIM1 CH1 (edge-aligned, mode 1, preloaded so
 * a new compare value starts on a period boundary), direction on a GPIO,
 * and a driver-enable GPIO that is low whenever the servo is off.
 */
#include "hal_servo.h"

#include "board.h"
#include "hal_errors.h"
#include "clock_tree.h"

/* Fewest timer counts per PWM period: below 7 bits of duty resolution the
 * torque command is too coarse to be worth running. */
#define MIN_PERIOD_COUNTS 128u

typedef struct {
    tim_regs *tim;
    rcc_gate gate;
    board_pin pwm;
    board_pin direction;
    board_pin enable;
} servo_config;

static const servo_config config = {
    .tim = BOARD_SERVO_TIM,
    .gate = BOARD_SERVO_GATE,
    .pwm = BOARD_SERVO_PIN_PWM,
    .direction = BOARD_SERVO_PIN_DIR,
    .enable = BOARD_SERVO_PIN_ENABLE,
};

/* Timer counts per PWM period; written once by hal_servo_init before the
 * tick starts, read by the tick. */
static uint32_t period_counts;
static bool driving_negative; /* the direction pin's state; written by the tick */

int hal_servo_init(uint32_t pwm_hz)
{
    board_pin_output(config.enable, 0);
    board_pin_output(config.direction, 0);
    driving_negative = false;
    const uint32_t timer_hz = board_timer_hz(config.gate.bus);
    if (pwm_hz == 0u || timer_hz / pwm_hz < MIN_PERIOD_COUNTS || timer_hz / pwm_hz > 65536u) {
        return HAL_EINVAL;
    }
    period_counts = timer_hz / pwm_hz;
    rcc_enable(config.gate);
    tim_regs *tim = config.tim;
    tim->CR1 = 0;
    tim->PSC = 0;
    tim->ARR = period_counts - 1u;
    tim->CCR[0] = 0;
    tim->CCMR1 = TIM_CCMR1_OC1M_PWM1 | TIM_CCMR1_OC1PE;
    tim->CCER = TIM_CCER_CC1E;
    tim->BDTR = TIM_BDTR_MOE;
    tim->EGR = TIM_EGR_UG;
    tim->CR1 = TIM_CR1_ARPE | TIM_CR1_CEN;
    board_pin_alternate(config.pwm, 0u);
    return HAL_OK;
}

void hal_servo_set_I(int32_t duty)
{
    /* Unsigned negation: INT32_MIN has a magnitude too. */
    uint32_t magnitude = duty < 0 ? 0u - (uint32_t)duty : (uint32_t)duty;
    if (magnitude > (uint32_t)HAL_SERVO_DUTY_MAX) {
        magnitude = (uint32_t)HAL_SERVO_DUTY_MAX;
    }
    /* magnitude * period < 2^15 * 2^16: no overflow in 32 bits. */
    const uint32_t compare = magnitude * period_counts / (uint32_t)HAL_SERVO_DUTY_MAX;
    const bool negative = duty < 0;
    tim_regs *tim = config.tim;
    if (negative != driving_negative) {
        /* A reversal: the preloaded compare would drive the old magnitude
         * the new way until the period ends. Zero the active compare now
         * (preload off for that one write); the new one starts with the
         * next period. */
        tim->CCMR1 = TIM_CCMR1_OC1M_PWM1;
        tim->CCR[0] = 0;
        tim->CCMR1 = TIM_CCMR1_OC1M_PWM1 | TIM_CCMR1_OC1PE;
        board_pin_write_I(config.direction, negative);
        driving_negative = negative;
    }
    tim->CCR[0] = compare;
    board_pin_write_I(config.enable, 1);
}

void hal_servo_off_I(void)
{
    config.tim->CCR[0] = 0;
    board_pin_write_I(config.enable, 0);
}
