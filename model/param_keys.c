#include "param_keys.h"

#include <string.h>

/* KEY_ENVELOPE: a real that also marks the envelope as identified. */
typedef enum { KEY_REAL, KEY_ENVELOPE, KEY_ORDER, KEY_FORM, KEY_T, KEY_BOOL } key_type;

typedef struct {
    const char *name;
    key_type type;
    size_t offset;
} param_key;

#define REAL_KEY(name, field) {name, KEY_REAL, offsetof(model_params, field)}

/* The keys whose file form is not one real (the parameter file spells the
 * structure as a word, the envelopes as MIN MAX pairs, e0.. by pattern). */
static const param_key keys[] = {
    {"structure", KEY_FORM, offsetof(model_params, form)},
    {"order", KEY_ORDER, offsetof(model_params, order)},
    {"T_s", KEY_T, offsetof(model_params, T_s)},
    REAL_KEY("e0", e[0]),
    REAL_KEY("e1", e[1]),
    REAL_KEY("e2", e[2]),
    REAL_KEY("e3", e[3]),
    REAL_KEY("e4", e[4]),
    REAL_KEY("e5", e[5]),
    REAL_KEY("e6", e[6]),
    REAL_KEY("e7", e[7]),
    REAL_KEY("e8", e[8]),
    {"has_envelope", KEY_BOOL, offsetof(model_params, has_envelope)},
    {"envelope_xvbr_min", KEY_ENVELOPE, offsetof(model_params, envelope_r.min)},
    {"envelope_xvbr_max", KEY_ENVELOPE, offsetof(model_params, envelope_r.max)},
    {"envelope_xvbl_min", KEY_ENVELOPE, offsetof(model_params, envelope_l.min)},
    {"envelope_xvbl_max", KEY_ENVELOPE, offsetof(model_params, envelope_l.max)},
};

#define SCALAR_KEY(name, field) {name, offsetof(model_params, field)}

const param_scalar_key param_scalar_keys[] = {
    SCALAR_KEY("lambda0_rad", rig.lambda0_rad),
    SCALAR_KEY("sigma0_rad", rig.sigma0_rad),
    SCALAR_KEY("dalpha_rad", rig.dalpha_rad),
    SCALAR_KEY("b_w_m", rig.b_w_m),
    SCALAR_KEY("s_w_m2", rig.s_w_m2),
    SCALAR_KEY("u_inf_mps", rig.u_inf_mps),
    SCALAR_KEY("rho_kgpm3", rig.rho_kgpm3),
    SCALAR_KEY("I_w_kgm2", rig.I_w_kgm2),
    SCALAR_KEY("f_c_kgm2ps", rig.f_c_kgm2ps),
    SCALAR_KEY("l_ref_s", rig.l_ref_s),
#define MODEL_EFFECT(field, unit, kind, sign, q) SCALAR_KEY("effect." #field, effects.field),
#include "effects.def"
#undef MODEL_EFFECT
};

_Static_assert(MODEL_MAX_COEFFS == 9u, "one e key per coefficient");
_Static_assert(sizeof param_scalar_keys / sizeof param_scalar_keys[0] == PARAM_SCALAR_KEY_COUNT,
               "PARAM_SCALAR_KEY_COUNT counts param_scalar_keys");

static bool is_integer(double v, double lo, double hi)
{
    return v >= lo && v <= hi && (double)(long)v == v;
}

static bool is_named(const char *name, const char *key, size_t len)
{
    return strlen(name) == len && memcmp(name, key, len) == 0;
}

static int set_real(model_params *p, size_t offset, double value)
{
    const real_t v = (real_t)value;
    if (!(v >= -REAL_C(3.4e38) && v <= REAL_C(3.4e38))) {
        return PARAM_KEY_ERANGE;
    }
    memcpy((unsigned char *)p + offset, &v, sizeof v);
    return PARAM_KEY_OK;
}

static int set_typed(model_params *p, const param_key *k, double value)
{
    unsigned char *field = (unsigned char *)p + k->offset;
    switch (k->type) {
    case KEY_REAL:
        return set_real(p, k->offset, value);
    case KEY_ENVELOPE: {
        const int rc = set_real(p, k->offset, value);
        if (rc == PARAM_KEY_OK) {
            p->has_envelope = true;
        }
        return rc;
    }
    case KEY_T:
        memcpy(field, &value, sizeof value);
        return PARAM_KEY_OK;
    case KEY_ORDER: {
        if (!is_integer(value, 1.0, (double)MODEL_MAX_ORDER)) {
            return PARAM_KEY_ERANGE;
        }
        const uint32_t order = (uint32_t)value;
        memcpy(field, &order, sizeof order);
        return PARAM_KEY_OK;
    }
    case KEY_FORM: {
        if (!is_integer(value, 0.0, 1.0)) {
            return PARAM_KEY_ERANGE;
        }
        const model_cl_form form = value == 0.0 ? MODEL_CL_VORTEX : MODEL_CL_STATIC;
        memcpy(field, &form, sizeof form);
        return PARAM_KEY_OK;
    }
    case KEY_BOOL:
    default: {
        if (!is_integer(value, 0.0, 1.0)) {
            return PARAM_KEY_ERANGE;
        }
        const bool b = value != 0.0;
        memcpy(field, &b, sizeof b);
        return PARAM_KEY_OK;
    }
    }
}

int param_key_set(model_params *p, const char *key, size_t len, double value)
{
    /* NaN and infinities never pass: -DBL_MAX .. DBL_MAX (cppcheck takes
     * the range for all doubles and forgets NaN). */
    /* cppcheck-suppress incorrectLogicOperator */
    if (!(value >= -1.7976931348623157e308 && value <= 1.7976931348623157e308)) {
        return PARAM_KEY_ERANGE;
    }
    for (size_t i = 0u; i < sizeof keys / sizeof keys[0]; ++i) {
        if (is_named(keys[i].name, key, len)) {
            return set_typed(p, &keys[i], value);
        }
    }
    for (size_t i = 0u; i < PARAM_SCALAR_KEY_COUNT; ++i) {
        if (is_named(param_scalar_keys[i].name, key, len)) {
            return set_real(p, param_scalar_keys[i].offset, value);
        }
    }
    return PARAM_KEY_EUNKNOWN;
}
