/*
 * The quadrature encoder as a 32-bit position: the hardware counter is 16
 * bits and wraps; each control tick takes the signed 16-bit difference from
 * the previous reading, which is right as long as the wing moves less than
 * half the counter range (32767 counts, two revolutions) per tick.
 *
 * A difference larger than the wing can physically make in one period
 * (max_step_counts) is a glitch, not motion: it is rejected and counted, the
 * position holds, and the previous reading stays the reference, so a single
 * corrupted reading costs one sample. A run of rejections means the encoder
 * (or its cable) is no longer believable: the fault latches.
 *
 * Context: the control tick (T), except encoder_init (main, before the
 * tick starts); the struct belongs to the tick alone.
 */
#ifndef FIRMWARE_ENCODER_H
#define FIRMWARE_ENCODER_H

#include <stdbool.h>
#include <stdint.h>

/* Consecutive rejected readings that latch the encoder fault. */
#define ENCODER_FAULT_RUN 8u

typedef struct {
    uint16_t last_raw;       /* reading the position was last advanced from */
    bool primed;             /* last_raw holds a reading */
    int32_t position;        /* counts since the counter's zero */
    uint16_t max_step_counts;/* largest believable change per tick */
    uint32_t jumps;          /* rejected readings since init */
    uint32_t reject_run;     /* rejections in a row */
    bool fault;              /* ENCODER_FAULT_RUN rejections in a row */
} encoder;

/* max_step_counts: from the fastest roll rate the rig can make. */
void encoder_init(encoder *e, uint16_t max_step_counts);

/* Start over at the next reading (a reset), keeping the limit and the
 * count of rejected readings since boot. */
void encoder_restart_T(encoder *e);

/*
 * Take one hardware reading. The first reading sets the position to the
 * reading read as a signed 16-bit number (the counter is zero at phi = 0 and
 * the wing never leaves +-2 revolutions of it). Returns true when the reading
 * was accepted, false when it was rejected as a jump.
 */
bool encoder_update_T(encoder *e, uint16_t raw);

/* Largest believable step for a roll rate and control rate, in counts,
 * clamped to the 16-bit difference range. */
uint16_t encoder_max_step(float max_rate_radps, uint32_t counts_per_rev, uint32_t control_hz);

#endif
