/*
 * Load time: validate the float parameters and convert them, once, into
 * the fixed-point constants of model_q_consts. The derived constants are
 * computed in double from IEEE + - * / only, then rounded to nearest and
 * range-checked, so the constants, like the step, have the same bits on
 * the board and on the host.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "effect_table.h"
#include "model_q.h"
#include "qmath.h"

#define PI 3.14159265358979323846

static double round_half_away(double x)
{
    return x < 0.0 ? -floor(0.5 - x) : floor(x + 0.5);
}

/* v in Q(31-frac).frac; false (and *out saturated) when it does not fit. */
static bool to_q(double v, int frac, q31_t *out)
{
    const double scaled = round_half_away(ldexp(v, frac));
    if (scaled > (double)INT32_MAX) {
        *out = INT32_MAX;
        return false;
    }
    if (scaled < (double)INT32_MIN) {
        *out = INT32_MIN;
        return false;
    }
    *out = (q31_t)scaled;
    return true;
}

/*
 * The q_scale multiplying a value with in_frac fractional bits by `value`
 * into a result with out_frac fractional bits: the largest shift (at most
 * 62, at least min_shift) whose mantissa fits 31 bits. False when even
 * min_shift does not make it fit.
 */
static bool make_scale(double value, int in_frac, int out_frac, unsigned min_shift, q_scale *c)
{
    const double target = ldexp(value, out_frac - in_frac);
    unsigned shift = 62u;
    while (shift > min_shift && fabs(round_half_away(ldexp(target, (int)shift))) > (double)INT32_MAX) {
        --shift;
    }
    c->shift = shift;
    return to_q(target, (int)shift, &c->mant);
}

/*
 * The row sum_i value[i] v_i, v_i with in_frac[i] fractional bits, into
 * out_frac: the largest shift (at most 62) at which every mantissa fits.
 */
static bool make_row(const double value[3], const int in_frac[3], int out_frac, model_q_row *row)
{
    unsigned shift = 62u;
    bool fits = false;
    while (!fits && shift >= 1u) {
        fits = true;
        for (int i = 0; i < 3; ++i) {
            const double m = round_half_away(ldexp(value[i], out_frac - in_frac[i] + (int)shift));
            fits = fits && fabs(m) <= (double)INT32_MAX;
        }
        shift -= fits ? 0u : 1u;
    }
    row->shift = shift;
    row->round = fits ? (q63_t)1 << (shift - 1u) : 0;
    bool ok = fits;
    for (int i = 0; i < 3; ++i) {
        ok = ok && to_q(value[i], out_frac - in_frac[i] + (int)shift, &row->m[i]);
    }
    return ok;
}

bool model_q_from_double(double value, int frac, q31_t *out)
{
    return to_q(value, frac, out);
}

bool model_q_scale_make(double value, int in_frac, int out_frac, q_scale *c)
{
    return make_scale(value, in_frac, out_frac, 1u, c);
}

/* How a row of model/effects.def becomes fixed point: its q column. */
typedef enum { Q_CONVERT_NONE, Q_CONVERT_SCALE, Q_CONVERT_RATE_BAND, Q_CONVERT_ANGLE } q_convert;

typedef struct {
    q_convert how;
    size_t at;      /* member of model_q_effects */
    size_t inverse; /* Q_CONVERT_RATE_BAND: the member of its inverse */
    int in_frac, out_frac;
} effect_conversion;

#define Q_SCALE(member, in_frac, out_frac)                                                        \
    {Q_CONVERT_SCALE, offsetof(model_q_effects, member), 0u, in_frac, out_frac}
#define Q_RATE_BAND(member, inverse_member)                                                       \
    {Q_CONVERT_RATE_BAND, offsetof(model_q_effects, member),                                       \
     offsetof(model_q_effects, inverse_member), MODEL_Q_RATE_FRAC, 30}
#define Q_ANGLE(member) {Q_CONVERT_ANGLE, offsetof(model_q_effects, member), 0u, MODEL_Q_ANGLE_FRAC, 0}
#define Q_NONE {Q_CONVERT_NONE, 0u, 0u, 0, 0}

static const effect_conversion effect_conversions[MODEL_EFFECT_COUNT] = {
#define MODEL_EFFECT(field, unit, kind, sign, q) q,
#include "effects.def"
#undef MODEL_EFFECT
};

static void *member_at(model_q_effects *q, size_t offset)
{
    return (unsigned char *)q + offset;
}

/* One row into *q: false when it does not fit its format. */
static bool convert_effect(const effect_conversion *c, double v, model_q_effects *q)
{
    switch (c->how) {
    case Q_CONVERT_SCALE:
        return make_scale(v, c->in_frac, c->out_frac, 1u, member_at(q, c->at));
    case Q_CONVERT_RATE_BAND: {
        q31_t *band = member_at(q, c->at);
        const bool ok = to_q(v, c->in_frac, band);
        const double rounded = ldexp((double)*band, -c->in_frac);
        return ok && make_scale(rounded > 0.0 ? 1.0 / rounded : 0.0, c->in_frac, c->out_frac, 1u,
                                member_at(q, c->inverse));
    }
    case Q_CONVERT_ANGLE:
        return to_q(remainder(v, 2.0 * PI), c->in_frac, member_at(q, c->at));
    case Q_CONVERT_NONE:
    default:
        return true;
    }
}

/* 0, MODEL_Q_ERANGE, or MODEL_Q_EUNSUPPORTED for a non-zero effect the
 * fixed-point model does not have. */
static int convert_effects(const model_effects *f, model_q_effects *q)
{
    memset(q, 0, sizeof *q);
    bool ok = true;
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        const double v = (double)model_effect_value(f, i);
        if (effect_conversions[i].how == Q_CONVERT_NONE && v != 0.0) {
            return MODEL_Q_EUNSUPPORTED;
        }
        ok = convert_effect(&effect_conversions[i], v, q) && ok;
    }
    return ok ? MODEL_OK : MODEL_Q_ERANGE;
}

/* sin and cos of |x| <= 1.6 in double from + - * / only, so the same bits
 * on every target: the Taylor series to x^29, below 1e-16 there. */
static void sincos_series(double x, double *s, double *c)
{
    const double z = x * x;
    double sin_term = x, cos_term = 1.0;
    *s = x;
    *c = 1.0;
    for (int n = 1; n <= 14; ++n) {
        sin_term *= -z / ((2.0 * n) * (2.0 * n + 1.0));
        cos_term *= -z / ((2.0 * n - 1.0) * (2.0 * n));
        *s += sin_term;
        *c += cos_term;
    }
}

/* The rig-only constants of the evaluation (model_q_aero). */
static bool convert_aero(const model_rig *r, model_q_aero *a)
{
    double s, c;
    sincos_series((double)r->sigma0_rad - (double)r->dalpha_rad, &s, &c);
    const double tan_sigma = s / c;
    bool ok = fabs(tan_sigma) < 2.0 && to_q(tan_sigma, 30, &a->tan_sigma_q30);
    const double lambda0 = (double)r->lambda0_rad;
    ok = ok && to_q(lambda0 + 2.65 / 57.3, 30, &a->lambda_g_q30);
    sincos_series(lambda0, &s, &c);
    ok = ok && to_q(1.1 / 5.11 * s, 31, &a->a_sin_q31) && to_q(1.1 / 5.11 * c, 33, &a->a_cos_q33);
    /* 4 (lambda0 - Lambda_e) by two double angles */
    sincos_series(lambda0 - 20.0 / 57.3, &s, &c);
    const double s2 = 2.0 * s * c, c2 = c * c - s * s;
    ok = ok && to_q(0.8 / 5.11 * (c2 * c2 - s2 * s2), 31, &a->gc_cos_q31) &&
         to_q(0.8 / 5.11 * (2.0 * s2 * c2), 31, &a->gc_sin_q31);
    return ok;
}

/* round(v 2^frac) in 64 bits; false when |v 2^frac| >= 2^62. */
static bool to_q63(double v, int frac, q63_t *out)
{
    const double scaled = round_half_away(ldexp(v, frac));
    const bool ok = fabs(scaled) < ldexp(1.0, 62);
    *out = ok ? (q63_t)scaled : 0;
    return ok;
}

/*
 * The rolling moment's Horner constants (model_q_cl): the coefficients
 * c_k of x^k (e_{k+1} for X_vb, e_k for phi), and the largest F with which
 * every level k >= 2, bounded by sum_{j >= k} |c_j| x_max^(j - k), fits 31
 * bits in Q(F + drop (k - 1)), and the sum (e0, e1 phi, both sides) 62.
 */
static bool convert_rolling_moment(const model_params *p, model_q_cl *cl)
{
    const bool vortex = p->form == MODEL_CL_VORTEX;
    const int x_frac = vortex ? MODEL_Q_X_FRAC : MODEL_Q_ANGLE_FRAC;
    const int drop = 32 - x_frac;
    const double x_max = ldexp(1.0, 31 - x_frac);
    const uint32_t n = p->order;
    double c[MODEL_MAX_ORDER + 1u] = {0.0}, bound[MODEL_MAX_ORDER + 2u];
    for (uint32_t k = 1u; k <= n; ++k) {
        c[k] = (double)p->e[vortex ? k + 1u : k];
    }
    bound[n + 1u] = 0.0;
    for (uint32_t k = n; k >= 1u; --k) {
        bound[k] = fabs(c[k]) + x_max * bound[k + 1u];
    }
    const double e1 = vortex ? fabs((double)p->e[1]) : 0.0;
    const double total = fabs((double)p->e[0]) + e1 * 8.0 + (vortex ? 2.0 : 1.0) * x_max * bound[1];
    int f = 40;
    bool fits = false;
    while (!fits && f + x_frac >= 30) {
        fits = ldexp(total, f + x_frac) < ldexp(1.0, 61);
        for (uint32_t k = 2u; k <= n; ++k) {
            fits = fits && ldexp(bound[k], f + drop * (int)(k - 1u)) < ldexp(1.0, 31) - 64.0;
        }
        f -= fits ? 0 : 1;
    }
    cl->form = p->form;
    cl->order = n;
    cl->shift = (uint32_t)(f + x_frac - MODEL_Q_CL_FRAC);
    bool ok = fits && to_q63((double)p->e[0], f + x_frac, &cl->e0) &&
              to_q(vortex ? (double)p->e[1] : 0.0, f + x_frac - MODEL_Q_ANGLE_FRAC, &cl->e1) &&
              to_q63(c[1], f + 32, &cl->first);
    if (ok) {
        cl->e0 += (q63_t)1 << (cl->shift - 1u);
    }
    for (uint32_t k = 2u; k <= MODEL_MAX_ORDER; ++k) {
        ok = ok && to_q(k <= n ? c[k] : 0.0, f + drop * (int)(k - 1u), &cl->horner[k - 2u]);
    }
    return ok;
}
static bool convert_envelope(const model_params *p, model_q_consts *k)
{
    k->has_envelope = p->has_envelope;
    if (!p->has_envelope) {
        return true;
    }
    /* An envelope wider than Q4.27 saturates to it: X_vb cannot leave it
     * without being flagged saturated anyway. */
    (void)to_q((double)p->envelope_r.min, MODEL_Q_X_FRAC, &k->envelope_r_min_q27);
    (void)to_q((double)p->envelope_r.max, MODEL_Q_X_FRAC, &k->envelope_r_max_q27);
    (void)to_q((double)p->envelope_l.min, MODEL_Q_X_FRAC, &k->envelope_l_min_q27);
    (void)to_q((double)p->envelope_l.max, MODEL_Q_X_FRAC, &k->envelope_l_max_q27);
    return true;
}

/* Whether a TORQUE row of effects.def is non-zero: model_q_effect_torque
 * is zero otherwise, and the step skips it. */
static bool any_effect_torque(const model_effects *f)
{
    bool any = false;
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        any = any || (model_effect_rows[i].kind == MODEL_EFFECT_TORQUE &&
                      model_effect_value(f, i) != REAL_C(0.0));
    }
    return any;
}

int model_q_consts_make(const model_params *p, double dt_s, model_q_consts *k)
{
    const int err = model_params_validate(p, dt_s);
    if (err != MODEL_OK) {
        return err;
    }
    double fraction;
    model_delay_split(p->T_s, dt_s, &k->delay_steps, &fraction);
    /* f < 1, so floor(f 2^31) fits; a fraction below 2^-31 reads as whole */
    k->delay_fraction_q31 = (q31_t)floor(fraction * 2147483648.0);
    if (k->delay_steps + (k->delay_fraction_q31 != 0 ? 1u : 0u) + 2u > MODEL_Q_DELAY_CAPACITY) {
        return MODEL_EDELAY_CAPACITY;
    }
    k->geometry = NULL;

    const model_rig *r = &p->rig;
    bool ok = convert_aero(r, &k->aero);

    const double l_ref = (double)r->l_ref_s;
    const double I_w = (double)r->I_w_kgm2;
    const double u_inf = (double)r->u_inf_mps;
    const double Q = 0.5 * (double)r->rho_kgpm3 * u_inf * u_inf * (double)r->s_w_m2 *
                     (double)r->b_w_m / I_w;
    const double c = dt_s * PI / p->T_s;
    const double x1_row[3] = {c, 0.0, 0.0}, x2_row[3] = {-c, dt_s * l_ref, dt_s};
    const double phi_row[3] = {dt_s, 0.0, 0.0};
    const double phidot_row[3] = {dt_s * Q, -dt_s * (double)r->f_c_kgm2ps / I_w, dt_s / I_w};
    const int x_fracs[3] = {MODEL_Q_VORTEX_FRAC, MODEL_Q_RATE_FRAC, MODEL_Q_P_FRAC};
    const int rate_fracs[3] = {MODEL_Q_RATE_FRAC, 0, 0};
    const int phidot_fracs[3] = {MODEL_Q_CL_FRAC, MODEL_Q_RATE_FRAC, MODEL_Q_TORQUE_FRAC};
    const double lref_row[3] = {l_ref, 0.0, 0.0};
    const double quasi_row[3] = {0.91 * l_ref, 0.0, 0.0};
    ok = ok && make_row(lref_row, rate_fracs, MODEL_Q_P_FRAC, &k->lref);
    ok = ok && make_row(quasi_row, rate_fracs, MODEL_Q_P_FRAC, &k->quasi_per_rate);
    ok = ok && make_row(x1_row, x_fracs, MODEL_Q_VORTEX_FRAC, &k->dt_x1) &&
         make_row(x2_row, x_fracs, MODEL_Q_VORTEX_FRAC, &k->dt_x2) &&
         make_row(phi_row, rate_fracs, MODEL_Q_ANGLE_FRAC, &k->dt_phi) &&
         make_row(phidot_row, phidot_fracs, MODEL_Q_RATE_FRAC, &k->dt_phidot);
    ok = ok && make_scale(dt_s * Q, MODEL_Q_CL_FRAC, MODEL_Q_RATE_FRAC, 1u, &k->dt_Q);
    ok = ok && make_scale(dt_s / I_w, MODEL_Q_TORQUE_FRAC, MODEL_Q_RATE_FRAC, 1u, &k->dt_inv_I);
    ok = ok && convert_rolling_moment(p, &k->cl) && convert_envelope(p, k);
    if (!ok) {
        return MODEL_Q_ERANGE;
    }
    k->effect_torque = any_effect_torque(&p->effects);
    return convert_effects(&p->effects, &k->effects);
}
