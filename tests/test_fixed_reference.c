/* The float64 reference of tests/test_fixed_reference.h (compiled with
 * -DMODEL_REAL_DOUBLE: every symbol here gets the _f64 suffix). */
#include <math.h>

#include "model.h"
#include "test_fixed_reference.h"

/* The reference state holds a 16384-sample double delay line: static, so
 * that it is not on the stack. One test runs at a time. */
static model_state reference;
static model_params reference_params;

static int make_params(const fixed_ref_case *c, model_params *p)
{
    const int err = model_preset(c->preset, p);
    if (c->static_form) {
        p->form = MODEL_CL_STATIC;
        p->order = 3u;
        for (int i = 0; i < 4; ++i) {
            p->e[i] = c->static_e[i];
        }
    }
    if (c->given) {
        model_rig *r = &p->rig;
        real_t *rig[] = {&r->lambda0_rad, &r->sigma0_rad, &r->dalpha_rad, &r->b_w_m, &r->s_w_m2,
                         &r->u_inf_mps, &r->rho_kgpm3, &r->I_w_kgm2, &r->f_c_kgm2ps, &r->l_ref_s};
        for (int i = 0; i < 10; ++i) {
            *rig[i] = c->rig[i];
        }
        for (unsigned i = 0u; i < MODEL_MAX_COEFFS; ++i) {
            p->e[i] = c->e[i];
        }
    }
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        *model_effect_field(&p->effects, i) = c->effects[i];
    }
    return err;
}

int fixed_ref_trajectory(const fixed_ref_case *c, double dt_s, int integrator, double phi0,
                         uint32_t steps, double *phi, double *xvb_r, double *xvb_l)
{
    const int err = make_params(c, &reference_params);
    if (err != MODEL_OK) {
        return err;
    }
    const int init = model_init(&reference, &reference_params, dt_s, (model_integrator)integrator, phi0);
    if (init != MODEL_OK) {
        return init;
    }
    for (uint32_t i = 0u; i < steps; ++i) {
        model_step(&reference, 0.0);
        phi[i] = reference.x.phi;
        xvb_r[i] = reference.out.xvb_r;
        xvb_l[i] = reference.out.xvb_l;
    }
    return MODEL_OK;
}

void fixed_ref_evaluate(const fixed_ref_case *c, double phi, double phidot, double x1, double out[6])
{
    model_params p;
    (void)make_params(c, &p);
    const double sigma = p.rig.sigma0_rad - p.rig.dalpha_rad;
    model_eval ev;
    model_evaluate(&p, tan(sigma), phi, phidot, x1, &ev);
    out[0] = ev.alpha_rad;
    out[1] = ev.xs_r;
    out[2] = ev.xs_l;
    out[3] = ev.xvb_r;
    out[4] = ev.xvb_l;
    out[5] = ev.cl;
}

int fixed_ref_plant_start(const fixed_ref_case *c, double dt_s, double phi0)
{
    const int err = make_params(c, &reference_params);
    if (err != MODEL_OK) {
        return err;
    }
    return model_init(&reference, &reference_params, dt_s, MODEL_INTEGRATOR_RK4, phi0);
}

double fixed_ref_plant_step(double torque_Nm)
{
    model_step(&reference, torque_Nm);
    return reference.x.phi;
}

void fixed_ref_plant_state(double x[4])
{
    x[0] = reference.x.x1;
    x[1] = reference.x.x2;
    x[2] = reference.x.phi;
    x[3] = reference.x.phidot;
}
