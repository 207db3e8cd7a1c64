#include "param_block.h"

#include <string.h>

#include "crc32.h"

typedef struct {
    uint8_t *p;
    size_t at;
} writer;

typedef struct {
    const uint8_t *p;
    size_t at;
} reader;

static void put_bytes_le(writer *w, uint64_t v, unsigned n)
{
    for (unsigned i = 0u; i < n; ++i) {
        w->p[w->at++] = (uint8_t)(v >> (8u * i));
    }
}

static uint64_t get_bytes_le(reader *r, unsigned n)
{
    uint64_t v = 0u;
    for (unsigned i = 0u; i < n; ++i) {
        v |= (uint64_t)r->p[r->at++] << (8u * i);
    }
    return v;
}

static void put_real(writer *w, real_t v)
{
    const float f = (float)v;
    uint32_t bits;
    memcpy(&bits, &f, sizeof bits);
    put_bytes_le(w, bits, 4u);
}

static real_t get_real(reader *r)
{
    const uint32_t bits = (uint32_t)get_bytes_le(r, 4u);
    float f;
    memcpy(&f, &bits, sizeof f);
    return (real_t)f;
}

/* The block stores each of these as 4 bytes; a field of another type
 * needs a layout of its own. */
_Static_assert(sizeof(model_rig) == 10u * sizeof(real_t), "ten rig constants, each a real_t");
_Static_assert(sizeof(model_effects) == MODEL_EFFECT_COUNT * sizeof(real_t),
               "one real_t per row of effects.def");
_Static_assert(MODEL_EFFECT_COUNT >= 7, "rows of effects.def are appended, never removed");
_Static_assert(PARAM_BLOCK_PAYLOAD <= 0xFFFFu, "the header gives the payload length in 16 bits");

/* Every real_t of the set after T_s, in the documented order. */
static void reals_of(model_params *p, real_t *out[PARAM_BLOCK_REALS])
{
    size_t n = 0u;
    for (uint32_t i = 0u; i < MODEL_MAX_COEFFS; ++i) {
        out[n++] = &p->e[i];
    }
    model_rig *g = &p->rig;
    real_t *const rig[10] = {&g->lambda0_rad, &g->sigma0_rad, &g->dalpha_rad, &g->b_w_m,
                             &g->s_w_m2,      &g->u_inf_mps,  &g->rho_kgpm3,  &g->I_w_kgm2,
                             &g->f_c_kgm2ps,  &g->l_ref_s};
    for (size_t i = 0u; i < 10u; ++i) {
        out[n++] = rig[i];
    }
    out[n++] = &p->envelope_r.min;
    out[n++] = &p->envelope_r.max;
    out[n++] = &p->envelope_l.min;
    out[n++] = &p->envelope_l.max;
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        out[n++] = model_effect_field(&p->effects, i);
    }
}

size_t param_block_encode(const model_params *p, uint8_t out[PARAM_BLOCK_SIZE])
{
    writer w = {out, 0u};
    put_bytes_le(&w, PARAM_BLOCK_MAGIC, 4u);
    put_bytes_le(&w, PARAM_BLOCK_VERSION, 2u);
    put_bytes_le(&w, PARAM_BLOCK_PAYLOAD, 2u);
    put_bytes_le(&w, (uint64_t)p->form, 1u);
    put_bytes_le(&w, p->order, 1u);
    put_bytes_le(&w, p->has_envelope ? 1u : 0u, 1u);
    put_bytes_le(&w, 0u, 1u);
    uint64_t t_bits;
    memcpy(&t_bits, &p->T_s, sizeof t_bits);
    put_bytes_le(&w, t_bits, 8u);
    model_params copy = *p;
    real_t *reals[PARAM_BLOCK_REALS];
    reals_of(&copy, reals);
    for (size_t i = 0u; i < PARAM_BLOCK_REALS; ++i) {
        put_real(&w, *reals[i]);
    }
    put_bytes_le(&w, crc32_I(out, w.at), 4u);
    return w.at;
}

int param_block_decode(const uint8_t *in, size_t len, double dt_s, model_params *p,
                       int *model_error)
{
    if (len < PARAM_BLOCK_HEADER + 4u) {
        return PARAM_BLOCK_ESHORT;
    }
    reader r = {in, 0u};
    if (get_bytes_le(&r, 4u) != PARAM_BLOCK_MAGIC) {
        return PARAM_BLOCK_EMAGIC;
    }
    const uint32_t version = (uint32_t)get_bytes_le(&r, 2u);
    const size_t payload = (size_t)get_bytes_le(&r, 2u);
    if (payload > len - PARAM_BLOCK_HEADER - 4u) {
        return PARAM_BLOCK_ELENGTH;
    }
    reader crc = {in + PARAM_BLOCK_HEADER + payload, 0u};
    if (crc32_I(in, PARAM_BLOCK_HEADER + payload) != (uint32_t)get_bytes_le(&crc, 4u)) {
        return PARAM_BLOCK_ECRC;
    }
    if (version != PARAM_BLOCK_VERSION) {
        return PARAM_BLOCK_EVERSION;
    }
    if (payload != PARAM_BLOCK_PAYLOAD) {
        return PARAM_BLOCK_ESIZE;
    }
    model_params q;
    memset(&q, 0, sizeof q);
    const uint32_t form = (uint32_t)get_bytes_le(&r, 1u);
    q.order = (uint32_t)get_bytes_le(&r, 1u);
    const uint32_t envelope = (uint32_t)get_bytes_le(&r, 1u);
    const uint32_t pad = (uint32_t)get_bytes_le(&r, 1u);
    if ((form != (uint32_t)MODEL_CL_VORTEX && form != (uint32_t)MODEL_CL_STATIC) || envelope > 1u ||
        pad != 0u) {
        return PARAM_BLOCK_EFIELD;
    }
    q.form = (model_cl_form)form;
    q.has_envelope = envelope == 1u;
    const uint64_t t_bits = get_bytes_le(&r, 8u);
    memcpy(&q.T_s, &t_bits, sizeof q.T_s);
    real_t *reals[PARAM_BLOCK_REALS];
    reals_of(&q, reals);
    for (size_t i = 0u; i < PARAM_BLOCK_REALS; ++i) {
        *reals[i] = get_real(&r);
    }
    const int err = model_params_validate(&q, dt_s);
    if (err != MODEL_OK) {
        if (model_error != NULL) {
            *model_error = err;
        }
        return PARAM_BLOCK_EINVALID;
    }
    *p = q;
    return PARAM_BLOCK_OK;
}

const char *param_block_error_name(int code)
{
    static const char *const names[] = {
        "ok", "short", "magic", "length", "crc", "version", "size", "field", "invalid",
    };
    const int index = -code;
    if (index < 0 || (size_t)index >= sizeof names / sizeof names[0]) {
        return "?";
    }
    return names[index];
}
