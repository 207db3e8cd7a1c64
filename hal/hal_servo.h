#ifndef HAL_SERVO_H
#define HAL_SERVO_H

#include <stdint.h>

/* Full scale of hal_servo_set_I(): |duty| == HAL_SERVO_DUTY_MAX is 100 %. */
#define HAL_SERVO_DUTY_MAX 32767

/* PWM to the servo driver at pwm_hz (20 kHz by default), output off.
 * Returns HAL_OK or HAL_EINVAL for a frequency the timer cannot make. */
int hal_servo_init(uint32_t pwm_hz);

/* Signed duty: the sign picks the direction pin, the magnitude the PWM
 * compare value. Values beyond +-HAL_SERVO_DUTY_MAX are clamped.
 * Context: control tick (I). */
void hal_servo_set_I(int32_t duty);

/* Zero torque now: compare value 0 and the driver disabled. Safe from
 * any context, the fault handlers included (I). */
void hal_servo_off_I(void);

#endif
