#include "release_run.h"

#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "rmath.h"

#define RELEASE_ENOMEM (-100)

double release_angle(const char *preset)
{
    const size_t n = strlen(preset);
    return n > 0u && preset[n - 1u] == '1' ? -1.12 : -0.89;
}

int release_run(const char *preset, double phi0, double dt_s, int integrator, uint32_t steps,
                double *phi_out)
{
    model_params p;
    int err = model_preset(preset, &p);
    if (err != MODEL_OK) {
        return err;
    }
    /* The state holds the delay line: too large for the stack on the host. */
    model_state *s = malloc(sizeof *s);
    if (s == NULL) {
        return RELEASE_ENOMEM;
    }
    err = model_init(s, &p, dt_s, (model_integrator)integrator, (real_t)phi0);
    if (err == MODEL_OK) {
        phi_out[0] = (double)s->x.phi;
        for (uint32_t k = 1u; k <= steps; ++k) {
            model_step(s, REAL_C(0.0));
            phi_out[k] = (double)s->x.phi;
        }
    }
    free(s);
    return err;
}

int release_evaluate(const char *preset, double phi, double phidot, double x1, release_eval *out)
{
    model_params p;
    const int err = model_preset(preset, &p);
    if (err != MODEL_OK) {
        return err;
    }
    const real_t sigma = p.rig.sigma0_rad - p.rig.dalpha_rad;
    model_eval ev;
    model_evaluate(&p, rm_sin(sigma) / rm_cos(sigma), (real_t)phi, (real_t)phidot, (real_t)x1, &ev);
    out->alpha_rad = (double)ev.alpha_rad;
    out->d_rad = (double)ev.d_rad;
    out->xs_r = (double)ev.xs_r;
    out->xs_l = (double)ev.xs_l;
    out->xvb_r = (double)ev.xvb_r;
    out->xvb_l = (double)ev.xvb_l;
    out->cl = (double)ev.cl;
    return MODEL_OK;
}
