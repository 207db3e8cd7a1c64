/* Reading the runs of an identification (logs.h). */
#include "ident/logs.h"

#include <stdio.h>

/* Each T of the grid and each refinement iteration passes over every
 * sample: 100 000 samples take about 15 s, a million more than ten
 * minutes. Longer runs are refused with their length rather than left to
 * run for hours; a rig log of a session is cut into its releases first. */
#define IDENT_MAX_RUN_SAMPLES 200000u

int ident_load_runs(const char *cmd, const char *const *paths, size_t n, riglog *logs,
                    ident_run *runs)
{
    for (size_t i = 0; i < n; ++i) {
        char err[RIGLOG_ERR_LEN];
        if (riglog_read(paths[i], &logs[i], err) != 0) {
            fprintf(stderr, "rollsim %s: %s\n", cmd, err);
            ident_free_runs(logs, i);
            return -1;
        }
        const riglog *g = &logs[i];
        if (g->n > IDENT_MAX_RUN_SAMPLES) {
            fprintf(stderr, "rollsim %s: %s: %zu samples: more than the %u a run may have (cut the log into "
                            "its releases)\n",
                    cmd, paths[i], g->n, IDENT_MAX_RUN_SAMPLES);
            ident_free_runs(logs, i + 1u);
            return -1;
        }
        runs[i].name = paths[i];
        runs[i].n = g->n;
        runs[i].dt = 1.0 / g->sample_hz;
        runs[i].phi = g->phi_rad;
        runs[i].u = g->u_Nm;
        runs[i].quantum = g->encoder_cpr > 0 ? 2.0 * 3.14159265358979323846 / (double)g->encoder_cpr
                                             : 0.0;
    }
    return 0;
}

void ident_free_runs(riglog *logs, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        riglog_free(&logs[i]);
    }
}
