#include "delay_run.h"

#include "model.h"

/* Built twice; in the float64 build the Makefile renames this file's
 * global symbols with the suffix _f64. */

int delay_run_error(double T_s, double coarse_dt, unsigned ratio, size_t n, double *err,
                    double *fraction)
{
    static model_state coarse, fine; /* test support only: the rings are large */
    model_params p;
    if (model_preset("poly5_ic1", &p) != MODEL_OK) {
        return -1;
    }
    p.T_s = T_s;
    if (model_init(&coarse, &p, coarse_dt, MODEL_INTEGRATOR_RK4, (real_t)-1.12) != MODEL_OK ||
        model_init(&fine, &p, coarse_dt / ratio, MODEL_INTEGRATOR_RK4, (real_t)-1.12) !=
            MODEL_OK ||
        fine.k.delay_fraction != (real_t)0.0) {
        return -1;
    }
    *fraction = (double)coarse.k.delay_fraction;
    for (size_t k = 0u; k < n; ++k) {
        model_step(&coarse, (real_t)0.0);
        for (unsigned j = 0u; j < ratio; ++j) {
            model_step(&fine, (real_t)0.0);
        }
        err[k] = (double)coarse.x.phi - (double)fine.x.phi;
    }
    return 0;
}
