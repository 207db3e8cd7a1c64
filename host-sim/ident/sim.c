/* Simulation of one release, sampled like the log (sim.h). */
#include "ident/sim.h"

#include <math.h>
#include <stdlib.h>

#include "measurement.h"

int ident_simulate(const model_params *p, double phi0, const double *u, size_t n, double dt,
                   unsigned substeps, double *measured)
{
    /* model_state holds the delay line: too big for the stack. */
    model_state *s = malloc(sizeof *s);
    model_measurement *meas = malloc(sizeof *meas);
    if (s == NULL || meas == NULL) {
        free(s);
        free(meas);
        return IDENT_SIM_ENOMEM;
    }
    const double step = dt / (double)substeps;
    int err = model_init(s, p, step, MODEL_INTEGRATOR_RK4, (real_t)phi0);
    if (err == MODEL_OK) {
        err = model_measurement_init(meas, &p->effects, step, (real_t)phi0);
    }
    if (err == MODEL_OK && n > 0u) {
        measured[0] = (double)model_measurement_now(meas);
    }
    for (size_t i = 1; err == MODEL_OK && i < n; ++i) {
        const real_t torque = u != NULL ? (real_t)u[i - 1u] : 0.0f;
        real_t y = 0.0f;
        for (unsigned k = 0; k < substeps; ++k) {
            model_step(s, torque);
            y = model_measurement_push(meas, s->x.phi);
        }
        measured[i] = (double)y;
        if (!isfinite(measured[i]) || fabs(measured[i]) > 100.0) {
            for (size_t j = i; j < n; ++j) {
                measured[j] = NAN;
            }
            err = IDENT_SIM_EDIVERGED;
        }
    }
    free(s);
    free(meas);
    return err;
}
