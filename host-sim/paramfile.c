/*
 * The parameter file (rollsim simulate --params; written by identify and
 * trace). Plain text, one "key = value" per line; '#' starts a comment that
 * runs to the end of the line; blank lines are ignored. Keys:
 *
 *   format = rollsim-params 1      optional; when present it must be this
 *   structure = vortex | static    required: eq. (47) (N = 1: eq. 44) or (50)
 *   order = N                      required, 1 .. MODEL_MAX_ORDER (7)
 *   T_s = 0.11                     required: the delay T, s
 *   e0 = ... e8 = ...              physical coefficients (MODEL.md dev. 2);
 *                                  vortex needs exactly e0 .. e_{N+1}, static
 *                                  exactly e0 .. e_N
 *   lambda0_rad sigma0_rad dalpha_rad b_w_m s_w_m2 u_inf_mps rho_kgpm3
 *   I_w_kgm2 f_c_kgm2ps l_ref_s    rig constants, optional: Table 2 values
 *                                  by default; l_ref_s, when absent, is
 *                                  derived from lambda0, s_w and u_inf
 *                                  (MODEL.md dev. 1: sqrt(s_w tan lambda0)
 *                                  / u_inf)
 *   envelope_xvbr = MIN MAX        the X_vb ranges of the identification
 *   envelope_xvbl = MIN MAX        data; both or neither
 *   effect.NAME                    one per row of model/effects.def (e.g.
 *                                  effect.coulomb_Nm), optional, default 0
 *
 * Errors, as "path:line: reason": a line without '=', an unknown or
 * duplicate key, a value that is not a number (no NaN or inf) or does not
 * fit a float, a coefficient beyond the structure's last, a missing
 * required key (reported at the last line). Physical ranges are
 * model_params_validate()'s business, not the reader's.
 *
 * The writer prints every key with the shortest text that reads back to
 * the same float (or double, for T_s): a write-read round trip is exact.
 */
#define _POSIX_C_SOURCE 200809L
#include "paramfile.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "numtext.h"
#include "param_keys.h"
#include "textlines.h"

#define PARAMFILE_MAX_BYTES (1u << 20)

#define N_RIG PARAM_RIG_KEY_COUNT
#define N_SCALAR PARAM_SCALAR_KEY_COUNT

/* Every key, by slot: where it was first seen (0: not yet). */
enum {
    SLOT_FORMAT,
    SLOT_STRUCTURE,
    SLOT_ORDER,
    SLOT_T,
    SLOT_ENV_R,
    SLOT_ENV_L,
    SLOT_E,                          /* e0 .. e8 */
    SLOT_SCALAR = SLOT_E + MODEL_MAX_COEFFS, /* the rig constants, then the effects */
    N_SLOTS = SLOT_SCALAR + N_SCALAR,
};

typedef struct {
    const char *name;
    char *err;
    size_t line;
    size_t seen[N_SLOTS];
    model_params *p;
} reader;

static int fail(reader *r, size_t line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    text_vdiag(r->err, PARAMFILE_ERR_LEN, r->name, line, fmt, ap);
    va_end(ap);
    return -1;
}

static real_t *real_at(model_params *p, size_t offset)
{
    return (real_t *)(void *)((char *)p + offset);
}

static real_t real_of(const model_params *p, size_t offset)
{
    return *(const real_t *)(const void *)((const char *)p + offset);
}

static int number(reader *r, const char *key, const char *v, size_t len, double *out)
{
    const int e = parse_number(v, len, out);
    if (e != NUMPARSE_OK) {
        char q[TEXT_EXCERPT_LEN];
        return fail(r, r->line, "%s: '%s' is %s", key, text_excerpt(v, len, q),
                    numparse_reason(e));
    }
    return 0;
}

static int real_value(reader *r, const char *key, const char *v, size_t len, real_t *out)
{
    double x;
    if (number(r, key, v, len, &x) != 0) {
        return -1;
    }
    if (fabs(x) > (double)FLT_MAX) {
        return fail(r, r->line, "%s: %g does not fit a float", key, x);
    }
    *out = (real_t)x;
    return 0;
}

/* "MIN MAX", blank-separated. */
static int range_value(reader *r, const char *key, const char *v, size_t len, model_range *out)
{
    size_t split = 0;
    while (split < len && v[split] != ' ' && v[split] != '\t') {
        ++split;
    }
    const char *second = v + split;
    size_t second_len = len - split;
    text_trim(&second, &second_len);
    if (split == len || second_len == 0 || memchr(second, ' ', second_len) != NULL ||
        memchr(second, '\t', second_len) != NULL) {
        return fail(r, r->line, "%s needs two numbers: MIN MAX", key);
    }
    if (real_value(r, key, v, split, &out->min) != 0 ||
        real_value(r, key, second, second_len, &out->max) != 0) {
        return -1;
    }
    return 0;
}

/* The slot of key, or -1. */
static int slot_of(const char *key, size_t len)
{
    static const char *fixed[] = {"format", "structure", "order", "T_s", "envelope_xvbr",
                                  "envelope_xvbl"};
    for (int i = 0; i < (int)(sizeof fixed / sizeof fixed[0]); ++i) {
        if (text_equals(key, len, fixed[i])) {
            return i;
        }
    }
    if (len == 2 && key[0] == 'e' && key[1] >= '0' && key[1] < (char)('0' + MODEL_MAX_COEFFS)) {
        return SLOT_E + (key[1] - '0');
    }
    for (size_t i = 0; i < N_SCALAR; ++i) {
        if (text_equals(key, len, param_scalar_keys[i].name)) {
            return (int)(SLOT_SCALAR + i);
        }
    }
    return -1;
}

static int assign(reader *r, int slot, const char *key, const char *v, size_t len)
{
    model_params *p = r->p;
    char q[TEXT_EXCERPT_LEN];
    double x;
    switch (slot) {
    case SLOT_FORMAT:
        if (!text_equals(v, len, "rollsim-params 1")) {
            return fail(r, r->line, "format '%s' is not 'rollsim-params 1'",
                        text_excerpt(v, len, q));
        }
        return 0;
    case SLOT_STRUCTURE:
        if (text_equals(v, len, "vortex")) {
            p->form = MODEL_CL_VORTEX;
        } else if (text_equals(v, len, "static")) {
            p->form = MODEL_CL_STATIC;
        } else {
            return fail(r, r->line, "structure '%s' is neither vortex nor static",
                        text_excerpt(v, len, q));
        }
        return 0;
    case SLOT_ORDER:
        if (number(r, key, v, len, &x) != 0) {
            return -1;
        }
        if (!(x >= 1.0 && x <= (double)MODEL_MAX_ORDER && x == floor(x))) {
            return fail(r, r->line, "order must be a whole number from 1 to %u",
                        MODEL_MAX_ORDER);
        }
        p->order = (uint32_t)x;
        return 0;
    case SLOT_T:
        return number(r, key, v, len, &p->T_s);
    case SLOT_ENV_R:
        p->has_envelope = true;
        return range_value(r, key, v, len, &p->envelope_r);
    case SLOT_ENV_L:
        p->has_envelope = true;
        return range_value(r, key, v, len, &p->envelope_l);
    default:
        break;
    }
    if (slot < SLOT_SCALAR) {
        return real_value(r, key, v, len, &p->e[slot - SLOT_E]);
    }
    return real_value(r, key, v, len, real_at(p, param_scalar_keys[slot - SLOT_SCALAR].offset));
}

static int line_entry(reader *r, const char *s, size_t len)
{
    const char *hash = memchr(s, '#', len);
    if (hash != NULL) {
        len = (size_t)(hash - s);
    }
    text_trim(&s, &len);
    if (len == 0) {
        return 0;
    }
    if (memchr(s, '\0', len) != NULL) {
        return fail(r, r->line, "NUL byte: not a text file");
    }
    char q[TEXT_EXCERPT_LEN];
    const char *eq = memchr(s, '=', len);
    if (eq == NULL) {
        return fail(r, r->line, "'%s' is not 'key = value'", text_excerpt(s, len, q));
    }
    const char *key = s;
    size_t key_len = (size_t)(eq - s);
    const char *v = eq + 1;
    size_t v_len = len - key_len - 1;
    text_trim(&key, &key_len);
    text_trim(&v, &v_len);
    if (key_len == 0) {
        return fail(r, r->line, "no key before '='");
    }
    const int slot = slot_of(key, key_len);
    if (slot < 0) {
        return fail(r, r->line, "unknown key '%s'", text_excerpt(key, key_len, q));
    }
    char key_text[TEXT_EXCERPT_LEN];
    text_excerpt(key, key_len, key_text);
    if (r->seen[slot] != 0) {
        return fail(r, r->line, "duplicate key '%s' (first on line %zu)", key_text,
                    r->seen[slot]);
    }
    r->seen[slot] = r->line;
    if (v_len == 0) {
        return fail(r, r->line, "%s has no value", key_text);
    }
    return assign(r, slot, key_text, v, v_len);
}

/* Coefficients of the structure: e0 .. e_{N+1} (vortex) or e0 .. e_N. */
static uint32_t coefficient_count(const model_params *p)
{
    return p->form == MODEL_CL_STATIC ? p->order + 1u : p->order + 2u;
}

static int check_complete(reader *r)
{
    static const struct {
        int slot;
        const char *key;
    } required[] = {{SLOT_STRUCTURE, "structure"}, {SLOT_ORDER, "order"}, {SLOT_T, "T_s"}};
    for (size_t i = 0; i < sizeof required / sizeof required[0]; ++i) {
        if (r->seen[required[i].slot] == 0) {
            return fail(r, r->line, "end of file: required key '%s' is missing", required[i].key);
        }
    }
    const model_params *p = r->p;
    const uint32_t n = coefficient_count(p);
    for (uint32_t i = n; i < MODEL_MAX_COEFFS; ++i) {
        if (r->seen[SLOT_E + i] != 0) {
            return fail(r, r->seen[SLOT_E + i],
                        "e%u is beyond the coefficients of this %s order-%u structure (e0..e%u)",
                        i, p->form == MODEL_CL_STATIC ? "static" : "vortex", p->order, n - 1u);
        }
    }
    for (uint32_t i = 0; i < n; ++i) {
        if (r->seen[SLOT_E + i] == 0) {
            return fail(r, r->line, "end of file: coefficient e%u of e0..e%u is missing", i,
                        n - 1u);
        }
    }
    if ((r->seen[SLOT_ENV_R] != 0) != (r->seen[SLOT_ENV_L] != 0)) {
        const int given = r->seen[SLOT_ENV_R] != 0 ? SLOT_ENV_R : SLOT_ENV_L;
        return fail(r, r->seen[given], "%s needs %s too",
                    given == SLOT_ENV_R ? "envelope_xvbr" : "envelope_xvbl",
                    given == SLOT_ENV_R ? "envelope_xvbl" : "envelope_xvbr");
    }
    return 0;
}

static int seen(const reader *r, const char *key)
{
    return r->seen[slot_of(key, strlen(key))] != 0;
}

/* l_ref_s from the file's geometry (MODEL.md dev. 1), when it gave geometry
 * but no l_ref_s; values that make no geometry are left to validation. */
static void derive_l_ref(reader *r)
{
    const int geometry_given = seen(r, "lambda0_rad") || seen(r, "s_w_m2") ||
                               seen(r, "u_inf_mps");
    model_rig *rig = &r->p->rig;
    if (seen(r, "l_ref_s") || !geometry_given || !(rig->lambda0_rad > REAL_C(0.0)) ||
        !(rig->lambda0_rad < REAL_C(1.5707963)) || !(rig->s_w_m2 > REAL_C(0.0)) ||
        !(rig->u_inf_mps > REAL_C(0.0))) {
        return;
    }
    rig->l_ref_s = (real_t)(sqrt((double)rig->s_w_m2 * tan((double)rig->lambda0_rad)) /
                            (double)rig->u_inf_mps);
}

int paramfile_parse(const char *name, const char *text, size_t len, model_params *p,
                    char err[PARAMFILE_ERR_LEN])
{
    reader r;
    memset(&r, 0, sizeof r);
    r.name = name;
    r.err = err;
    r.p = p;
    memset(p, 0, sizeof *p);
    model_rig_default(&p->rig);
    /* A UTF-8 byte-order mark, as a rig log may carry: skipped alike. */
    if (len >= 3u && memcmp(text, "\xEF\xBB\xBF", 3u) == 0) {
        text += 3;
        len -= 3u;
    }
    size_t pos = 0;
    const char *line;
    size_t line_len;
    while (text_next_line(text, len, &pos, &line, &line_len)) {
        r.line++;
        if (line_entry(&r, line, line_len) != 0) {
            return -1;
        }
    }
    if (r.line == 0) {
        r.line = 1;
    }
    if (check_complete(&r) != 0) {
        return -1;
    }
    derive_l_ref(&r);
    return 0;
}

int paramfile_read(const char *path, model_params *p, char err[PARAMFILE_ERR_LEN])
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        text_diag(err, PARAMFILE_ERR_LEN, path, 0, "cannot open: %s", strerror(errno));
        return -1;
    }
    char *text = malloc(PARAMFILE_MAX_BYTES + 1u);
    if (text == NULL) {
        fclose(f);
        text_diag(err, PARAMFILE_ERR_LEN, path, 0, "out of memory");
        return -1;
    }
    const size_t len = fread(text, 1, PARAMFILE_MAX_BYTES + 1u, f);
    const int read_error = ferror(f);
    fclose(f);
    int rc = -1;
    if (read_error) {
        text_diag(err, PARAMFILE_ERR_LEN, path, 0, "read error");
    } else if (len > PARAMFILE_MAX_BYTES) {
        text_diag(err, PARAMFILE_ERR_LEN, path, 0, "larger than %u bytes: not a parameter file",
                 PARAMFILE_MAX_BYTES);
    } else {
        rc = paramfile_parse(path, text, len, p, err);
    }
    free(text);
    return rc;
}

static void put_real(FILE *f, const char *key, real_t v)
{
    char num[NUMTEXT_LEN];
    format_float(v, num);
    fprintf(f, "%s = %s\n", key, num);
}

static void put_range(FILE *f, const char *key, const model_range *range)
{
    char lo[NUMTEXT_LEN], hi[NUMTEXT_LEN];
    format_float(range->min, lo);
    format_float(range->max, hi);
    fprintf(f, "%s = %s %s\n", key, lo, hi);
}

static void put_comment(FILE *f, const char *comment)
{
    while (*comment != '\0') {
        const char *nl = strchr(comment, '\n');
        const size_t n = nl != NULL ? (size_t)(nl - comment) : strlen(comment);
        fprintf(f, "# %.*s\n", (int)n, comment);
        comment += n + (nl != NULL);
    }
}

/* What the reader would refuse, refused before writing. */
static const char *unwritable(const model_params *p)
{
    if (p->form != MODEL_CL_VORTEX && p->form != MODEL_CL_STATIC) {
        return "unknown structure";
    }
    if (p->order < 1u || p->order > MODEL_MAX_ORDER) {
        return "order outside 1..7";
    }
    if (!isfinite(p->T_s)) {
        return "T_s is not finite";
    }
    for (uint32_t i = 0; i < MODEL_MAX_COEFFS; ++i) {
        if (!isfinite(p->e[i])) {
            return "a coefficient is not finite";
        }
    }
    for (size_t i = 0; i < N_SCALAR; ++i) {
        if (!isfinite(real_of(p, param_scalar_keys[i].offset))) {
            return i < N_RIG ? "a rig constant is not finite" : "an effect is not finite";
        }
    }
    if (p->has_envelope && !(isfinite(p->envelope_r.min) && isfinite(p->envelope_r.max) &&
                             isfinite(p->envelope_l.min) && isfinite(p->envelope_l.max))) {
        return "an envelope bound is not finite";
    }
    return NULL;
}

int paramfile_write(const char *path, const model_params *p, const char *comment,
                    char err[PARAMFILE_ERR_LEN])
{
    const char *why = unwritable(p);
    if (why != NULL) {
        text_diag(err, PARAMFILE_ERR_LEN, path, 0, "cannot write: %s", why);
        return -1;
    }
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        text_diag(err, PARAMFILE_ERR_LEN, path, 0, "cannot create: %s", strerror(errno));
        return -1;
    }
    if (comment != NULL) {
        put_comment(f, comment);
    }
    char num[NUMTEXT_LEN];
    format_double(p->T_s, num);
    fprintf(f, "format = rollsim-params 1\nstructure = %s\norder = %u\nT_s = %s\n",
            p->form == MODEL_CL_STATIC ? "static" : "vortex", (unsigned)p->order, num);
    const uint32_t n = coefficient_count(p);
    for (uint32_t i = 0; i < n; ++i) {
        char key[4] = {'e', (char)('0' + i), '\0', '\0'};
        put_real(f, key, p->e[i]);
    }
    fprintf(f, "# rig constants\n");
    for (size_t i = 0; i < N_RIG; ++i) {
        put_real(f, param_scalar_keys[i].name, real_of(p, param_scalar_keys[i].offset));
    }
    if (p->has_envelope) {
        fprintf(f, "# X_vb ranges of the identification data\n");
        put_range(f, "envelope_xvbr", &p->envelope_r);
        put_range(f, "envelope_xvbl", &p->envelope_l);
    }
    fprintf(f, "# effects beyond the paper's model\n");
    for (size_t i = N_RIG; i < N_SCALAR; ++i) {
        put_real(f, param_scalar_keys[i].name, real_of(p, param_scalar_keys[i].offset));
    }
    if (atomic_commit(&af) != 0) {
        text_diag(err, PARAMFILE_ERR_LEN, path, 0, "write failed: %s", strerror(errno));
        return -1;
    }
    return 0;
}
