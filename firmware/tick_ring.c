#include "tick_ring.h"

void tick_ring_init(tick_ring *r)
{
    atomic_store_explicit(&r->head, 0u, memory_order_relaxed);
    atomic_store_explicit(&r->tail, 0u, memory_order_relaxed);
}

tick_record *tick_ring_claim_T(tick_ring *r)
{
    /* Own index: only this side writes it. The acquire on tail: main's
     * reads of the slot it released happened before the tick reuses it. */
    const uint32_t head = atomic_load_explicit(&r->head, memory_order_relaxed);
    const uint32_t tail = atomic_load_explicit(&r->tail, memory_order_acquire);
    if (head - tail >= TICK_RING_SIZE) {
        return NULL;
    }
    return &r->slot[head & (TICK_RING_SIZE - 1u)];
}

void tick_ring_publish_T(tick_ring *r)
{
    const uint32_t head = atomic_load_explicit(&r->head, memory_order_relaxed);
    /* Release: the slot's contents are written before main can see it. */
    atomic_store_explicit(&r->head, head + 1u, memory_order_release);
}

tick_record *tick_ring_oldest(tick_ring *r)
{
    const uint32_t tail = atomic_load_explicit(&r->tail, memory_order_relaxed);
    /* Acquire: pairs with the tick's release of head. */
    const uint32_t head = atomic_load_explicit(&r->head, memory_order_acquire);
    if (head == tail) {
        return NULL;
    }
    return &r->slot[tail & (TICK_RING_SIZE - 1u)];
}

void tick_ring_release(tick_ring *r)
{
    const uint32_t tail = atomic_load_explicit(&r->tail, memory_order_relaxed);
    /* Release: main is done with the slot before the tick may refill it. */
    atomic_store_explicit(&r->tail, tail + 1u, memory_order_release);
}
