/*
 * One request at a time from the main loop to the control tick, shared by
 * both board applications. Main fills the request and bumps `posted`
 * (release); the tick sees posted != acked (acquire), acts, and sets
 * acked (release) once it is done with the request, which main reads
 * (acquire) before it writes the next. Each counter has one writer.
 */
#ifndef FIRMWARE_MAILBOX_H
#define FIRMWARE_MAILBOX_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "hal.h"

typedef struct {
    _Atomic uint32_t posted; /* main */
    _Atomic uint32_t acked;  /* tick */
} mailbox;

/* The tick has not acknowledged the last request yet. Context: main. */
static inline bool mailbox_pending(const mailbox *m)
{
    const uint32_t ack = atomic_load_explicit(&m->acked, memory_order_acquire);
    return ack != atomic_load_explicit(&m->posted, memory_order_relaxed);
}

/* Copy request (size bytes) into the slot the tick reads and post it.
 * Context: main. */
static inline void mailbox_post(mailbox *m, void *slot, const void *request, size_t size)
{
    const uint32_t saved = hal_critical_enter_I();
    memcpy(slot, request, size);
    const uint32_t seq = atomic_load_explicit(&m->posted, memory_order_relaxed);
    atomic_store_explicit(&m->posted, seq + 1u, memory_order_release);
    hal_critical_exit_I(saved);
}

/* A request is waiting: *seq gets its number for mailbox_ack. The acquire
 * pairs with mailbox_post's release, so the request is complete. Context:
 * the control tick. */
static inline bool mailbox_take(const mailbox *m, uint32_t *seq)
{
    *seq = atomic_load_explicit(&m->posted, memory_order_acquire);
    return *seq != atomic_load_explicit(&m->acked, memory_order_relaxed);
}

/* Done with request seq: main may write the next. Context: the control
 * tick. */
static inline void mailbox_ack(mailbox *m, uint32_t seq)
{
    atomic_store_explicit(&m->acked, seq, memory_order_release);
}

#endif
