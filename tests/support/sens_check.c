#include "sens_check.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ident/sim.h"
#include "model.h"

/* Built twice; in the float64 build the Makefile renames this file's global
 * symbols (and those of ident/sim.c and the model) with the suffix _f64. */

#define DT 0.001

static void set_effects(const sens_case *c, const double *v, model_params *p)
{
    p->effects.coulomb_Nm = (real_t)v[0];
    p->effects.stiction_band_radps = (real_t)c->band_radps;
    p->effects.quad_damping_Nms2 = (real_t)v[1];
    p->effects.imbalance_Nm = (real_t)hypot(v[2], v[3]);
    p->effects.imbalance_phase_rad = (real_t)atan2(v[3], v[2]);
    p->effects.encoder_offset_rad = (real_t)v[4];
    p->effects.measurement_delay_s = (real_t)v[5];
    p->effects.breakaway_Nm = (real_t)c->breakaway_Nm;
}

/* Simulate with parameter k moved by h (k < ne: e_k; ne: T in whole steps;
 * then the six effect values and the release angle). */
static int simulate_moved(const sens_case *c, const model_params *base, const double *fx, size_t ne,
                          size_t k, double h, const double *u, double *out)
{
    model_params p = *base;
    double v[7];
    memcpy(v, fx, sizeof v);
    if (k < ne) {
        p.e[k] = (real_t)((double)p.e[k] + h);
    } else if (k == ne) {
        p.T_s += h;
    } else {
        v[k - ne - 1u] += h;
    }
    set_effects(c, v, &p);
    return ident_simulate(&p, c->phi0 - v[4] + v[6], u, c->n, DT, c->substeps, out);
}

int sens_check(const sens_case *c, sens_report *out)
{
    static const char *const effect_names[7] = {"coulomb", "quadratic", "imbalance_sin",
                                                "imbalance_cos", "offset", "delay", "release"};
    static const ident_sens_kind effect_kinds[7] = {
        IDENT_SENS_COULOMB, IDENT_SENS_QUADRATIC, IDENT_SENS_IMBALANCE_SIN,
        IDENT_SENS_IMBALANCE_COS, IDENT_SENS_OFFSET, IDENT_SENS_DELAY, IDENT_SENS_RELEASE};
    static const char *const e_names[MODEL_MAX_COEFFS] = {"e0", "e1", "e2", "e3", "e4",
                                                          "e5", "e6", "e7", "e8"};
    memset(out, 0, sizeof *out);
    model_params p;
    int err = model_preset(c->preset, &p);
    if (err != 0) {
        return err;
    }
    /* The effects, then the release angle's move (the phi0 given is at 0). */
    const double fx[7] = {c->coulomb_Nm, c->quad_Nms2, c->imbalance_sin_Nm, c->imbalance_cos_Nm,
                          c->offset_rad, c->delay_s, 0.0};
    const double fx_scale[7] = {0.1, 0.01, 0.1, 0.1, 0.01, 0.01, 0.01};
    set_effects(c, fx, &p);
    const size_t ne = p.form == MODEL_CL_STATIC ? p.order + 1u : p.order + 2u;
    const size_t nw = ne + 8u;
    ident_sens_param wrt[SENS_CHECK_MAX];
    for (size_t k = 0; k < nw; ++k) {
        wrt[k].kind = k < ne ? IDENT_SENS_E : k == ne ? IDENT_SENS_T : effect_kinds[k - ne - 1u];
        wrt[k].index = k < ne ? (unsigned)k : 0u;
        out->name[k] = k < ne ? e_names[k] : k == ne ? "T" : effect_names[k - ne - 1u];
    }
    double *u = calloc(c->n, sizeof *u);
    double *y = malloc(c->n * sizeof *y), *y0 = malloc(c->n * sizeof *y0);
    double *plus = malloc(c->n * sizeof *plus), *minus = malloc(c->n * sizeof *minus);
    double *sens = malloc(c->n * nw * sizeof *sens);
    if (u == NULL || y == NULL || y0 == NULL || plus == NULL || minus == NULL || sens == NULL) {
        err = IDENT_SIM_ENOMEM;
    }
    /* Servo pulses of alternating sign, 0.2 s on every 0.5 s. */
    for (size_t i = 0; err == 0 && i < c->n; ++i) {
        const size_t phase = i % 500u;
        u[i] = phase < 200u ? c->servo_Nm * ((i / 500u) % 2u == 0u ? 1.0 : -1.0) : 0.0;
    }
    if (err == 0) {
        err = ident_simulate_sens(&p, c->phi0 - c->offset_rad, u, c->n, DT, c->substeps, wrt, nw, y,
                                  sens);
    }
    if (err == 0) {
        err = ident_simulate(&p, c->phi0 - c->offset_rad, u, c->n, DT, c->substeps, y0);
        out->same_samples = err == 0 && memcmp(y, y0, c->n * sizeof *y) == 0;
    }
    for (size_t k = 0; err == 0 && k < nw; ++k) {
        const double h = k < ne    ? c->rel_step * fmax(fabs((double)p.e[k]), 1e-4)
                         : k == ne ? DT / (double)c->substeps
                                   : c->rel_step * fmax(fabs(fx[k - ne - 1u]), fx_scale[k - ne - 1u]);
        err = simulate_moved(c, &p, fx, ne, k, h, u, plus);
        if (err == 0) {
            err = simulate_moved(c, &p, fx, ne, k, -h, u, minus);
        }
        double worst = 0.0, size = 0.0;
        for (size_t i = 0; err == 0 && i < c->n; ++i) {
            const double d = (plus[i] - minus[i]) / (2.0 * h);
            size = fmax(size, fabs(d));
            worst = fmax(worst, fabs(sens[i * nw + k] - d));
        }
        out->error[k] = size > 0.0 ? worst / size : worst;
        out->size[k] = size;
    }
    out->count = err == 0 ? nw : 0u;
    free(u);
    free(y);
    free(y0);
    free(plus);
    free(minus);
    free(sens);
    return err;
}
