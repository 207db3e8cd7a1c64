/*
 * The last word on the servo torque, after the servo law and before the
 * PWM: checks that latch a fault (torque zero from the same tick on, until
 * the reset command) and limits that shape the torque while none is latched.
 *
 * Latching checks, each a SAFETY_FAULT_* bit:
 *   LIMIT     the measured roll angle is beyond the mechanical limits while
 *             the servo runs
 *   ENVELOPE  while the servo runs, the model evaluates outside the X_vb
 *             envelope its parameter set was identified on (only when the
 *             set has one): the torque law would act on an extrapolation
 *   STUCK     the encoder has not changed while the model predicted at
 *             least stuck_travel_counts of travel, over stuck_min_ticks or
 *             more: the reading, not the wing, has stopped (servo on or off)
 *   TORQUE    the requested torque is not a finite number
 * With the servo off, a wing beyond the limits or outside the envelope is
 * only reported (telemetry flags): there is no torque to cut, and a rig
 * moved by hand while it is set up must not latch anything.
 * Shaping while healthy: the torque is saturated to +-torque_limit_Nm and
 * its change per tick to slew_Nm_per_s * dt. A cut (a latched fault, or
 * the servo switched off) is never slew-limited: zero at once.
 *
 * Context: control tick (T); the struct belongs to the tick, except
 * safety_init (before the tick runs).
 */
#ifndef FIRMWARE_SAFETY_H
#define FIRMWARE_SAFETY_H

#include <stdbool.h>
#include <stdint.h>

#define SAFETY_FAULT_LIMIT    (1u << 0)
#define SAFETY_FAULT_ENVELOPE (1u << 1)
#define SAFETY_FAULT_STUCK    (1u << 2)
#define SAFETY_FAULT_TORQUE   (1u << 3)

typedef struct {
    float torque_limit_Nm;
    float slew_Nm_per_s;
    float phi_min_rad, phi_max_rad;   /* mechanical limits of the rig */
    float stuck_travel_counts;
    uint32_t stuck_min_ticks;
} safety_config;

/* One tick's observations. */
typedef struct {
    int32_t position;            /* accepted encoder position, counts */
    float phi_rad;               /* the measured roll angle */
    float predicted_rate_radps;  /* where the model predicts motion, its rate; else 0 */
    bool outside_envelope;       /* this tick's evaluation left the envelope */
    bool has_envelope;           /* the active parameter set carries one */
    bool running;                /* the servo law is commanding torque */
} safety_inputs;

typedef struct {
    safety_config cfg;
    float dt;
    float counts_per_rad;
    float torque_Nm;          /* what was applied last tick */
    bool primed;
    int32_t last_position;
    uint32_t still_ticks;     /* ticks since the position last changed */
    float predicted_counts;   /* model travel over those ticks, counts */
    uint32_t faults;          /* latched SAFETY_FAULT_* */
    uint32_t saturated_ticks; /* ticks the torque limit cut the request */
    uint32_t slew_ticks;      /* ticks the slew limit held the torque back */
    uint32_t trips;           /* faults latched since init */
} safety;

/* Defaults for the rig: +-5 N m, 2000 N m/s, +-1.4 rad, 16 counts over at
 * least 10 ticks. */
void safety_config_default(safety_config *c);

void safety_init(safety *s, const safety_config *c, float dt, float counts_per_rad);

/* This tick's latching checks; returns the latched faults (0: healthy). */
uint32_t safety_check_T(safety *s, const safety_inputs *in);

/* The torque to apply for the servo law's request: 0 once a fault is
 * latched or when running is false (servo off), else saturated and
 * slew-limited. A non-finite request latches SAFETY_FAULT_TORQUE. */
float safety_torque_T(safety *s, float requested_Nm, bool running);

/* Clear the latched faults and the stuck-encoder history (the reset
 * command). The counters stay. */
void safety_clear_T(safety *s);

#endif
