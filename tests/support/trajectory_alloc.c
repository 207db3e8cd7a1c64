#include <stdlib.h>

#include "trajectory.h"

#define FIELD_COUNT 8u

static void fields(trajectory *tr, double **out[FIELD_COUNT])
{
    out[0] = &tr->phi;
    out[1] = &tr->phidot;
    out[2] = &tr->p;
    out[3] = &tr->x1;
    out[4] = &tr->xvb_r;
    out[5] = &tr->xvb_l;
    out[6] = &tr->cl;
    out[7] = &tr->a;
}

int trajectory_alloc(trajectory *tr, size_t n)
{
    double **f[FIELD_COUNT];
    fields(tr, f);
    tr->n = n;
    int ok = 1;
    for (size_t i = 0; i < FIELD_COUNT; ++i) {
        *f[i] = calloc(n, sizeof(double));
        ok = ok && *f[i] != NULL;
    }
    if (!ok) {
        trajectory_free(tr);
        return -1;
    }
    return 0;
}

void trajectory_free(trajectory *tr)
{
    double **f[FIELD_COUNT];
    fields(tr, f);
    for (size_t i = 0; i < FIELD_COUNT; ++i) {
        free(*f[i]);
        *f[i] = NULL;
    }
}
