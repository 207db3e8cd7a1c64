#include "servo_q.h"

#include "fixed/model_q.h"
#include "hal_servo.h"

int servo_q_hold_make(double setpoint_rad, double bandwidth_radps, const model_params *p,
                      double dt_s, double torque_limit_Nm, servo_q_hold *h)
{
    const model_rig *r = &p->rig;
    const double w = bandwidth_radps;
    const double I_w = (double)r->I_w_kgm2;
    const double u_inf = (double)r->u_inf_mps;
    /* I_w Q and I_w b of model.h's dynamics: the moment per unit C_l, the
     * bearing friction per unit rate. */
    const double moment_per_cl =
        0.5 * (double)r->rho_kgpm3 * u_inf * u_inf * (double)r->s_w_m2 * (double)r->b_w_m;
    const double friction = (double)r->f_c_kgm2ps;
    const bool ok =
        w > 0.0 && I_w > 0.0 && dt_s > 0.0 && torque_limit_Nm >= 0.0 &&
        model_q_from_double(setpoint_rad, MODEL_Q_ANGLE_FRAC, &h->setpoint_q28) &&
        model_q_scale_make(3.0 * I_w * w * w, MODEL_Q_ANGLE_FRAC, MODEL_Q_TORQUE_FRAC,
                           &h->stiffness) &&
        model_q_scale_make(3.0 * I_w * w - friction, MODEL_Q_RATE_FRAC, MODEL_Q_TORQUE_FRAC,
                           &h->damping) &&
        model_q_scale_make(I_w * w * w * w, MODEL_Q_ANGLE_FRAC, MODEL_Q_TORQUE_FRAC,
                           &h->integral) &&
        model_q_scale_make(moment_per_cl, MODEL_Q_CL_FRAC, MODEL_Q_TORQUE_FRAC, &h->aero) &&
        model_q_scale_make(dt_s, MODEL_Q_ANGLE_FRAC, MODEL_Q_ANGLE_FRAC, &h->dt) &&
        model_q_from_double(torque_limit_Nm, MODEL_Q_TORQUE_FRAC, &h->limit_q24);
    return ok ? 0 : MODEL_Q_ERANGE;
}

q31_t servo_q_hold_torque_I(const servo_q_hold *h, q31_t phi_q28, q31_t rate_q24, q31_t cl_q29,
                            q31_t effects_q24, q31_t *integral_q28, bool *saturated)
{
    const q31_t error_q28 = q_sat((q63_t)phi_q28 - h->setpoint_q28);
    /* Summed in 64 bits: each term is below 2^62, the sum cannot wrap. */
    const q63_t u = -(q_scale_apply64(error_q28, h->stiffness) +
                      q_scale_apply64(rate_q24, h->damping) +
                      q_scale_apply64(*integral_q28, h->integral) +
                      q_scale_apply64(cl_q29, h->aero) + (q63_t)effects_q24);
    *saturated = u > h->limit_q24 || u < -(q63_t)h->limit_q24;
    if (!*saturated) {
        *integral_q28 = q_sat((q63_t)*integral_q28 + q_scale_apply64(error_q28, h->dt));
    }
    if (u > h->limit_q24) {
        return h->limit_q24;
    }
    if (u < -(q63_t)h->limit_q24) {
        return -h->limit_q24;
    }
    return (q31_t)u;
}

int servo_q_duty_scale_make(double full_scale_Nm, q_scale *duty_per_Nm)
{
    if (!(full_scale_Nm > 0.0)) {
        return MODEL_Q_ERANGE;
    }
    return model_q_scale_make((double)HAL_SERVO_DUTY_MAX / full_scale_Nm, MODEL_Q_TORQUE_FRAC, 0,
                              duty_per_Nm)
               ? 0
               : MODEL_Q_ERANGE;
}

int32_t servo_q_duty_I(q31_t torque_q24, q_scale duty_per_Nm)
{
    const q63_t duty = q_scale_apply64(torque_q24, duty_per_Nm);
    if (duty > HAL_SERVO_DUTY_MAX) {
        return HAL_SERVO_DUTY_MAX;
    }
    if (duty < -HAL_SERVO_DUTY_MAX) {
        return -HAL_SERVO_DUTY_MAX;
    }
    return (int32_t)duty;
}
