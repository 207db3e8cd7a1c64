/* The tick's record ring on its own: order, full, and the free-running
 * indices across their wrap. */
#include "harness.h"
#include "tick_ring.h"

static tick_ring ring;

static bool push(uint32_t tick)
{
    tick_record *r = tick_ring_claim_T(&ring);
    if (r == NULL) {
        return false;
    }
    r->tlm.tick = tick;
    tick_ring_publish_T(&ring);
    return true;
}

/* -1 when empty. */
static long pop(void)
{
    tick_record *r = tick_ring_oldest(&ring);
    if (r == NULL) {
        return -1;
    }
    const long tick = (long)r->tlm.tick;
    tick_ring_release(&ring);
    return tick;
}

static void test_order_and_full(void)
{
    tick_ring_init(&ring);
    CHECK(pop() == -1);
    bool all = true;
    for (uint32_t k = 0u; k < TICK_RING_SIZE; ++k) {
        all &= push(k);
    }
    CHECK(all);
    CHECK(!push(99u)); /* full: refused, nothing overwritten */
    CHECK(pop() == 0);
    CHECK(push(100u)); /* one slot back */
    CHECK(!push(101u));
    bool in_order = true;
    for (uint32_t k = 1u; k < TICK_RING_SIZE; ++k) {
        in_order &= pop() == (long)k;
    }
    CHECK(in_order);
    CHECK(pop() == 100);
    CHECK(pop() == -1);
}

/* The counts wrap at 2^32 with nothing lost or repeated. */
static void test_index_wrap(void)
{
    tick_ring_init(&ring);
    atomic_store(&ring.head, UINT32_MAX - 5u);
    atomic_store(&ring.tail, UINT32_MAX - 5u);
    bool ok = true;
    uint32_t next = 0u;
    for (uint32_t k = 0u; k < 40u; ++k) {
        ok &= push(k);
        if (k % 3u == 2u) {
            ok &= pop() == (long)next++;
            ok &= pop() == (long)next++;
        }
    }
    while (next < 40u) {
        ok &= pop() == (long)next++;
    }
    CHECK(ok);
    CHECK(pop() == -1);
    CHECK(atomic_load(&ring.head) == 34u);
}

int main(void)
{
    RUN_TEST(test_order_and_full);
    RUN_TEST(test_index_wrap);
    return harness_finish("test_fw_tick_ring");
}
