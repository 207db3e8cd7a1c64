/*
 * Aerodynamics in fixed point: angles (7), (9)-(11), static breakdown
 * locations (12)-(18), vortex terms (41)-(42), rolling moment (47) or (50),
 * as model/aero.c. Formats: model_q.h.
 */
#include "model_q.h"
#include "qmath.h"

/* Constants of eqs. (12)-(16), the paper's degrees-over-57.3 form
 * (Lambda_e = 20/57.3 is folded into model_q_consts). */
#define LAMBDA_OFFSET_Q28 Q_LIT(2.65 / 57.3, 28)
#define ALPHA_OFFSET_Q28 Q_LIT(3.5 / 57.3, 28)
#define K_A_Q30 Q_LIT(1.1, 30)
#define K_GC_Q30 Q_LIT(0.8, 30)
#define K_G_Q28 Q_LIT(5.11, 28)
#define K_KQ_Q30 Q_LIT(0.91, 30)
#define K_A1_Q30 Q_LIT(1.65, 30)
#define ONE_Q28 ((q31_t)1 << 28)
#define TWO_Q27 ((q63_t)1 << 28)
#define SAT62 (((uint64_t)1 << 62) - 1u)
/* C_l is summed at 2^-40 and reported in Q2.29. */
#define CL_ACC_TO_Q29 11u

static q31_t sat_noting(q63_t x, uint32_t *flags)
{
    const q31_t y = q_sat(x);
    if (y != x) {
        *flags |= MODEL_Q_FLAG_SATURATED;
    }
    return y;
}

/*
 * X_s of one side with sweep Lambda, given sin(alpha), sin(Lambda) and
 * cos 4 (Lambda - Lambda_e). With B = 4 A, eqs. (15)-(18) give D = 4 A V
 * with V = G + A - Gc, and both branches become
 * X_s = 2 - sign(V) sqrt(|V| / |A|) (model_q.h).
 */
static q31_t static_breakdown_q27(q31_t alpha_q28, q31_t lambda_q28, q31_t sin_alpha_q30,
                                  q31_t sin_lambda_q30, q31_t cos4_q30, uint32_t *flags)
{
    const q31_t A_q30 = q_mul(K_A_Q30, q_mul(sin_alpha_q30, sin_lambda_q30, 30u), 30u);
    const q31_t sweep_q27 = q_mul(q_sat((q63_t)lambda_q28 + LAMBDA_OFFSET_Q28), K_G_Q28, 29u);
    const q63_t G_q55 = (q63_t)sweep_q27 * q_sat((q63_t)alpha_q28 - ALPHA_OFFSET_Q28);
    const q63_t Gc_q55 = q_round_shift((q63_t)cos4_q30 * K_GC_Q30, 5u);
    const q63_t V_q55 = G_q55 + (q63_t)A_q30 * ((q63_t)1 << 25) - Gc_q55;

    const uint64_t V_mag = V_q55 < 0 ? 0u - (uint64_t)V_q55 : (uint64_t)V_q55;
    const uint32_t A_mag = A_q30 < 0 ? 0u - (uint32_t)A_q30 : (uint32_t)A_q30;
    const uint64_t ratio_q54 = q_div_u64(V_mag, 55u, A_mag, 30u, 54u);
    if (ratio_q54 == SAT62) {
        *flags |= MODEL_Q_FLAG_SATURATED;
    }
    const q63_t root_q27 = (q63_t)q_sqrt_u64(ratio_q54);
    return sat_noting(V_q55 < 0 ? TWO_Q27 + root_q27 : TWO_Q27 - root_q27, flags);
}

/* sum_{i=1..order} c_i x^i at 2^-40; x^i is formed in the format the
 * coefficient's scale was made for (model_q.h: one shift of 31 per order). */
static q63_t power_series_q40(const q_scale *c, uint32_t order, q31_t x)
{
    q63_t sum = q_scale_apply64(x, c[0]);
    q31_t power = x;
    for (uint32_t i = 1u; i < order; ++i) {
        power = q_mul(power, x, 31u);
        sum += q_scale_apply64(power, c[i]);
    }
    return sum;
}

static q31_t rolling_moment_q29(const model_q_consts *k, q31_t phi_q28, q31_t xvb_r_q27,
                                q31_t xvb_l_q27, uint32_t *flags)
{
    q63_t cl_q40 = k->cl_e0_q40;
    if (k->form == MODEL_CL_STATIC) {
        cl_q40 += power_series_q40(k->cl_power, k->order, phi_q28);
    } else {
        cl_q40 += q_scale_apply64(phi_q28, k->cl_phi) +
                  power_series_q40(k->cl_power, k->order, xvb_l_q27) -
                  power_series_q40(k->cl_power, k->order, xvb_r_q27);
    }
    return sat_noting(q_round_shift(cl_q40, CL_ACC_TO_Q29), flags);
}

static bool outside(q31_t x, q31_t min, q31_t max)
{
    return x < min || x > max;
}

/* What each side's X_s needs of its sweep Lambda = lambda0 +- d. */
typedef struct {
    q31_t sin_lambda_q30;
    q31_t cos4_q30; /* cos 4 (Lambda - Lambda_e) */
} side_trig;

/*
 * Both sides from sin d, cos d and sin 4d, cos 4d by angle addition
 * (4 (Lambda - Lambda_e) = 4 (lambda0 - Lambda_e) +- 4d, the lambda0 part
 * converted at load). |d| < pi/2, so 4d fits Q3.28.
 */
static void side_trig_of(const model_q_consts *k, q31_t d_q28, side_trig *right, side_trig *left)
{
    q31_t sin_d_q30, cos_d_q30, sin_4d_q30, cos_4d_q30;
    q_sincos_q28(d_q28, &sin_d_q30, &cos_d_q30);
    q_sincos_q28(d_q28 * 4, &sin_4d_q30, &cos_4d_q30);
    const q63_t sc_q60 = (q63_t)k->sin_lambda0_q30 * cos_d_q30;
    const q63_t cs_q60 = (q63_t)k->cos_lambda0_q30 * sin_d_q30;
    const q63_t cc_q60 = (q63_t)k->cos_4lambda0_e_q30 * cos_4d_q30;
    const q63_t ss_q60 = (q63_t)k->sin_4lambda0_e_q30 * sin_4d_q30;
    right->sin_lambda_q30 = q_sat(q_round_shift(sc_q60 + cs_q60, 30u));
    right->cos4_q30 = q_sat(q_round_shift(cc_q60 - ss_q60, 30u));
    left->sin_lambda_q30 = q_sat(q_round_shift(sc_q60 - cs_q60, 30u));
    left->cos4_q30 = q_sat(q_round_shift(cc_q60 + ss_q60, 30u));
}

/* Eqs. (41)-(42): X_vb of both sides from X_s, k_q p and a x1. */
static void vortex_breakdown(const model_q_consts *k, q31_t tan_alpha_q28, q31_t phidot_q24,
                             q31_t x1_q34, model_q_eval *ev)
{
    const q31_t inv_tan_q24 = q_div(ONE_Q28, 28u, tan_alpha_q28, 28u, 24u);
    const q31_t k_q_q24 = q_mul(inv_tan_q24, K_KQ_Q30, 30u);
    const q31_t a_q24 = q_mul(inv_tan_q24, K_A1_Q30, 30u);
    if (inv_tan_q24 == INT32_MAX || inv_tan_q24 == -INT32_MAX || a_q24 == INT32_MAX ||
        a_q24 == INT32_MIN) {
        ev->flags |= MODEL_Q_FLAG_SATURATED;
    }
    const q31_t p_q31 = q_scale_apply(phidot_q24, k->lref);
    const q31_t quasi_q27 = q_mul(k_q_q24, p_q31, 28u);
    const q63_t a_x1_q27 = q_round_shift((q63_t)a_q24 * x1_q34, 31u);
    const q63_t r_quasi_q27 = q_round_shift((q63_t)ev->xs_r_q27 * quasi_q27, 27u);
    const q63_t l_quasi_q27 = q_round_shift((q63_t)ev->xs_l_q27 * quasi_q27, 27u);
    ev->xvb_r_q27 = sat_noting(ev->xs_r_q27 + r_quasi_q27 + a_x1_q27, &ev->flags);
    ev->xvb_l_q27 = sat_noting(ev->xs_l_q27 - l_quasi_q27 - a_x1_q27, &ev->flags);
}

void model_q_evaluate(const model_q_consts *k, q31_t phi_q28, q31_t phidot_q24, q31_t x1_q34,
                      model_q_eval *out)
{
    model_q_eval ev = {0};
    q31_t sin_phi_q30, cos_phi_q30;
    q_sincos_q28(phi_q28, &sin_phi_q30, &cos_phi_q30);
    const q31_t tan_alpha_q28 = q_mul(cos_phi_q30, k->tan_sigma_q28, 30u);
    ev.alpha_q28 = q_atan_q28(tan_alpha_q28);
    ev.d_q28 = q_atan_q28(q_mul(k->tan_sigma_q28, sin_phi_q30, 30u));
    const q31_t sin_alpha_q30 = q_sin_q28(ev.alpha_q28);
    side_trig right, left;
    side_trig_of(k, ev.d_q28, &right, &left);
    /* 0 < lambda0 < pi/2 and |d| < pi/2: the sweeps fit Q3.28. */
    ev.xs_r_q27 = static_breakdown_q27(ev.alpha_q28, k->lambda0_q28 + ev.d_q28, sin_alpha_q30,
                                       right.sin_lambda_q30, right.cos4_q30, &ev.flags);
    ev.xs_l_q27 = static_breakdown_q27(ev.alpha_q28, k->lambda0_q28 - ev.d_q28, sin_alpha_q30,
                                       left.sin_lambda_q30, left.cos4_q30, &ev.flags);
    vortex_breakdown(k, tan_alpha_q28, phidot_q24, x1_q34, &ev);
    ev.cl_q29 = rolling_moment_q29(k, phi_q28, ev.xvb_r_q27, ev.xvb_l_q27, &ev.flags);
    if (k->has_envelope) {
        if (outside(ev.xvb_r_q27, k->envelope_r_min_q27, k->envelope_r_max_q27)) {
            ev.flags |= MODEL_FLAG_ENVELOPE_R;
        }
        if (outside(ev.xvb_l_q27, k->envelope_l_min_q27, k->envelope_l_max_q27)) {
            ev.flags |= MODEL_FLAG_ENVELOPE_L;
        }
    }
    *out = ev;
}
