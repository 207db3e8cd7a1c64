/*
 * Release detection from the encoder: the wing is "at rest" while its
 * position stays within rest_band counts of a reference for rest_ticks in a
 * row; a rest that long arms the detector (the wing is held), and the
 * first position more than release_counts from the reference is the
 * release. The detector reports the rest angle and how many ticks the wing
 * has been out of the band; the predictor dates the release more finely.
 *
 * Defaults (1 kHz, 16384 counts/rev): band 2 counts (encoder and mount
 * jitter), 100 ms of rest, release at 8 counts = 3.1e-3 rad reached within
 * 30 ms of leaving the band. Measured on the model's releases
 * (tests/test_fw_predictor.c): detected 3 ms after the motion began from
 * -1.12 rad, 5 ms from -0.5 and from 0.8 rad. The app feeds the detector
 * only while the servo is off: a driven wing is not released.
 *
 * Context: control tick (T).
 */
#ifndef FIRMWARE_RELEASE_H
#define FIRMWARE_RELEASE_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint16_t rest_band;      /* counts */
    uint16_t release_counts; /* counts from the rest reference */
    uint32_t rest_ticks;     /* rest needed to arm */
    uint32_t window_ticks;   /* a release passes release_counts within this
                                many ticks of leaving the band; slower is
                                drift, and a new rest starts there */
} release_config;

typedef struct {
    release_config cfg;
    int32_t reference;       /* position the rest is measured from */
    uint32_t rest_run;       /* ticks within the band */
    uint32_t since_in_band;  /* ticks since the last one within the band */
    bool in_band;            /* the last position was within the band */
    bool settled;            /* at rest since boot, or for rest_ticks */
    bool primed;
} release_detector;

/* The wing is held: at rest since the detector started, or for rest_ticks
 * since it last moved, and still within the band. (Passing through a turn
 * of a swing is not rest.) */
bool release_at_rest_I(const release_detector *d);

void release_config_default(release_config *c, uint32_t control_hz);

void release_init_T(release_detector *d, const release_config *c);

/*
 * Feed this tick's position. Returns true on the tick the release is
 * detected (then re-arms only after a new rest); *rest_position is the
 * reference and *ticks_out how many ticks the wing has been out of the band.
 */
bool release_update_T(release_detector *d, int32_t position, int32_t *rest_position,
                      uint32_t *ticks_out);

#endif
