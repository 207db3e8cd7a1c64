/* The candidate effects (candidates.h). */
#include "ident/candidates.h"

#include <math.h>
#include <string.h>


static const candidate_info library[CANDIDATE_COUNT] = {
    {"coulomb_friction", "constant bearing torque opposing the motion, -T_c sign(phi')", 1u,
     {0.1, 0.0}},
    {"quadratic_damping", "damping torque growing with the square of the rate, -c_2 phi'|phi'|",
     1u, {0.01, 0.0}},
    {"gravity_imbalance", "off-axis centre of mass, -m g d sin(phi + phi_0)", 2u, {0.1, 0.1}},
    {"encoder_offset", "the encoder's zero is off: measured = phi + delta", 1u, {0.01, 0.0}},
    {"measurement_delay", "the angle arrives late: measured = phi(t - tau)", 1u, {0.01, 0.0}},
};

static const char *const value_names[CANDIDATE_COUNT][CANDIDATE_MAX_PARAMS] = {
    {"coulomb_Nm", NULL},
    {"quad_damping_Nms2", NULL},
    {"imbalance_Nm", "imbalance_phase_rad"},
    {"encoder_offset_rad", NULL},
    {"measurement_delay_s", NULL},
};

const candidate_info *candidate_get(candidate_kind kind)
{
    return kind < CANDIDATE_COUNT ? &library[kind] : NULL;
}

candidate_kind candidate_by_name(const char *name)
{
    for (int k = 0; k < CANDIDATE_COUNT; ++k) {
        if (strcmp(name, library[k].name) == 0) {
            return (candidate_kind)k;
        }
    }
    return CANDIDATE_NONE;
}

void candidate_project(candidate_kind kind, double *theta)
{
    if (kind == CANDIDATE_COULOMB || kind == CANDIDATE_QUADRATIC || kind == CANDIDATE_DELAY) {
        theta[0] = theta[0] > 0.0 ? theta[0] : 0.0;
    }
}

bool candidate_at_bound(candidate_kind kind, const double *theta)
{
    return (kind == CANDIDATE_COULOMB || kind == CANDIDATE_QUADRATIC ||
            kind == CANDIDATE_DELAY) && !(theta[0] > 0.0);
}

void candidate_apply(candidate_kind kind, const double *theta, double stiction_band,
                     model_effects *fx)
{
    double t[CANDIDATE_MAX_PARAMS] = {theta[0], kind == CANDIDATE_IMBALANCE ? theta[1] : 0.0};
    candidate_project(kind, t);
    switch (kind) {
    case CANDIDATE_COULOMB:
        fx->coulomb_Nm = (real_t)t[0];
        fx->stiction_band_radps = (real_t)stiction_band;
        break;
    case CANDIDATE_QUADRATIC:
        fx->quad_damping_Nms2 = (real_t)t[0];
        break;
    case CANDIDATE_IMBALANCE:
        /* -(A sin phi + B cos phi): linear in (A, B), so the fit is smooth
         * through zero size, where the phase is undefined. */
        fx->imbalance_Nm = (real_t)hypot(t[0], t[1]);
        fx->imbalance_phase_rad = (real_t)atan2(t[1], t[0]);
        break;
    case CANDIDATE_OFFSET:
        fx->encoder_offset_rad = (real_t)t[0];
        break;
    case CANDIDATE_DELAY:
        fx->measurement_delay_s = (real_t)t[0];
        break;
    default:
        break;
    }
}

size_t candidate_value_count(candidate_kind kind)
{
    return kind < CANDIDATE_COUNT ? library[kind].n_params : 0u;
}

const char *candidate_value_name(candidate_kind kind, size_t i)
{
    return kind < CANDIDATE_COUNT && i < CANDIDATE_MAX_PARAMS ? value_names[kind][i] : NULL;
}

void candidate_values(candidate_kind kind, const double *theta, const double *cov, double *value,
                      double *se)
{
    if (kind != CANDIDATE_IMBALANCE) {
        value[0] = theta[0] > 0.0 || kind == CANDIDATE_OFFSET ? theta[0] : 0.0;
        se[0] = sqrt(cov[0]);
        return;
    }
    const double A = theta[0], B = theta[1];
    const double r2 = A * A + B * B;
    const double r = sqrt(r2);
    value[0] = r;
    value[1] = atan2(B, A);
    if (!(r > 0.0)) {
        se[0] = se[1] = NAN;
        return;
    }
    /* Gradients of r and of the phase with respect to (A, B). */
    const double gr[2] = {A / r, B / r};
    const double gp[2] = {-B / r2, A / r2};
    double vr = 0.0, vp = 0.0;
    for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
            vr += gr[i] * cov[i * 2 + j] * gr[j];
            vp += gp[i] * cov[i * 2 + j] * gp[j];
        }
    }
    se[0] = sqrt(vr);
    se[1] = sqrt(vp);
}
