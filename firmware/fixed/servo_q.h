/*
 * The servo law of the FPU-less image, in fixed point: off, or hold - a
 * PD law on the tracked angle and rate with the double pole of the
 * double integrator I_w phi'' = u at -w:
 *   u = -I_w (w^2 (phi - setpoint) + 2 w phidot),  saturated to +-limit.
 * It neither cancels the aerodynamic moment nor integrates the error, as
 * the M4F's feedback-linearising hold does (firmware/servo.h): a moment M
 * at the setpoint leaves an error M / (I_w w^2), and the aerodynamic
 * stiffness moves the poles (both say so in the README).
 *
 *   angle Q3.28 rad, rate Q7.24 rad/s, torque Q7.24 N m, duty Q0
 *
 * Context: control tick (I), except servo_q_hold_make and
 * servo_q_duty_scale_make (main, floating point: load time).
 */
#ifndef FIRMWARE_FIXED_SERVO_Q_H
#define FIRMWARE_FIXED_SERVO_Q_H

#include <stdbool.h>
#include <stdint.h>

#include "fixed/qformat.h"

typedef struct {
    q31_t setpoint_q28;
    q_scale stiffness; /* angle error Q3.28 -> torque Q7.24: I_w w^2 */
    q_scale damping;   /* rate Q7.24 -> torque Q7.24: 2 I_w w */
    q31_t limit_q24;   /* |u| never exceeds it */
} servo_q_hold;

/* The hold law for a setpoint, bandwidth w, inertia I_w and torque limit.
 * Returns 0, or MODEL_Q_ERANGE when a value does not fit its format (a
 * setpoint beyond +-8 rad, a limit beyond 128 N m, ...). */
int servo_q_hold_make(double setpoint_rad, double bandwidth_radps, double inertia_kgm2,
                      double torque_limit_Nm, servo_q_hold *h);

/* This tick's torque, Q7.24 N m; *saturated when the limit cut it. */
q31_t servo_q_hold_torque_I(const servo_q_hold *h, q31_t phi_q28, q31_t rate_q24,
                            bool *saturated);

/* The scale from torque Q7.24 to the signed duty of hal_servo_set_I:
 * HAL_SERVO_DUTY_MAX at full_scale_Nm. Returns 0 or MODEL_Q_ERANGE. */
int servo_q_duty_scale_make(double full_scale_Nm, q_scale *duty_per_Nm);

/* Torque to duty, clamped to +-HAL_SERVO_DUTY_MAX. */
int32_t servo_q_duty_I(q31_t torque_q24, q_scale duty_per_Nm);

#endif
