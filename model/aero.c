/*
 * Aerodynamics: angles (7), (9)-(11), static breakdown locations (12)-(18),
 * vortex terms (41)-(42) and the rolling moment (47) or (50).
 */
#include "model.h"
#include "rmath.h"

/* Constants of eqs. (13)-(16), in the paper's degrees-over-57.3 form. */
#define LAMBDA_E (REAL_C(20.0) / REAL_C(57.3))
#define LAMBDA_OFFSET (REAL_C(2.65) / REAL_C(57.3))
#define ALPHA_OFFSET (REAL_C(3.5) / REAL_C(57.3))

/* X_s of one side with sweep Lambda, both branches of eqs. (17)/(18). */
static real_t static_breakdown(real_t alpha, real_t lambda)
{
    const real_t A = REAL_C(1.1) * rm_sin(alpha) * rm_sin(lambda);
    const real_t B = REAL_C(4.0) * A;
    const real_t Gc = REAL_C(0.8) * rm_cos(REAL_C(4.0) * (lambda - LAMBDA_E));
    const real_t G = REAL_C(5.11) * (lambda + LAMBDA_OFFSET) * (alpha - ALPHA_OFFSET);
    const real_t C0 = G - B + A;
    const real_t D = B * B + REAL_C(4.0) * A * (C0 - Gc);
    const real_t root = rm_sqrt(D >= REAL_C(0.0) ? D : -D);
    return D >= REAL_C(0.0) ? (B - root) / (REAL_C(2.0) * A) : (B + root) / (REAL_C(2.0) * A);
}

static real_t rolling_moment(const model_params *p, real_t phi, real_t xvb_r, real_t xvb_l)
{
    const real_t *e = p->e;
    if (p->form == MODEL_CL_STATIC) {
        real_t poly = e[p->order];
        for (uint32_t i = p->order - 1u; i >= 1u; --i) {
            poly = poly * phi + e[i];
        }
        return e[0] + poly * phi;
    }
    real_t cl = e[0] + e[1] * phi;
    real_t pow_l = xvb_l;
    real_t pow_r = xvb_r;
    for (uint32_t i = 1u; i <= p->order; ++i) {
        cl += e[i + 1u] * (pow_l - pow_r);
        pow_l *= xvb_l;
        pow_r *= xvb_r;
    }
    return cl;
}

static bool outside(const model_range *r, real_t x)
{
    return !(x >= r->min && x <= r->max);
}

void model_evaluate(const model_params *p, real_t tan_sigma, real_t phi, real_t phidot, real_t x1,
                    model_eval *out)
{
    const real_t tan_alpha = rm_cos(phi) * tan_sigma;
    const real_t alpha = rm_atan(tan_alpha);
    const real_t d = rm_atan(tan_sigma * rm_sin(phi));
    const real_t lambda0 = p->rig.lambda0_rad;
    const real_t xs_r = static_breakdown(alpha, lambda0 + d);
    const real_t xs_l = static_breakdown(alpha, lambda0 - d);

    const real_t k_q = REAL_C(0.91) / tan_alpha;
    const real_t a = REAL_C(1.65) / tan_alpha;
    const real_t quasi = k_q * p->rig.l_ref_s * phidot;
    const real_t xvb_r = xs_r + xs_r * quasi + a * x1;
    const real_t xvb_l = xs_l - xs_l * quasi - a * x1;
    const real_t cl = rolling_moment(p, phi, xvb_r, xvb_l);

    uint32_t flags = 0u;
    if (!rm_isfinite(xvb_r) || !rm_isfinite(xvb_l) || !rm_isfinite(cl)) {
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
    out->alpha_rad = alpha;
    out->d_rad = d;
    out->xs_r = xs_r;
    out->xs_l = xs_l;
    out->xvb_r = xvb_r;
    out->xvb_l = xvb_l;
    out->cl = cl;
    out->flags = flags;
}
