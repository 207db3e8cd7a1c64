/*
 * The release hashes on the host, printed exactly as the Cortex-M3 and M0
 * bench images print them (tests/test_fixed_m3.sh compares them).
 */
#include <stdio.h>

#include "release_hash.h"

static model_q_state state;
static model_q_geometry geometry;

static void put(const char *line)
{
    fputs(line, stdout);
}

int main(void)
{
    const int err = release_hashes_report(&state, &geometry, 1e-3, 3000u, put);
    if (err != MODEL_OK) {
        fprintf(stderr, "hash_host: a preset's release failed (%d)\n", err);
        return 1;
    }
    return 0;
}
