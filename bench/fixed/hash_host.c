/*
 * The release hashes on the host, printed exactly as the Cortex-M3 bench
 * image prints them (tests/test_fixed_m3.sh compares the two).
 */
#include <stdio.h>

#include "release_hash.h"

static model_q_state state;

int main(void)
{
    for (uint32_t i = 0u; model_preset_name(i) != NULL; ++i) {
        for (int rk4 = 0; rk4 <= 1; ++rk4) {
            uint32_t hash = 0u;
            const model_integrator integrator = rk4 ? MODEL_INTEGRATOR_RK4 : MODEL_INTEGRATOR_EULER;
            if (release_hash(&state, model_preset_name(i), integrator, 1e-3, 3000u, &hash) != 0) {
                fprintf(stderr, "hash_host: %s: model_q_init failed\n", model_preset_name(i));
                return 1;
            }
            printf("hash %s %s %08x\n", model_preset_name(i), rk4 ? "rk4" : "euler", (unsigned)hash);
        }
    }
    return 0;
}
