/*
 * Servo torque laws.
 *
 * off    zero torque: the default and the safe state.
 * step   open loop: +amplitude for duration, then off.
 * chirp  open loop: amplitude sin(phase), frequency sweeping linearly from
 *        f0 to f1 over duration, then off.
 * prbs   open loop: +-amplitude from a 9-bit maximal-length LFSR
 *        (period 511 bits), one bit per bit_ticks, for duration, then off.
 * hold   closed loop, roll angle held at setpoint by feedback
 *        linearisation on the model: the torque that cancels the modelled
 *        aerodynamic and friction moments, leaving phi'' = v, and a PID
 *        on that double integrator with a triple pole at -w:
 *          u = I_w (v - Q C_l(x_hat) + b phidot_hat) - u_effects,
 *          v = -3 w^2 e - 3 w phidot_hat - w^3 integral(e),
 *          e = phi_hat - setpoint,
 *        saturated to +-torque_limit. With the model right the error
 *        decays as (1 + w t + (w t)^2 / 2) e^{-w t}. The integral is there
 *        because the model is never exactly right: a moment error dM
 *        would leave e = dM / (3 I_w w^2) (more, through the estimate's
 *        rate bias, estimator.h) with a PD law; the integral removes it.
 *        It is frozen while the torque is saturated (no wind-up).
 *
 * An open-loop profile ends in off: an identification run cannot leave the
 * motor driven. Context: control tick (T), except servo_init (any, not
 * concurrently with the tick).
 */
#ifndef FIRMWARE_SERVO_H
#define FIRMWARE_SERVO_H

#include <stdbool.h>
#include <stdint.h>

#include "model.h"

typedef enum {
    SERVO_OFF = 0,
    SERVO_STEP = 1,
    SERVO_CHIRP = 2,
    SERVO_PRBS = 3,
    SERVO_HOLD = 4,
} servo_mode;

typedef struct {
    servo_mode mode;
    float amplitude_Nm;   /* step, chirp, prbs */
    float duration_s;     /* step, chirp, prbs */
    float f0_hz, f1_hz;   /* chirp */
    uint32_t bit_ticks;   /* prbs */
    float setpoint_rad;   /* hold */
    float bandwidth_radps;/* hold: w */
} servo_command;

typedef struct {
    servo_command cmd;
    float dt;
    float torque_limit_Nm;  /* |u| never exceeds it */
    float full_scale_Nm;    /* torque at HAL_SERVO_DUTY_MAX */
    uint32_t ticks;         /* since the mode started */
    float phase;            /* chirp, wrapped to [-pi, pi) */
    float integral;         /* hold: integral of the angle error, rad s */
    uint16_t lfsr;          /* prbs */
    bool saturated;         /* the last command hit the limit */
} servo;

void servo_init(servo *s, float dt, float torque_limit_Nm, float full_scale_Nm);

/* Switch to cmd (checked by the caller) from the next tick on. */
void servo_start_T(servo *s, const servo_command *cmd);

/* Off now. */
void servo_stop_T(servo *s);

/* This tick's torque, N m, given the estimate est (for hold). */
float servo_torque_T(servo *s, const model_state *est);

/* Torque to signed duty, clamped to +-HAL_SERVO_DUTY_MAX. */
int32_t servo_duty(const servo *s, float torque_Nm);

#endif
