#include "servo_q.h"

#include "fixed/model_q.h"
#include "hal_servo.h"

int servo_q_hold_make(double setpoint_rad, double bandwidth_radps, double inertia_kgm2,
                      double torque_limit_Nm, servo_q_hold *h)
{
    const double w = bandwidth_radps;
    const bool ok =
        w > 0.0 && inertia_kgm2 > 0.0 && torque_limit_Nm >= 0.0 &&
        model_q_from_double(setpoint_rad, MODEL_Q_ANGLE_FRAC, &h->setpoint_q28) &&
        model_q_scale_make(inertia_kgm2 * w * w, MODEL_Q_ANGLE_FRAC, MODEL_Q_TORQUE_FRAC,
                           &h->stiffness) &&
        model_q_scale_make(2.0 * inertia_kgm2 * w, MODEL_Q_RATE_FRAC, MODEL_Q_TORQUE_FRAC,
                           &h->damping) &&
        model_q_from_double(torque_limit_Nm, MODEL_Q_TORQUE_FRAC, &h->limit_q24);
    return ok ? 0 : MODEL_Q_ERANGE;
}

q31_t servo_q_hold_torque_I(const servo_q_hold *h, q31_t phi_q28, q31_t rate_q24,
                            bool *saturated)
{
    const q31_t error_q28 = q_sat((q63_t)phi_q28 - h->setpoint_q28);
    /* Summed in 64 bits: each term is below 2^62, the sum cannot wrap. */
    const q63_t u = -(q_scale_apply64(error_q28, h->stiffness) +
                      q_scale_apply64(rate_q24, h->damping));
    *saturated = u > h->limit_q24 || u < -(q63_t)h->limit_q24;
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
