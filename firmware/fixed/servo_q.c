#include "servo_q.h"

#include <math.h>

#include "fixed/qmath.h"
#include "hal_servo.h"

#define PI 3.14159265358979323846
#define PI_Q28 Q_LIT(PI, 28)
#define TWO_PI_Q28 Q_LIT(2.0 * PI, 28)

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

int servo_q_command_make(const servo_command *c, const model_params *p, double dt_s,
                         double torque_limit_Nm, servo_q_command *q)
{
    *q = (servo_q_command){.mode = c->mode,
                           .phase_sweep = {0, 1u},
                           .bit_ticks = c->bit_ticks != 0u ? c->bit_ticks : 1u};
    if (!(dt_s > 0.0) ||
        !model_q_from_double(torque_limit_Nm, MODEL_Q_TORQUE_FRAC, &q->hold.limit_q24)) {
        return MODEL_Q_ERANGE;
    }
    if (c->mode == SERVO_HOLD) {
        return servo_q_hold_make((double)c->setpoint_rad, (double)c->bandwidth_radps, p, dt_s,
                                 torque_limit_Nm, &q->hold);
    }
    if (c->mode == SERVO_OFF) {
        return 0;
    }
    /* step, chirp, prbs */
    const double duration_ticks = ceil((double)c->duration_s / dt_s);
    bool ok = model_q_from_double((double)c->amplitude_Nm, MODEL_Q_TORQUE_FRAC,
                                  &q->amplitude_q24) &&
              duration_ticks >= 0.0 && duration_ticks < 4294967295.0;
    q->duration_ticks = ok ? (uint32_t)duration_ticks : 0u;
    if (c->mode == SERVO_CHIRP) {
        /* f = f0 + (f1 - f0) k dt / D at tick k: the phase step 2 pi f dt */
        const double sweep_per_tick = 2.0 * PI * ((double)c->f1_hz - (double)c->f0_hz) * dt_s *
                                      dt_s / (double)c->duration_s;
        ok = ok && c->duration_s > 0.0f &&
             model_q_from_double(2.0 * PI * (double)c->f0_hz * dt_s, MODEL_Q_ANGLE_FRAC,
                                 &q->phase_step_q28) &&
             (sweep_per_tick == 0.0 ||
              model_q_scale_make(sweep_per_tick, 0, MODEL_Q_ANGLE_FRAC, &q->phase_sweep));
    }
    return ok ? 0 : MODEL_Q_ERANGE;
}

void servo_q_start_T(servo_q *s, const servo_q_command *cmd)
{
    s->cmd = *cmd;
    s->ticks = 0u;
    s->phase_q28 = 0;
    s->integral_q28 = 0;
    s->lfsr = SERVO_PRBS_SEED;
    s->saturated = false;
}

void servo_q_stop_T(servo_q *s)
{
    const servo_q_command off = {.mode = SERVO_OFF};
    servo_q_start_T(s, &off);
}

static q31_t chirp(servo_q *s)
{
    const q31_t u = q_mul(s->cmd.amplitude_q24, q_sin_q28(s->phase_q28), 30u);
    const q31_t step = q_sat((q63_t)s->cmd.phase_step_q28 +
                             q_scale_apply64((q31_t)s->ticks, s->cmd.phase_sweep));
    q63_t phase = (q63_t)s->phase_q28 + step;
    while (phase >= PI_Q28) {
        phase -= TWO_PI_Q28;
    }
    while (phase < -PI_Q28) {
        phase += TWO_PI_Q28;
    }
    s->phase_q28 = (q31_t)phase;
    return u;
}

static q31_t prbs(servo_q *s)
{
    if (s->ticks > 0u && s->ticks % s->cmd.bit_ticks == 0u) {
        s->lfsr = servo_lfsr_next_I(s->lfsr);
    }
    return (s->lfsr & 1u) != 0u ? s->cmd.amplitude_q24 : -s->cmd.amplitude_q24;
}

q31_t servo_q_torque_T(servo_q *s, const model_q_state *est)
{
    const servo_mode mode = s->cmd.mode;
    if (mode == SERVO_OFF) {
        return 0;
    }
    if (mode == SERVO_HOLD) {
        const model_q_x *x = &est->x;
        const q31_t effects_q24 =
            est->k.effect_torque ? model_q_effect_torque(&est->k.effects, x->phi_q28, x->phidot_q24)
                                 : 0;
        s->ticks++;
        return servo_q_hold_torque_I(&s->cmd.hold, x->phi_q28, x->phidot_q24, est->out.cl_q29,
                                     effects_q24, &s->integral_q28, &s->saturated);
    }
    if (s->ticks >= s->cmd.duration_ticks) {
        servo_q_stop_T(s);
        return 0;
    }
    q31_t u = s->cmd.amplitude_q24;
    if (mode == SERVO_CHIRP) {
        u = chirp(s);
    } else if (mode == SERVO_PRBS) {
        u = prbs(s);
    }
    s->ticks++;
    const q31_t limit = s->cmd.hold.limit_q24;
    s->saturated = u > limit || u < -limit;
    return u > limit ? limit : (u < -limit ? -limit : u);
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
