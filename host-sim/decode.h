/*
 * rollsim decode's core, apart from its command line so that the property
 * test and the fuzz target drive the same code: telemetry bytes in, in one
 * pass, and rig-log CSVs out, one per regular stretch of the capture.
 */
#ifndef HOST_SIM_DECODE_H
#define HOST_SIM_DECODE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "telemetry.h"

/* Frames kept to look back from a release to the wing's last still frame:
 * longer than the release detector's 30 ms window at 1 kHz. */
#define DECODE_RECENT 64u

typedef struct {
    unsigned long long records;   /* valid telemetry frames kept */
    unsigned long long replies;
    unsigned long long resyncs;   /* invalid frames of any kind */
    unsigned long long crc_failures;
    unsigned long long dropped;   /* missing seq numbers */
    unsigned long long duplicated;/* seq not above the last one */
    unsigned long long unusable;  /* a zero control period or a non-finite torque */
    unsigned defects_shown;
} decode_stats;

typedef struct {
    const char *name;         /* for defect messages; NULL: print none */
    FILE *replies;            /* where command replies are printed, or NULL */
    tlm_stream s;
    decode_stats st;
    tlm_record *rec;          /* the kept frames, in order */
    size_t n, cap;
    bool have_seq;
    uint32_t last_seq;        /* of the last valid frame, kept or not */
    bool out_of_memory;
} decode_capture;

/* A regular stretch of rec[first, first + n): one period, one tick step. */
typedef struct {
    size_t first, n;
    uint32_t decimation;      /* ticks between rows (1 for a single row) */
    uint16_t period_us;
} decode_segment;

void decode_init(decode_capture *c, const char *name, FILE *replies);
void decode_feed(decode_capture *c, const uint8_t *data, size_t len);
/* The end of the input: a frame cut there counts as a resync. */
void decode_finish(decode_capture *c);
void decode_free(decode_capture *c);

/*
 * The part of the capture to write: everything, or with from_release the
 * first release, from the wing's last still frame before the board flagged
 * it up to the next release. *first, *n; false when no release is flagged.
 */
bool decode_select(const decode_capture *c, bool from_release, size_t *first, size_t *n);

/* Cut rec[first, first + n) at every discontinuity (the period changes,
 * the tick step changes, the tick stands still or goes back; a wrap of the
 * 32-bit tick is no discontinuity) into at most max segments; returns how
 * many there are (it may exceed max: only max are filled). */
size_t decode_split(const decode_capture *c, size_t first, size_t n, decode_segment *seg,
                    size_t max);

/* One segment as a rig log (t_s = 0 at its first row); part/parts go into
 * the metadata. Returns ferror(out). */
int decode_write(FILE *out, const decode_capture *c, const decode_segment *seg, const char *source,
                 size_t part, size_t parts);

#endif
