#include <stdbool.h>
#include <string.h>

#include "release_hash.h"

#define FNV_OFFSET 2166136261u
#define FNV_PRIME 16777619u

static uint32_t fold(uint32_t hash, uint32_t word)
{
    for (unsigned i = 0u; i < 4u; ++i) {
        hash = (hash ^ ((word >> (8u * i)) & 0xFFu)) * FNV_PRIME;
    }
    return hash;
}

real_t release_angle(const char *preset)
{
    return preset[strlen(preset) - 1u] == '1' ? REAL_C(-1.12) : REAL_C(-0.89);
}

int release_hash(model_q_state *s, model_q_geometry *geometry, const char *preset,
                 model_integrator integrator, double dt_s, uint32_t steps, uint32_t *hash)
{
    model_params p;
    int err = model_preset(preset, &p);
    if (err == MODEL_OK) {
        err = model_q_init(s, &p, dt_s, integrator, release_angle(preset));
    }
    if (err == MODEL_OK && geometry != NULL) {
        err = model_q_geometry_make(&s->k, geometry);
    }
    if (err != MODEL_OK) {
        return err;
    }
    uint32_t h = FNV_OFFSET;
    for (uint32_t i = 0u; i < steps; ++i) {
        model_q_step(s, 0);
        const q31_t words[] = {s->x.x1_q34,     s->x.x2_q34,      s->x.phi_q28,
                               s->x.phidot_q24, s->out.xvb_r_q27, s->out.xvb_l_q27,
                               s->out.cl_q29,   (q31_t)s->out.flags};
        for (unsigned w = 0u; w < sizeof words / sizeof words[0]; ++w) {
            h = fold(h, (uint32_t)words[w]);
        }
    }
    *hash = h;
    return MODEL_OK;
}

/* "hash PRESET INTEGRATOR[-table] xxxxxxxx\n" into line (cap >= 64). */
static void format_line(char *line, const char *preset, bool rk4, bool table, uint32_t hash)
{
    static const char digits[] = "0123456789abcdef";
    char *at = line;
    const char *parts[] = {"hash ", preset, rk4 ? " rk4" : " euler", table ? "-table " : " "};
    for (unsigned i = 0u; i < 4u; ++i) {
        const size_t n = strlen(parts[i]);
        memcpy(at, parts[i], n);
        at += n;
    }
    for (int shift = 28; shift >= 0; shift -= 4) {
        *at++ = digits[(hash >> shift) & 0xFu];
    }
    *at++ = '\n';
    *at = '\0';
}

int release_hashes_report(model_q_state *s, model_q_geometry *geometry, double dt_s,
                          uint32_t steps, void (*put)(const char *))
{
    for (uint32_t i = 0u; model_preset_name(i) != NULL; ++i) {
        const char *preset = model_preset_name(i);
        if (strlen(preset) > 32u) {
            return MODEL_EPRESET;
        }
        for (int run = 0; run < 4; ++run) {
            const bool rk4 = (run & 1) != 0, table = run >= 2;
            uint32_t hash = 0u;
            const int err = release_hash(s, table ? geometry : NULL, preset,
                                         rk4 ? MODEL_INTEGRATOR_RK4 : MODEL_INTEGRATOR_EULER, dt_s,
                                         steps, &hash);
            if (err != MODEL_OK) {
                return err;
            }
            char line[64];
            format_line(line, preset, rk4, table, hash);
            put(line);
        }
    }
    return MODEL_OK;
}
