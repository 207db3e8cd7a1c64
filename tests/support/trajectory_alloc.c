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
    double **field[FIELD_COUNT];
    fields(tr, field);
    tr->n = n;
    int ok = 1;
    for (size_t i = 0; i < FIELD_COUNT; ++i) {
        *field[i] = calloc(n, sizeof(double));
        ok = ok && *field[i] != NULL;
    }
    if (!ok) {
        trajectory_free(tr);
        return -1;
    }
    return 0;
}

void trajectory_free(trajectory *tr)
{
    double **field[FIELD_COUNT];
    fields(tr, field);
    for (double ***each = field; each < field + FIELD_COUNT; ++each) {
        free(**each);
        **each = NULL;
    }
}
