/*
 * Aerodynamics: angles (7), (9)-(11), static breakdown locations (12)-(18),
 * vortex terms (41)-(42) and the rolling moment (47) or (50).
 *
 * The evaluation runs once per control step on the board, so it is written
 * around one sine/cosine pair (of phi) and two arctangents, from exact
 * identities (docs/performance.md):
 *   tan(alpha) = cos(phi) tan(sigma),  tan(d) = sin(phi) tan(sigma);
 *   sin(alpha) = tan(alpha) / sqrt(1 + tan^2(alpha)), and likewise cos(d),
 *   sin(d), so sin(Lambda) = sin(lambda0 +- d) by angle addition;
 *   cos(4 (Lambda - Lambda_e)) from cos(4d), sin(4d) by double angles;
 *   with D = 4 A E, E = A + G - Gc, eqs. (17)/(18) become
 *   X_s = 2 - sign(E) sqrt(|E / A|) (both branches, any sign of A).
 * alpha and d themselves are needed linearly in G: the two arctangents.
 * The float64 build takes the same route with libm's functions.
 */
#include "model.h"
#include "rmath.h"

/* Constants of eqs. (13)-(16), in the paper's degrees-over-57.3 form. */
#define LAMBDA_E (REAL_C(20.0) / REAL_C(57.3))
#define LAMBDA_OFFSET (REAL_C(2.65) / REAL_C(57.3))
#define ALPHA_OFFSET (REAL_C(3.5) / REAL_C(57.3))

void model_aero_prepare(const model_params *p, real_t tan_sigma, model_aero_consts *aero)
{
    const real_t lambda0 = p->rig.lambda0_rad;
    real_t s0;
    real_t c0;
    real_t s4;
    real_t c4;
    rm_sincos(lambda0, &s0, &c0);
    rm_sincos(REAL_C(4.0) * (lambda0 - LAMBDA_E), &s4, &c4);
    aero->tan_sigma = tan_sigma;
    aero->a_sin_lambda0 = (REAL_C(1.1) / REAL_C(5.11)) * s0;
    aero->a_cos_lambda0 = (REAL_C(1.1) / REAL_C(5.11)) * c0;
    aero->gc_cos = (REAL_C(0.8) / REAL_C(5.11)) * c4;
    aero->gc_sin = (REAL_C(0.8) / REAL_C(5.11)) * s4;
    aero->lambda_g = lambda0 + LAMBDA_OFFSET;
    aero->quasi_per_rate = REAL_C(0.91) * p->rig.l_ref_s;
    aero->fast_phi_max = rm_fabs(tan_sigma) <= RM_ATAN_SMALL_MAX ? RM_SINCOS_TABLE_MAX : REAL_C(-1.0);
}

/* X_s of one side from A (eq. 12) and E = A + G - Gc, or both scaled by one
 * positive factor. */
static inline real_t static_breakdown(real_t A, real_t E)
{
    const real_t root = rm_sqrt(rm_fabs(E / A));
    return E >= REAL_C(0.0) ? REAL_C(2.0) - root : REAL_C(2.0) + root;
}

/* e0 + e1 phi + sum_{i=1..N} e_{i+1} (L^i - R^i) by Horner, or eq. (50). */
static real_t rolling_moment(const model_params *p, real_t phi, real_t xvb_r, real_t xvb_l)
{
    const real_t *e = p->e;
    const uint32_t n = p->order;
    if (p->form == MODEL_CL_STATIC) {
        real_t poly = e[n];
        for (uint32_t i = n - 1u; i >= 1u; --i) {
            poly = poly * phi + e[i];
        }
        return e[0] + poly * phi;
    }
    real_t hl = e[n + 1u];
    real_t hr = e[n + 1u];
    /* Horner from e[n] down to e[2], unrolled: a loop costs the board
     * three instructions per order in counting and branching alone. */
#define HORNER_STEP(i)                \
    hl = hl * xvb_l + e[i];           \
    hr = hr * xvb_r + e[i]
    switch (n) {
    case 7u: HORNER_STEP(7u); /* fall through */
    case 6u: HORNER_STEP(6u); /* fall through */
    case 5u: HORNER_STEP(5u); /* fall through */
    case 4u: HORNER_STEP(4u); /* fall through */
    case 3u: HORNER_STEP(3u); /* fall through */
    case 2u: HORNER_STEP(2u); /* fall through */
    default: break;
    }
#undef HORNER_STEP
    return (e[0] + e[1] * phi) + (hl * xvb_l - hr * xvb_r);
}

static bool outside(const model_range *r, real_t x)
{
    return !(x >= r->min && x <= r->max);
}

void model_evaluate_prepared(const model_params *restrict p, const model_aero_consts *restrict k,
                             real_t phi, real_t phidot, real_t x1, model_eval *restrict out)
{
    real_t sin_phi;
    real_t cos_phi;
    real_t alpha;
    real_t d;
    real_t tan_alpha;
    real_t tan_d;
    if (__builtin_expect(rm_fabs(phi) <= k->fast_phi_max, 1)) {
        rm_sincos_small(phi, &sin_phi, &cos_phi);
        tan_alpha = cos_phi * k->tan_sigma;
        tan_d = sin_phi * k->tan_sigma;
        alpha = rm_atan_small(tan_alpha);
        d = rm_atan_small(tan_d);
    } else {
        rm_sincos(phi, &sin_phi, &cos_phi);
        tan_alpha = cos_phi * k->tan_sigma;
        tan_d = sin_phi * k->tan_sigma;
        alpha = rm_atan(tan_alpha);
        d = rm_atan(tan_d);
    }

    /* Stored as soon as known: fewer values live, no callee-saved
     * registers to save. */
    out->alpha_rad = alpha;
    out->d_rad = d;

    /* A, G, Gc all divided by 5.11 (model_aero_prepare): E / A and the
     * sign of E are unchanged, and G needs no multiplication by 5.11. */
    const real_t sec2_d = REAL_C(1.0) + tan_d * tan_d;
    /* sin(alpha) cos(d) = tan(alpha) / sqrt((1 + tan^2 alpha)(1 + tan^2 d)) */
    const real_t sa_cd =
        tan_alpha / rm_sqrt((REAL_C(1.0) + tan_alpha * tan_alpha) * sec2_d);
    /* 1.1 sin(alpha) sin(lambda0 +- d) = sin(alpha) cos(d) (a_sin +- a_cos tan(d)). */
    const real_t a_even = sa_cd * k->a_sin_lambda0;
    const real_t a_odd = sa_cd * (k->a_cos_lambda0 * tan_d);
    /* cos(4 (Lambda - Lambda_e)) = cos(4 beta +- 4 d), beta = lambda0 -
     * Lambda_e, with cos(2d) = 2 cos^2 d - 1, sin(2d) = 2 tan(d)
     * cos^2 d and the double angles once more. */
    const real_t cos2_d = REAL_C(1.0) / sec2_d;
    const real_t cos_2d = (cos2_d + cos2_d) - REAL_C(1.0);
    const real_t sin_2d = (tan_d + tan_d) * cos2_d;
    const real_t twice_sin_2d = sin_2d + sin_2d;
    const real_t cos_4d = REAL_C(1.0) - twice_sin_2d * sin_2d;
    const real_t sin_4d = twice_sin_2d * cos_2d;
    /* E = A + G - Gc, split into the parts even and odd in d:
     * E_r = E_even + E_odd, E_l = E_even - E_odd. */
    const real_t g_alpha = alpha - ALPHA_OFFSET;
    const real_t e_even = (a_even + g_alpha * k->lambda_g) - k->gc_cos * cos_4d;
    const real_t e_odd = (a_odd + g_alpha * d) + k->gc_sin * sin_4d;
    const real_t xs_r = static_breakdown(a_even + a_odd, e_even + e_odd);
    const real_t xs_l = static_breakdown(a_even - a_odd, e_even - e_odd);
    out->xs_r = xs_r;
    out->xs_l = xs_l;

    /* k_q = 0.91 / tan(alpha), a = 1.65 / tan(alpha): one reciprocal. */
    const real_t inv_tan_alpha = REAL_C(1.0) / tan_alpha;
    const real_t quasi = k->quasi_per_rate * phidot * inv_tan_alpha;
    const real_t unsteady = REAL_C(1.65) * inv_tan_alpha * x1;
    const real_t xvb_r = xs_r + xs_r * quasi + unsteady;
    const real_t xvb_l = xs_l - xs_l * quasi - unsteady;
    out->xvb_r = xvb_r;
    out->xvb_l = xvb_l;
    const real_t cl = rolling_moment(p, phi, xvb_r, xvb_l);

    /* In the vortex form a non-finite X_vb makes C_l non-finite (an inf
     * times a coefficient is inf, or NaN when it is 0), so C_l alone tells;
     * cl - cl is 0 exactly when cl is finite. */
    uint32_t flags = 0u;
    if (!(cl - cl == REAL_C(0.0)) ||
        (p->form == MODEL_CL_STATIC && !(rm_isfinite(xvb_r) && rm_isfinite(xvb_l)))) {
        flags |= MODEL_FLAG_NONFINITE;
    }
    if (p->has_envelope) {
        if (outside(&p->envelope_r, xvb_r)) {
            flags |= MODEL_FLAG_ENVELOPE_R;
        }
        if (outside(&p->envelope_l, xvb_l)) {
            flags |= MODEL_FLAG_ENVELOPE_L;
        }
    }
    out->cl = cl;
    out->flags = flags;
}

void model_evaluate(const model_params *p, real_t tan_sigma, real_t phi, real_t phidot, real_t x1,
                    model_eval *out)
{
    model_aero_consts k;
    model_aero_prepare(p, tan_sigma, &k);
    model_evaluate_prepared(p, &k, phi, phidot, x1, out);
}
