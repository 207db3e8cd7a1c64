/*
 * The servo laws of the FPU-less image, in fixed point: firmware/servo.h's
 * modes with the same meaning, from a command prepared in main
 * (servo_q_command_make: the float servo_command the parser gave, its
 * values converted once).
 *
 * off, step, chirp, prbs as servo.h: the open-loop profiles end in off
 * after their duration (whole ticks, ceil(duration / dt)). The chirp's
 * phase advances by 2 pi f dt with f sweeping linearly from f0 to f1, in
 * Q3.28 wrapped to [-pi, pi), and u = amplitude sin(phase) (qmath.h's
 * sine); prbs shares servo.h's register.
 *
 * hold: the M4F's feedback-linearising hold (firmware/servo.c) with the Q
 * model, on the estimate (estimator_q.h): cancel the model's aerodynamic
 * moment at the estimate, bearing friction and added effects, then place
 * a triple pole at -w with PD plus integral:
 *   v = -3 w^2 e - 3 w phidot - w^3 int e dt,   e = phi - setpoint
 *   u = I_w (v - Q C_l + b phidot) - effects(phi, phidot)
 * The integral grows only while u is not saturated (no wind-up).
 *
 * Every mode's torque is saturated to +-limit (`saturated` says when).
 *
 *   angle Q3.28 rad, rate Q7.24 rad/s, torque Q7.24 N m, C_l Q2.29,
 *   integral Q3.28 rad s, duty Q0
 *
 * Context: control tick (I), except servo_q_command_make, servo_q_hold_make
 * and servo_q_duty_scale_make (main, floating point: load time).
 */
#ifndef FIRMWARE_FIXED_SERVO_Q_H
#define FIRMWARE_FIXED_SERVO_Q_H

#include <stdbool.h>
#include <stdint.h>

#include "fixed/model_q.h"
#include "fixed/qformat.h"
#include "servo.h"

typedef struct {
    q31_t setpoint_q28;
    q_scale stiffness; /* angle error Q3.28 -> torque Q7.24: 3 I_w w^2 */
    q_scale damping;   /* rate Q7.24 -> torque Q7.24: I_w (3 w - b) */
    q_scale integral;  /* int e Q3.28 -> torque Q7.24: I_w w^3 */
    q_scale aero;      /* C_l Q2.29 -> torque Q7.24: I_w Q */
    q_scale dt;        /* e Q3.28 -> int e Q3.28: dt */
    q31_t limit_q24;   /* |u| never exceeds it */
} servo_q_hold;

typedef struct {
    servo_mode mode;
    q31_t amplitude_q24;      /* step, chirp, prbs */
    uint32_t duration_ticks;  /* step, chirp, prbs */
    q31_t phase_step_q28;     /* chirp: 2 pi f0 dt */
    q_scale phase_sweep;      /* chirp: tick index -> its extra phase step, Q3.28 */
    uint32_t bit_ticks;       /* prbs */
    servo_q_hold hold;        /* hold; its limit_q24 for every mode */
} servo_q_command;

typedef struct {
    servo_q_command cmd;
    uint32_t ticks;           /* since the mode started */
    q31_t phase_q28;          /* chirp */
    q31_t integral_q28;       /* hold */
    uint16_t lfsr;            /* prbs */
    bool saturated;           /* the last torque hit the limit */
} servo_q;

/* The hold law for a setpoint, bandwidth w, the parameter set p (its rig:
 * I_w, Q, b), control step dt and torque limit. Returns 0, or
 * MODEL_Q_ERANGE when a value does not fit its format (a setpoint beyond
 * +-8 rad, a limit beyond 128 N m, ...). */
int servo_q_hold_make(double setpoint_rad, double bandwidth_radps, const model_params *p,
                      double dt_s, double torque_limit_Nm, servo_q_hold *h);

/* The parsed command c (any mode) for the set p at step dt_s and torque
 * limit. Returns 0 or MODEL_Q_ERANGE (a value outside its format). */
int servo_q_command_make(const servo_command *c, const model_params *p, double dt_s,
                         double torque_limit_Nm, servo_q_command *q);

/* Run cmd from this tick on (a hold's integral from zero). */
void servo_q_start_T(servo_q *s, const servo_q_command *cmd);

/* Off now. */
void servo_q_stop_T(servo_q *s);

/* This tick's torque, Q7.24 N m, saturated; est is the estimate (hold). A
 * profile past its duration stops the servo (off, torque 0). */
q31_t servo_q_torque_T(servo_q *s, const model_q_state *est);

/* The hold law alone: this tick's torque at the estimated angle and rate
 * with the model's C_l there and the effects' torque; *integral_q28 (0 at
 * the start of a hold) advances by e dt unless the limit cut u
 * (*saturated). */
q31_t servo_q_hold_torque_I(const servo_q_hold *h, q31_t phi_q28, q31_t rate_q24, q31_t cl_q29,
                            q31_t effects_q24, q31_t *integral_q28, bool *saturated);

/* The scale from torque Q7.24 to the signed duty of hal_servo_set_I:
 * HAL_SERVO_DUTY_MAX at full_scale_Nm. Returns 0 or MODEL_Q_ERANGE. */
int servo_q_duty_scale_make(double full_scale_Nm, q_scale *duty_per_Nm);

/* Torque to duty, clamped to +-HAL_SERVO_DUTY_MAX. */
int32_t servo_q_duty_I(q31_t torque_q24, q_scale duty_per_Nm);

#endif
