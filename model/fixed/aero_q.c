/*
 * Aerodynamics in fixed point: angles (7), (9)-(11), static breakdown
 * locations (12)-(18), vortex terms (41)-(42), rolling moment (47) or (50),
 * by the route of model/aero.c: one sine/cosine pair (of phi) and two
 * arctangents per evaluation, everything else from exact identities
 * (tan alpha = cos phi tan sigma, tan d = sin phi tan sigma; cos alpha,
 * cos d by a reciprocal square root; sin Lambda by angle addition,
 * cos 4 (Lambda - Lambda_e) by double angles; X_s = 2 -+ sqrt|V / A|),
 * with the rig-only constants prepared at load (model_q_aero) and C_l by
 * Horner in formats chosen at load (model_q_cl). Formats: model_q.h.
 */
#include <stddef.h>

#include "model_q.h"
#include "qmath.h"

#define ALPHA_OFFSET_Q30 Q_LIT(3.5 / 57.3, 30)
#define K_A1_Q30 Q_LIT(1.65, 30)
#define ONE_Q30 ((q31_t)1 << 30)
#define TWO_Q27 ((q63_t)1 << 28)

static q31_t sat_noting(q63_t x, uint32_t *flags)
{
    const q31_t y = q_sat(x);
    if (y != x) {
        *flags |= MODEL_Q_FLAG_SATURATED;
    }
    return y;
}

/* a b / 2^30 (truncated: at most 9.3e-10 low), for products known to fit. */
static q31_t mul_q30(q31_t a, q31_t b)
{
    return (q31_t)(q_mul64(a, b) >> 30);
}

/* a b / 2^30 rounded: the tangents, on which the angles and V rest. */
static q31_t mul_q30_rounded(q31_t a, q31_t b)
{
    return (q31_t)((q_mul64(a, b) + (1 << 29)) >> 30);
}

/* The leading 32 bits of x != 0 and the count of leading zeros. */
static uint32_t top32(uint64_t x, unsigned *zeros)
{
    const uint32_t hi = (uint32_t)(x >> 32);
    const uint32_t lo = (uint32_t)x;
    if (hi != 0u) {
        const unsigned z = q_clz32(hi);
        *zeros = z;
        return (hi << z) | ((lo >> 1) >> (31u - z));
    }
    const unsigned z = q_clz32(lo);
    *zeros = 32u + z;
    return lo << z;
}

static uint64_t magnitude64(q63_t x)
{
    return x < 0 ? 0u - (uint64_t)x : (uint64_t)x;
}

/*
 * X_s = 2 - sign(V) sqrt(|V / A|) (model_q.h) of V at 2^-v_frac and A at
 * 2^-a_frac (constants), as |V| / sqrt(|V| |A|): both normalised to
 * 32-bit mantissas, one reciprocal square root of their product, one
 * multiply.
 */
static inline __attribute__((always_inline)) q31_t static_breakdown_q27(q63_t V, q63_t A,
                                                                      int v_frac, int a_frac,
                                                                      uint32_t *flags)
{
    const uint64_t v = magnitude64(V);
    const uint64_t a = magnitude64(A);
    if (v == 0u) {
        return (q31_t)TWO_Q27;
    }
    uint64_t root = UINT32_MAX; /* beyond Q4.27: A = 0, or X_s >= 16 */
    if (a != 0u) {
        unsigned zv, za;
        const uint32_t mv = top32(v, &zv); /* |V| = mv 2^(32 - zv - v_frac) */
        const uint32_t ma = top32(a, &za);
        /* |V| |A| = M 2^n, M = m 2^-32 in [1/4, 1), n made even */
        uint32_t m = (uint32_t)(q_umul64(mv, ma) >> 32);
        int n = 128 - v_frac - a_frac - (int)(zv + za);
        if ((n & 1) != 0) {
            const bool high = (m >> 31) != 0u;
            m = high ? m >> 1 : m << 1;
            n += high ? 1 : -1;
        }
        /* X = |V| / sqrt(|V| |A|) = mv y 2^(2 - zv - v_frac - n/2), y = M^-1/2
         * in Q30: X in Q27 is the high word of mv y shifted right by s */
        const int s = (int)zv + n / 2 + v_frac - 61;
        const uint32_t high_word = (uint32_t)(q_umul64(mv, q_rsqrt_norm(m)) >> 32);
        if (s >= 32) {
            root = 0u;
        } else if (s >= 1) {
            root = ((uint64_t)(high_word >> (s - 1)) + 1u) >> 1;
        } else if (s == 0) {
            root = high_word;
        } else if (s == -1) {
            root = (uint64_t)high_word << 1;
        }
    }
    return sat_noting(V < 0 ? TWO_Q27 + (q63_t)root : TWO_Q27 - (q63_t)root, flags);
}

/*
 * x h(x) for the C_l polynomial h(x) = c_1 + c_2 x + ... + c_N x^(N-1), by
 * Horner: the levels above the first in 32 bits (one multiply-accumulate
 * each, formats from model_q_cl), the first in 64 bits (its rounding would
 * be the largest), in the accumulator's format.
 */
static inline __attribute__((always_inline)) q63_t horner(const model_q_cl *cl, q31_t x)
{
    const q31_t *c = cl->horner;
    q31_t h = cl->order >= 2u ? c[cl->order - 2u] : 0;
    switch (cl->order) {
    case 7u: h = q_mla_hi_floor(c[4], x, h); /* fall through */
    case 6u: h = q_mla_hi_floor(c[3], x, h); /* fall through */
    case 5u: h = q_mla_hi_floor(c[2], x, h); /* fall through */
    case 4u: h = q_mla_hi_floor(c[1], x, h); /* fall through */
    case 3u: h = q_mla_hi_floor(c[0], x, h); /* fall through */
    default: break;
    }
    const q63_t level1 = q_mla64(cl->first, x, h);
    const q31_t high = (q31_t)(level1 >> 32);
    const q31_t low_half = (q31_t)((uint32_t)level1 >> 1);
    return q_mla64(q_mul64(x, low_half) >> 31, x, high);
}

static inline __attribute__((always_inline)) q31_t rolling_moment_q29(const model_q_cl *cl, q31_t phi_q28, q31_t xvb_r_q27,
                                q31_t xvb_l_q27, uint32_t *flags)
{
    q63_t acc = cl->e0;
    if (cl->form == MODEL_CL_STATIC) {
        acc += horner(cl, phi_q28);
    } else {
        acc = q_mla64(acc, phi_q28, cl->e1) + horner(cl, xvb_l_q27) - horner(cl, xvb_r_q27);
    }
    return sat_noting(acc >> cl->shift, flags);
}

/* 1/sqrt(x) in Q1.30 of x in [1, 8) in Q3.28. */
static q31_t rsqrt_q28(uint32_t x_q28)
{
    const unsigned zeros = q_clz32(x_q28) & ~1u; /* 0 or 2 */
    return (q31_t)(q_rsqrt_norm(x_q28 << zeros) >> (2u - zeros / 2u));
}

/* 1/t in Q7.24 of t in Q1.30, saturated (|t| < 2^-7) and flagged. */
static inline __attribute__((always_inline)) q31_t reciprocal_q24(q31_t t_q30, uint32_t *flags)
{
    const uint32_t magnitude = t_q30 < 0 ? 0u - (uint32_t)t_q30 : (uint32_t)t_q30;
    const unsigned zeros = magnitude != 0u ? q_clz32(magnitude) : 32u;
    q31_t inverse = INT32_MAX;
    if (zeros < 8u) { /* 1/t = (1/M) 2^(zeros - 2), M = t 2^(zeros - 2) in [1/2, 1) */
        const unsigned shift = 8u - zeros;
        inverse = (q31_t)((q_recip_norm(magnitude << zeros) + (1u << (shift - 1u))) >> shift);
    } else {
        *flags |= MODEL_Q_FLAG_SATURATED;
    }
    return t_q30 < 0 ? -inverse : inverse;
}

/* Eqs. (41)-(42): X_vb of both sides from X_s, k_q p = 0.91 p / tan(alpha)
 * and a x1 = 1.65 x1 / tan(alpha). */
static inline __attribute__((always_inline)) void vortex_breakdown(const model_q_consts *k, q31_t tan_alpha_q30, q31_t phidot_q24,
                             q31_t x1_q34, model_q_eval *ev, uint32_t *flags)
{
    const q31_t inv_tan_q24 = reciprocal_q24(tan_alpha_q30, flags);
    const q31_t kp_q31 = model_q_row_apply1(&k->quasi_per_rate, phidot_q24); /* 0.91 p */
    const q31_t quasi_q27 = q_mul(inv_tan_q24, kp_q31, 28u);
    const q31_t a1_x1_q32 = (q31_t)(q_mul64(x1_q34, K_A1_Q30) >> 32); /* |1.65 x1| < 1/4 */
    const q63_t a_x1_q27 = q_round_shift(q_mul64(inv_tan_q24, a1_x1_q32), 29u);
    const q63_t r_quasi_q27 = q_round_shift(q_mul64(ev->xs_r_q27, quasi_q27), 27u);
    const q63_t l_quasi_q27 = q_round_shift(q_mul64(ev->xs_l_q27, quasi_q27), 27u);
    ev->xvb_r_q27 = sat_noting(ev->xs_r_q27 + r_quasi_q27 + a_x1_q27, flags);
    ev->xvb_l_q27 = sat_noting(ev->xs_l_q27 - l_quasi_q27 - a_x1_q27, flags);
}

static bool outside(q31_t x, q31_t min, q31_t max)
{
    return x < min || x > max;
}

/* The rig's geometry at one phi (model_q_geometry): alpha and d in Q3.28,
 * tan(alpha), and V, A of both sides at 2^-v_frac, 2^-a_frac. */
typedef struct {
    q31_t alpha_q28, d_q28, tan_alpha_q30;
    q63_t v_r, a_r, v_l, a_l;
} geometry_at;

#define DIRECT_V_FRAC 61
#define DIRECT_A_FRAC 61

/*
 * The geometry from sin(phi), cos(phi), alpha and d returned in Q1.30 as
 * well, V and A at 2^-61: tan alpha = cos phi tan sigma, tan d = sin phi
 * tan sigma, two atans, cos alpha, cos d by a reciprocal square root.
 */
static inline __attribute__((always_inline)) void geometry_direct(const model_q_aero *g, q31_t sin_phi_q30, q31_t cos_phi_q30,
                            geometry_at *at, q31_t *d_q30_out)
{
    /* |tan sigma| < 2 (model_q_consts_make): both tangents fit Q1.30 */
    const q31_t tan_alpha_q30 = mul_q30_rounded(cos_phi_q30, g->tan_sigma_q30);
    const q31_t tan_d_q30 = mul_q30_rounded(sin_phi_q30, g->tan_sigma_q30);
    const q31_t alpha_q30 = q_atan_q30(tan_alpha_q30);
    const q31_t d_q30 = q_atan_q30(tan_d_q30);
    at->alpha_q28 = (alpha_q30 + 2) >> 2;
    at->d_q28 = (d_q30 + 2) >> 2;
    at->tan_alpha_q30 = tan_alpha_q30;
    *d_q30_out = d_q30;

    /* cos alpha, cos d = (1 + tan^2)^-1/2; sin(alpha) cos(d) */
    const q63_t tan2_d_q60 = q_mul64(tan_d_q30, tan_d_q30);
    const q31_t cos_alpha_q30 =
        rsqrt_q28((uint32_t)((q_mul64(tan_alpha_q30, tan_alpha_q30) >> 32) + (1 << 28)));
    const q31_t cos_d_q30 = rsqrt_q28((uint32_t)((tan2_d_q60 >> 32) + (1 << 28)));
    const q31_t sa_cd_q30 = mul_q30(mul_q30(tan_alpha_q30, cos_alpha_q30), cos_d_q30);
    /* cos 2d = 2 cos^2 d - 1, sin 2d = 2 tan d cos^2 d, and once more
     * (truncated: they enter V times 0.8/5.11) */
    const q31_t cos2_d_q30 = mul_q30(cos_d_q30, cos_d_q30);
    const q31_t cos_2d_q30 = cos2_d_q30 + (cos2_d_q30 - ONE_Q30);
    const q31_t sin_2d_q30 = (q31_t)(q_mul64(tan_d_q30, cos2_d_q30) >> 29);
    const q31_t sin_4d_q30 = (q31_t)(q_mul64(sin_2d_q30, cos_2d_q30) >> 29);
    const q31_t cos_4d_q30 = ONE_Q30 - (q31_t)(q_mul64(sin_2d_q30, sin_2d_q30) >> 29);

    /* All of eqs. (12)-(16) over 5.11 (model_q_aero), at 2^-61, split
     * into the parts even and odd in d: right = even + odd, left = even - odd.
     * A = sin(alpha) cos(d) (a_sin +- a_cos tan d). */
    const q31_t g_alpha_q30 = alpha_q30 - ALPHA_OFFSET_Q30;
    const q31_t a_cos_tan_d_q31 = q_mla_hi(0, g->a_cos_q33, tan_d_q30);
    const q63_t a_even = q_mul64(sa_cd_q30, g->a_sin_q31);
    const q63_t a_odd = q_mul64(sa_cd_q30, a_cos_tan_d_q31);
    const q63_t g_even = q_mul64(g->lambda_g_q30, g_alpha_q30);
    const q63_t g_odd = q_mul64(d_q30, g_alpha_q30);
    const q63_t v_even = q_mla64(a_even + 2 * g_even, g->gc_cos_q31, -cos_4d_q30);
    const q63_t v_odd = q_mla64(a_odd + 2 * g_odd, g->gc_sin_q31, sin_4d_q30);
    at->v_r = v_even + v_odd;
    at->a_r = a_even + a_odd;
    at->v_l = v_even - v_odd;
    at->a_l = a_even - a_odd;
}

#define NODES MODEL_Q_GEOMETRY_NODES
_Static_assert(MODEL_Q_GEOMETRY_NODES == Q_SIN_TABLE_SIZE, "the geometry's grid is the sine table's");

/* round(x 2^-shift) into 32 bits; false when it is not inside (-limit, limit). */
static bool narrow(q63_t x, unsigned shift, int32_t limit, q31_t *out)
{
    const q63_t y = q_round_shift(x, shift);
    *out = (q31_t)y;
    return y < limit && y > -limit;
}

/* The geometry at one node into its record, V and A still at 2^-61; out
 * of line, so that its temporaries share the evaluation's stack slots
 * (inlined into the loop below GCC gave it 2 KB of them on the M0). */
static __attribute__((noinline)) void node_geometry(const model_q_aero *g, q31_t sin_q31,
                                                    q31_t cos_q31, model_q_geometry_node *n,
                                                    geometry_at *at)
{
    geometry_direct(g, (sin_q31 >> 1) + (sin_q31 & 1), (cos_q31 >> 1) + (cos_q31 & 1), at,
                    &n->d_q30);
    n->tan_alpha_q30 = at->tan_alpha_q30;
}

int model_q_geometry_make(model_q_consts *k, model_q_geometry *t)
{
    k->geometry = NULL;
    model_q_geometry_node *n = t->entry;
    bool ok = true;
    for (uint32_t e = 0u; e < MODEL_Q_GEOMETRY_ENTRIES; ++e) {
        const uint32_t node = (e + NODES - 2u) & (NODES - 1u);
        /* sin and cos at the node itself, from the table in Q31 */
        const q31_t sin_q31 = q_sin_table[node];
        const q31_t cos_q31 = q_sin_table[(node + NODES / 4u) & (NODES - 1u)];
        geometry_at at;
        node_geometry(&k->aero, sin_q31, cos_q31, &n[e], &at);
        ok = narrow(at.v_r, DIRECT_V_FRAC - 31, INT32_MAX, &n[e].v_q31) &&
             narrow(at.a_r, DIRECT_A_FRAC - 33, INT32_MAX, &n[e].a_q33) && ok;
    }
    /* the slope by the fourth-order central difference; the end entries
     * are the same nodes as entries 512 .. 515 and 0 .. 3 */
    for (uint32_t e = 2u; e < NODES + 2u; ++e) {
        const q63_t twelve_slopes = (q63_t)n[e - 2u].v_q31 - n[e + 2u].v_q31 +
                                    8 * ((q63_t)n[e + 1u].v_q31 - n[e - 1u].v_q31);
        n[e].v_slope_q31 = (q31_t)(twelve_slopes / 12);
    }
    for (uint32_t e = 0u; e < 2u; ++e) {
        n[e].v_slope_q31 = n[e + NODES].v_slope_q31;
        n[e + NODES + 2u].v_slope_q31 = n[e + 2u].v_slope_q31;
    }
    if (!ok) {
        return MODEL_Q_ERANGE;
    }
    k->geometry = t;
    return MODEL_OK;
}

/* (a b) / 2^30 of unsigned a, b, truncated. */
static inline uint32_t umul_q30(uint32_t a, uint32_t b)
{
    return (uint32_t)(q_umul64(a, b) >> 30);
}

/* Loads stay beside their multiplies (GCC hoists them otherwise, and
 * spills them). */
#define KEEP_ORDER() __asm__ volatile("" ::: "memory")

#define TABLE_V_FRAC 61
#define TABLE_A_FRAC 63

/*
 * The geometry at phi = (k + x) 2 pi/512, x in [0, 1), from the table:
 * d, tan alpha and A by the cubic through the nodes k - 1 .. k + 2 (its
 * Lagrange weights in Q1.30, the weight of node k made so that they sum
 * to 1 exactly), V by the cubic Hermite on nodes k, k + 1 (weights in
 * Q1.30). V and A at 2^-61 and 2^-63 (the table's Q0.31 and times
 * Q1.30); the left side at -phi: node -(k + j) for k + j.
 */
static inline __attribute__((always_inline)) void geometry_interpolated(
    const model_q_geometry *t, q31_t phi_q28, bool outputs, geometry_at *at)
{
    const q63_t position = q_mul64(phi_q28, Q_TABLE_STEPS_PER_RAD_Q24); /* nodes at 2^-52 */
    const uint32_t high = (uint32_t)(position >> 32);
    const uint32_t k = (uint32_t)((int32_t)high >> 20) & (NODES - 1u);
    const uint32_t x = ((high << 10) | ((uint32_t)position >> 22)) & (ONE_Q30 - 1u);
    const uint32_t x_less_x2 = umul_q30(x, ONE_Q30 - x);
    const uint32_t sixth = (uint32_t)(q_umul64(x_less_x2, 0xAAAAAAABu) >> 34);
    const uint32_t two_less_x = 2u * ONE_Q30 - x;
    const uint32_t w_before = umul_q30(sixth, two_less_x); /* -x (1 - x) (2 - x) / 6 */
    const uint32_t w_last = umul_q30(sixth, ONE_Q30 + x);  /* -x (1 - x) (1 + x) / 6 */
    const uint32_t w_next = umul_q30((uint32_t)(q_umul64(x, ONE_Q30 + x) >> 31), two_less_x);
    const q31_t w0 = -(q31_t)w_before, w1 = (q31_t)(ONE_Q30 + w_before + w_last - w_next);
    const q31_t w2 = (q31_t)w_next, w3 = -(q31_t)w_last;
    /* Hermite: 3x^2 - 2x^3 on node k + 1, x (1 - x)^2 and -x^2 (1 - x) on the slopes */
    const uint32_t h_next = umul_q30(umul_q30(x, x), 3u * ONE_Q30 - 2u * x);
    const q31_t h_at = (q31_t)(ONE_Q30 - h_next);
    const q31_t h_slope_at = (q31_t)umul_q30(x_less_x2, ONE_Q30 - x);
    const q31_t h_slope_next = -(q31_t)umul_q30(x_less_x2, x);

    const model_q_geometry_node *n = &t->entry[k + 1u];
    const model_q_geometry_node *m = &t->entry[NODES + 1u - k]; /* -phi lies between nodes -k - 1, -k */
    const model_q_geometry_node *a = &t->entry[((k - NODES / 4u) & (NODES - 1u)) + 1u];
    if (outputs) {
        at->d_q28 = (q31_t)(q_mla64(q_mla64(q_mla64(q_mla64((q63_t)1 << 31, n[0].d_q30, w0), n[1].d_q30,
                                                    w1), n[2].d_q30, w2), n[3].d_q30, w3) >> 32);
        KEEP_ORDER();
        /* alpha(phi) = -d(phi - pi/2) */
        at->alpha_q28 = (q31_t)(q_mla64(q_mla64(q_mla64(q_mla64((q63_t)1 << 31, a[0].d_q30, -w0),
                                                         a[1].d_q30, -w1), a[2].d_q30, -w2),
                                        a[3].d_q30, -w3) >> 32);
        KEEP_ORDER();
    }
    at->tan_alpha_q30 = (q31_t)(q_mla64(q_mla64(q_mla64(q_mla64((q63_t)1 << 29, n[0].tan_alpha_q30, w0),
                                                         n[1].tan_alpha_q30, w1),
                                                 n[2].tan_alpha_q30, w2),
                                         n[3].tan_alpha_q30, w3) >> 30);
    KEEP_ORDER();
    at->a_r = q_mla64(q_mla64(q_mla64(q_mul64(n[0].a_q33, w0), n[1].a_q33, w1), n[2].a_q33, w2),
                      n[3].a_q33, w3);
    KEEP_ORDER();
    at->a_l = q_mla64(q_mla64(q_mla64(q_mul64(m[2].a_q33, w0), m[1].a_q33, w1), m[0].a_q33, w2),
                      m[-1].a_q33, w3);
    KEEP_ORDER();
    at->v_r = q_mla64(q_mla64(q_mla64(q_mul64(n[1].v_q31, h_at), n[2].v_q31, (q31_t)h_next),
                              n[1].v_slope_q31, h_slope_at), n[2].v_slope_q31, h_slope_next);
    KEEP_ORDER();
    at->v_l = q_mla64(q_mla64(q_mla64(q_mul64(m[1].v_q31, h_at), m[0].v_q31, (q31_t)h_next),
                              m[1].v_slope_q31, -h_slope_at), m[0].v_slope_q31, -h_slope_next);
}

/* The rest of the evaluation from the geometry at phi. */
static inline __attribute__((always_inline)) void evaluate_from(
    const model_q_consts *k, const geometry_at *at, int v_frac, int a_frac, q31_t phi_q28,
    q31_t phidot_q24, q31_t x1_q34, bool outputs, model_q_eval *out)
{
    uint32_t flags = 0u;
    if (outputs) {
        out->alpha_q28 = at->alpha_q28;
        out->d_q28 = at->d_q28;
    }
    out->xs_r_q27 = static_breakdown_q27(at->v_r, at->a_r, v_frac, a_frac, &flags);
    out->xs_l_q27 = static_breakdown_q27(at->v_l, at->a_l, v_frac, a_frac, &flags);
    vortex_breakdown(k, at->tan_alpha_q30, phidot_q24, x1_q34, out, &flags);
    out->cl_q29 = rolling_moment_q29(&k->cl, phi_q28, out->xvb_r_q27, out->xvb_l_q27, &flags);
    if (outputs && k->has_envelope) {
        if (outside(out->xvb_r_q27, k->envelope_r_min_q27, k->envelope_r_max_q27)) {
            flags |= MODEL_FLAG_ENVELOPE_R;
        }
        if (outside(out->xvb_l_q27, k->envelope_l_min_q27, k->envelope_l_max_q27)) {
            flags |= MODEL_FLAG_ENVELOPE_L;
        }
    }
    out->flags = flags;
}

/* The evaluation, or (outputs false) only what C_l needs: alpha, d and
 * the flags are then left out, C_l has the same bits. */
static inline __attribute__((always_inline)) void evaluate(const model_q_consts *k, q31_t phi_q28,
                                                           q31_t phidot_q24, q31_t x1_q34,
                                                           bool outputs, model_q_eval *out)
{
    geometry_at at;
    if (k->geometry != NULL) {
        geometry_interpolated(k->geometry, phi_q28, outputs, &at);
        evaluate_from(k, &at, TABLE_V_FRAC, TABLE_A_FRAC, phi_q28, phidot_q24, x1_q34, outputs,
                      out);
        return;
    }
    q31_t sin_phi_q30, cos_phi_q30, d_q30;
    q_sincos_q28(phi_q28, &sin_phi_q30, &cos_phi_q30);
    geometry_direct(&k->aero, sin_phi_q30, cos_phi_q30, &at, &d_q30);
    evaluate_from(k, &at, DIRECT_V_FRAC, DIRECT_A_FRAC, phi_q28, phidot_q24, x1_q34, outputs, out);
}

void model_q_evaluate(const model_q_consts *restrict k, q31_t phi_q28, q31_t phidot_q24,
                      q31_t x1_q34, model_q_eval *restrict out)
{
    evaluate(k, phi_q28, phidot_q24, x1_q34, true, out);
}

q31_t model_q_rolling_moment(const model_q_consts *k, q31_t phi_q28, q31_t phidot_q24,
                             q31_t x1_q34)
{
    model_q_eval ev;
    evaluate(k, phi_q28, phidot_q24, x1_q34, false, &ev);
    return ev.cl_q29;
}
