/*
 * The tick's records on their way to the main loop: a single-producer,
 * single-consumer ring. The control tick is the only writer of `head` and
 * of the slots from head on; the main loop is the only writer of `tail` and
 * reads (and completes) the slots from tail to head. Each tick fills one
 * slot in place and publishes it by advancing head with release ordering;
 * main reads head with acquire ordering, so a slot it sees is complete, and
 * gives the slot back by advancing tail with release ordering, after which
 * the tick may overwrite it. Each side reads the other's index once per
 * call. Indices count records since init and wrap freely (unsigned
 * difference).
 *
 * A record carries what main needs to run the shadow (shadow.h) and to
 * frame the telemetry: the record the tick measured and decided, the
 * torque applied over the period it closes, and the tick's events.
 */
#ifndef FIRMWARE_TICK_RING_H
#define FIRMWARE_TICK_RING_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdbool.h>
#include <stdint.h>

#include "telemetry.h"

/* Ticks the main loop may fall behind before records are lost: 16 ms at
 * 1 kHz, well beyond the longest main-loop pass (a release's catch-up). */
#define TICK_RING_SIZE 16u
_Static_assert((TICK_RING_SIZE & (TICK_RING_SIZE - 1u)) == 0u, "ring size: power of two");

/* Bits of tick_record.events. */
#define TICK_EVENT_SEND     (1u << 0) /* frame it (the decimation kept this tick) */
#define TICK_EVENT_RELEASE  (1u << 1) /* a release was detected or commanded */
#define TICK_EVENT_RESTART  (1u << 2) /* the estimate restarted (reset, parameter set):
                                         the shadow stops, before any release */
#define TICK_EVENT_GAP      (1u << 3) /* records were lost just before this one */
#define TICK_EVENT_MEASURED (1u << 4) /* this tick's encoder reading was accepted */
#define TICK_EVENT_GAP_FREE (1u << 5) /* GAP: every lost tick was free (no torque, no
                                         release, no restart): only their count matters */

typedef struct {
    tlm_record tlm;     /* the shadow's fields (shadow_update) not yet set */
    float u_prev_Nm;    /* torque applied over the period this tick closes */
    float phi0_rad;     /* RELEASE: the rest angle left (the measured angle if commanded) */
    uint32_t ticks_out; /* RELEASE: ticks out of the rest band, the fallback date */
    uint32_t params_slot; /* the active parameter set: app.params[params_slot] */
    uint32_t lost_ticks;  /* GAP: records lost just before this one */
    uint32_t events;    /* TICK_EVENT_* */
} tick_record;

typedef struct {
    tick_record slot[TICK_RING_SIZE];
    _Atomic uint32_t head; /* records published (tick) */
    _Atomic uint32_t tail; /* records consumed (main) */
} tick_ring;

/* What the ring lost since the tick last queued a record: the next record
 * queued says so (tick_loss_report_T). Written by the tick only. */
typedef struct {
    uint32_t gap_ticks; /* records lost since the last queued (0: none) */
    bool gap_driven;    /* one of them had torque, a release or a restart */
    bool drop_pending;  /* one of them was a frame to send */
} tick_loss;

/* A record the ring could not take (tick_ring_claim_T gave NULL): DRIVEN
 * when it had torque, a release or a restart, SEND when it was a frame.
 * Context: tick. */
static inline void tick_loss_note_T(tick_loss *l, bool driven, bool send)
{
    l->gap_ticks++;
    if (driven) {
        l->gap_driven = true;
    }
    if (send) {
        l->drop_pending = true;
    }
}

/* The record being queued carries the loss and clears it: a frame sent
 * (SEND) gets TLM_FLAG_TLM_DROPPED in *flags when a frame was lost, and
 * *events gets TICK_EVENT_GAP (and _GAP_FREE when no lost tick was
 * driven). Returns the ticks lost (the record's lost_ticks). Context: tick. */
static inline uint32_t tick_loss_report_T(tick_loss *l, bool send, uint32_t *flags,
                                          uint32_t *events)
{
    if (send && l->drop_pending) {
        *flags |= TLM_FLAG_TLM_DROPPED;
        l->drop_pending = false;
    }
    const uint32_t lost = l->gap_ticks;
    if (lost != 0u) {
        *events |= TICK_EVENT_GAP | (l->gap_driven ? 0u : TICK_EVENT_GAP_FREE);
        l->gap_ticks = 0u;
        l->gap_driven = false;
    }
    return lost;
}

/* Empty. Context: any, while neither side runs. */
void tick_ring_init(tick_ring *r);

/* The slot to fill, or NULL when the ring is full. Context: tick. */
tick_record *tick_ring_claim_T(tick_ring *r);

/* Publish the slot tick_ring_claim_T gave. Context: tick. */
void tick_ring_publish_T(tick_ring *r);

/* The oldest published record, or NULL if none; main may complete it in
 * place until tick_ring_release. Context: main loop. */
tick_record *tick_ring_oldest(tick_ring *r);

/* Give the oldest record's slot back to the tick. Context: main loop. */
void tick_ring_release(tick_ring *r);

#endif
