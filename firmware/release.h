/*
 * Release detection from the encoder: the wing is "at rest" while its
 * position stays within rest_band counts of a reference for rest_ticks in a
 * row; a rest that long arms the detector, and the first position more than
 * release_counts from the reference is the release. The motion began after
 * the last tick still within the band, so the detector also reports how
 * many ticks ago that was: the shadow model catches up by that many steps
 * instead of starting late by the detection delay.
 *
 * Defaults (1 kHz, 16384 counts/rev): band 2 counts (encoder and mount
 * jitter), 100 ms of rest, release at 8 counts = 3.1e-3 rad. From rest at
 * phi = -1.12 rad the wing needs about 5 ms to move 8 counts.
 *
 * Context: control tick (I).
 */
#ifndef FIRMWARE_RELEASE_H
#define FIRMWARE_RELEASE_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint16_t rest_band;      /* counts */
    uint16_t release_counts; /* counts from the rest reference */
    uint32_t rest_ticks;     /* rest needed to arm */
} release_config;

typedef struct {
    release_config cfg;
    int32_t reference;       /* position the rest is measured from */
    uint32_t rest_run;       /* ticks within the band */
    uint32_t since_in_band;  /* ticks since the last one within the band */
    bool primed;
} release_detector;

void release_config_default(release_config *c, uint32_t control_hz);

void release_init_I(release_detector *d, const release_config *c);

/*
 * Feed this tick's position. Returns true on the tick the release is
 * detected (then re-arms only after a new rest); *rest_position is the
 * reference and *onset_ticks how many ticks ago the motion began.
 */
bool release_update_I(release_detector *d, int32_t position, int32_t *rest_position,
                      uint32_t *onset_ticks);

#endif
