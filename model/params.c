/* Rig constants, the presets of MODEL.md, and parameter validation. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "model.h"
#include "rmath.h"

void model_rig_default(model_rig *rig)
{
    rig->lambda0_rad = REAL_C(0.436);
    rig->sigma0_rad = REAL_C(0.523);
    rig->dalpha_rad = REAL_C(0.090);
    rig->b_w_m = REAL_C(0.933);
    rig->s_w_m2 = REAL_C(0.18);
    rig->u_inf_mps = REAL_C(91.0);
    rig->rho_kgpm3 = REAL_C(1.2);
    rig->I_w_kgm2 = REAL_C(0.0305);
    rig->f_c_kgm2ps = REAL_C(0.124);
    /* Physical span b_ref = 2 tan(lambda0) c_ref with the root chord
     * c_ref = sqrt(s_w / tan(lambda0)); l_ref = b_ref / (2 u_inf). */
    const real_t tan_l0 = rm_sin(rig->lambda0_rad) / rm_cos(rig->lambda0_rad);
    const real_t c_ref = rm_sqrt(rig->s_w_m2 / tan_l0);
    rig->l_ref_s = tan_l0 * c_ref / rig->u_inf_mps;
}

typedef struct {
    const char *name;
    model_cl_form form;
    uint32_t order;
    double T_s;
    real_t e[MODEL_MAX_COEFFS];
} preset;

/* Tables 3 and 4 of the paper, times 1e-5 (MODEL.md, deviation 2). */
static const preset presets[] = {
    {"linear_ic1", MODEL_CL_VORTEX, 1u, 0.10,
     {REAL_C(-0.0011e-5), REAL_C(-874.6448e-5), REAL_C(-94.7339e-5)}},
    {"linear_ic2", MODEL_CL_VORTEX, 1u, 0.10,
     {REAL_C(-125.1045e-5), REAL_C(-553.5100e-5), REAL_C(-33.8574e-5)}},
    {"poly5_ic1", MODEL_CL_VORTEX, 5u, 0.11,
     {REAL_C(0.0013e-5), REAL_C(-832.4707e-5), REAL_C(44.9291e-5), REAL_C(-176.9133e-5),
      REAL_C(53.6139e-5), REAL_C(-6.8358e-5), REAL_C(0.2501e-5)}},
    {"poly5_ic2", MODEL_CL_VORTEX, 5u, 0.12,
     {REAL_C(-67.1664e-5), REAL_C(-823.8778e-5), REAL_C(9.5932e-5), REAL_C(-113.1062e-5),
      REAL_C(28.7747e-5), REAL_C(-1.2848e-5), REAL_C(-0.2416e-5)}},
};

#define PRESET_COUNT (sizeof presets / sizeof presets[0])

const char *model_preset_name(uint32_t i)
{
    return i < PRESET_COUNT ? presets[i].name : NULL;
}

int model_preset(const char *name, model_params *p)
{
    for (uint32_t i = 0u; i < PRESET_COUNT; ++i) {
        if (strcmp(name, presets[i].name) == 0) {
            memset(p, 0, sizeof *p);
            model_rig_default(&p->rig);
            p->form = presets[i].form;
            p->order = presets[i].order;
            p->T_s = presets[i].T_s;
            memcpy(p->e, presets[i].e, sizeof p->e);
            return MODEL_OK;
        }
    }
    return MODEL_EPRESET;
}

static bool all_finite(const real_t *v, size_t n)
{
    for (size_t i = 0u; i < n; ++i) {
        if (!rm_isfinite(v[i])) {
            return false;
        }
    }
    return true;
}

/* The effects' checks are generated from effects.def as straight-line
 * code: model_init runs them at every release the board's shadow starts. */
static bool effects_finite(const model_effects *f)
{
    return true
#define MODEL_EFFECT(field, unit, kind, sign, q) && rm_isfinite(f->field)
#include "effects.def"
#undef MODEL_EFFECT
        ;
}

static bool params_finite(const model_params *p)
{
    const model_rig *r = &p->rig;
    const real_t rig[] = {r->lambda0_rad, r->sigma0_rad, r->dalpha_rad, r->b_w_m, r->s_w_m2,
                          r->u_inf_mps, r->rho_kgpm3, r->I_w_kgm2, r->f_c_kgm2ps, r->l_ref_s};
    const real_t env[] = {p->envelope_r.min, p->envelope_r.max, p->envelope_l.min,
                          p->envelope_l.max};
    return isfinite(p->T_s) && all_finite(rig, sizeof rig / sizeof rig[0]) &&
           effects_finite(&p->effects) && all_finite(p->e, MODEL_MAX_COEFFS) &&
           (!p->has_envelope || all_finite(env, sizeof env / sizeof env[0]));
}

static bool rig_physical(const model_rig *r)
{
    const real_t half_pi = REAL_C(1.5707963267948966);
    const real_t sigma = r->sigma0_rad - r->dalpha_rad;
    return r->lambda0_rad > REAL_C(0.0) && r->lambda0_rad < half_pi && sigma > REAL_C(0.0) &&
           sigma < half_pi && r->b_w_m > REAL_C(0.0) && r->s_w_m2 > REAL_C(0.0) &&
           r->u_inf_mps > REAL_C(0.0) && r->rho_kgpm3 > REAL_C(0.0) && r->I_w_kgm2 > REAL_C(0.0) &&
           r->f_c_kgm2ps >= REAL_C(0.0) && r->l_ref_s >= REAL_C(0.0);
}

/* The sign column of effects.def, taken apart: whether the row must be
 * >= 0, and whether and which row (by offset) it must reach when
 * non-zero. */
#define RULE_NONNEG_ANY false
#define RULE_NONNEG_NONNEG true
#define RULE_NONNEG_ZERO_OR_AT_LEAST(row) true
#define RULE_HAS_FLOOR_ANY false
#define RULE_HAS_FLOOR_NONNEG false
#define RULE_HAS_FLOOR_ZERO_OR_AT_LEAST(row) true
#define RULE_FLOOR_ANY 0u
#define RULE_FLOOR_NONNEG 0u
#define RULE_FLOOR_ZERO_OR_AT_LEAST(row) offsetof(model_effects, row)

static real_t effect_at(const model_effects *f, size_t offset)
{
    real_t v;
    memcpy(&v, (const unsigned char *)f + offset, sizeof v);
    return v;
}

static bool rule_holds(real_t v, bool nonneg, bool has_floor, real_t floor)
{
    return (!nonneg || v >= REAL_C(0.0)) && (!has_floor || v == REAL_C(0.0) || v >= floor);
}

static bool effects_physical(const model_effects *f)
{
    return true
#define MODEL_EFFECT(field, unit, kind, sign, q)                                                  \
    && rule_holds(f->field, RULE_NONNEG_##sign, RULE_HAS_FLOOR_##sign,                            \
                  effect_at(f, RULE_FLOOR_##sign))
#include "effects.def"
#undef MODEL_EFFECT
        ;
}

void model_delay_split(double T_s, double dt_s, uint32_t *steps, double *fraction)
{
    const double ratio = T_s / dt_s;
    const double nearest = floor(ratio + 0.5);
    if (fabs(ratio - nearest) <= 1e-9 * ratio) {
        *steps = (uint32_t)nearest;
        *fraction = 0.0;
        return;
    }
    const double whole = floor(ratio);
    *steps = (uint32_t)whole;
    *fraction = ratio - whole;
}

int model_params_validate(const model_params *p, double dt_s)
{
    if (!params_finite(p)) {
        return MODEL_ENONFINITE;
    }
    if (!rig_physical(&p->rig)) {
        return MODEL_ERIG;
    }
    if (p->form != MODEL_CL_VORTEX && p->form != MODEL_CL_STATIC) {
        return MODEL_EFORM;
    }
    if (p->order < 1u || p->order > MODEL_MAX_ORDER) {
        return MODEL_EORDER;
    }
    if (!(p->T_s > 0.0) || p->T_s > MODEL_T_MAX_S) {
        return MODEL_ET_RANGE;
    }
    if (!isfinite(dt_s) || !(dt_s > 0.0)) {
        return MODEL_EDT;
    }
    /* past the capacity; also keeps the split's step count in a uint32_t */
    if (p->T_s / dt_s > (double)MODEL_DELAY_CAPACITY) {
        return MODEL_EDELAY_CAPACITY;
    }
    uint32_t steps;
    double fraction;
    model_delay_split(p->T_s, dt_s, &steps, &fraction);
    /* the oldest sample read has age steps + 1, one more between samples */
    const uint32_t reach = steps + (fraction > 0.0 ? 1u : 0u);
    if (steps < 2u || reach + 2u > MODEL_DELAY_CAPACITY) {
        return MODEL_EDELAY_CAPACITY;
    }
    if (p->has_envelope &&
        (p->envelope_r.min > p->envelope_r.max || p->envelope_l.min > p->envelope_l.max)) {
        return MODEL_EENVELOPE;
    }
    if (!effects_physical(&p->effects)) {
        return MODEL_EEFFECT;
    }
    return MODEL_OK;
}
