#include "trajectory.h"

#include <math.h>

#include "model.h"

/* Built twice; in the float64 build the Makefile renames this file's
 * global symbols with the suffix _f64 (trajectory_run_f64). */

static void record(trajectory *tr, size_t k, const model_state *s)
{
    const model_eval *ev = &s->out;
    tr->phi[k] = (double)s->x.phi;
    tr->phidot[k] = (double)s->x.phidot;
    tr->p[k] = (double)(s->params->rig.l_ref_s * s->x.phidot);
    tr->x1[k] = (double)s->x.x1;
    tr->xvb_r[k] = (double)ev->xvb_r;
    tr->xvb_l[k] = (double)ev->xvb_l;
    tr->cl[k] = (double)ev->cl;
    tr->a[k] = 1.65 / tan((double)ev->alpha_rad);
    tr->flags |= ev->flags;
}

int trajectory_run(const char *preset, double phi0, double dt, int integrator, trajectory *tr)
{
    model_params params;
    static model_state state; /* test support only: the ring is large */
    int err = model_preset(preset, &params);
    if (err == 0) {
        err = model_init(&state, &params, dt, (model_integrator)integrator, (real_t)phi0);
    }
    if (err != 0) {
        return err;
    }
    tr->dt = dt;
    tr->T = params.T_s;
    tr->c = acos(-1.0) / params.T_s;
    tr->flags = 0u;
    record(tr, 0, &state);
    for (size_t k = 1; k < tr->n; ++k) {
        model_step(&state, REAL_C(0.0));
        record(tr, k, &state);
    }
    return 0;
}
