#include "servo.h"

#include "hal_servo.h"
#include "rmath.h"

#define PI_F 3.14159265358979323846f
#define PRBS_SEED 0x1FFu

void servo_init(servo *s, float dt, float torque_limit_Nm, float full_scale_Nm)
{
    s->dt = dt;
    s->torque_limit_Nm = torque_limit_Nm;
    s->full_scale_Nm = full_scale_Nm;
    servo_stop_T(s);
}

void servo_start_T(servo *s, const servo_command *cmd)
{
    s->cmd = *cmd;
    /* The parser never gives 0; a zero here must not divide. */
    if (s->cmd.bit_ticks == 0u) {
        s->cmd.bit_ticks = 1u;
    }
    s->ticks = 0u;
    s->phase = 0.0f;
    s->integral = 0.0f;
    s->lfsr = PRBS_SEED;
    s->saturated = false;
}

void servo_stop_T(servo *s)
{
    const servo_command off = {.mode = SERVO_OFF};
    servo_start_T(s, &off);
}

/* x^9 + x^5 + 1: maximal length, 511 states. */
static uint16_t lfsr_next(uint16_t v)
{
    const uint16_t bit = (uint16_t)(((v >> 8) ^ (v >> 4)) & 1u);
    return (uint16_t)(((v << 1) | bit) & 0x1FFu);
}

static float chirp(servo *s, float t)
{
    const float u = s->cmd.amplitude_Nm * rm_sin(s->phase);
    const float f = s->cmd.f0_hz + (s->cmd.f1_hz - s->cmd.f0_hz) * (t / s->cmd.duration_s);
    s->phase += 2.0f * PI_F * f * s->dt;
    while (s->phase >= PI_F) {
        s->phase -= 2.0f * PI_F;
    }
    return u;
}

static float prbs(servo *s)
{
    if (s->ticks > 0u && s->ticks % s->cmd.bit_ticks == 0u) {
        s->lfsr = lfsr_next(s->lfsr);
    }
    return (s->lfsr & 1u) != 0u ? s->cmd.amplitude_Nm : -s->cmd.amplitude_Nm;
}

static float hold(const servo *s, const model_state *est)
{
    const model_x *x = &est->x;
    const float w = s->cmd.bandwidth_radps;
    const float e = x->phi - s->cmd.setpoint_rad;
    const float v = -3.0f * w * w * e - 3.0f * w * x->phidot - w * w * w * s->integral;
    const float effects = model_effect_torque(&est->params->effects, x->phi, x->phidot);
    return est->params->rig.I_w_kgm2 * (v - est->k.Q * est->out.cl + est->k.b * x->phidot) -
           effects;
}

float servo_torque_T(servo *s, const model_state *est)
{
    const float t = (float)s->ticks * s->dt;
    float u = 0.0f;
    switch (s->cmd.mode) {
    case SERVO_STEP:
        u = s->cmd.amplitude_Nm;
        break;
    case SERVO_CHIRP:
        u = chirp(s, t);
        break;
    case SERVO_PRBS:
        u = prbs(s);
        break;
    case SERVO_HOLD:
        u = hold(s, est);
        break;
    case SERVO_OFF:
    default:
        return 0.0f;
    }
    const bool open_loop = s->cmd.mode != SERVO_HOLD;
    if (open_loop && t >= s->cmd.duration_s) {
        servo_stop_T(s);
        return 0.0f;
    }
    s->ticks++;
    s->saturated = !(u <= s->torque_limit_Nm && u >= -s->torque_limit_Nm);
    if (s->cmd.mode == SERVO_HOLD && !s->saturated) {
        s->integral += (est->x.phi - s->cmd.setpoint_rad) * s->dt;
    }
    if (!rm_isfinite(u)) {
        servo_stop_T(s);
        return 0.0f;
    }
    if (u > s->torque_limit_Nm) {
        u = s->torque_limit_Nm;
    } else if (u < -s->torque_limit_Nm) {
        u = -s->torque_limit_Nm;
    }
    return u;
}

int32_t servo_duty(const servo *s, float torque_Nm)
{
    const float duty = torque_Nm / s->full_scale_Nm * (float)HAL_SERVO_DUTY_MAX;
    if (!(duty < (float)HAL_SERVO_DUTY_MAX)) {
        return duty > 0.0f ? HAL_SERVO_DUTY_MAX : 0;
    }
    if (duty <= -(float)HAL_SERVO_DUTY_MAX) {
        return -HAL_SERVO_DUTY_MAX;
    }
    /* Round half away from zero. */
    return (int32_t)(duty >= 0.0f ? duty + 0.5f : duty - 0.5f);
}
