/*
 * One release of the model on the host: phi0 at rest, stepped to t_end with
 * servo torque zero or taken from a rig log (sample and hold), every step
 * kept for output. Used by rollsim simulate and rollsim demo.
 */
#ifndef HOST_SIM_SIM_H
#define HOST_SIM_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "model.h"
#include "riglog.h"

#define SIM_ERR_LEN 512
/* Rows kept in memory: 1000 s at 0.2 ms, 360 MB of trace. */
#define SIM_MAX_STEPS 5000000u

typedef struct {
    const model_params *params;
    double phi0_rad;
    double t_end_s;            /* the last row is the first at t >= t_end */
    double dt_s;
    model_integrator integrator;
    const riglog *input;       /* u_Nm drives the servo torque; NULL: zero */
} sim_config;

/* Row i is the state at t = i dt (row 0: the release). */
typedef struct {
    size_t n;
    double dt_s;
    double *t_s, *phi_rad, *phidot_radps, *x1, *x2, *xvb_r, *xvb_l, *cl, *u_Nm;
    size_t envelope_rows;      /* rows with MODEL_FLAG_ENVELOPE_R or _L */
    double first_envelope_t_s; /* NAN when envelope_rows == 0 */
} sim_trace;

/*
 * Run cfg into *tr. Returns 0, or -1 with err set (and *tr empty): a
 * parameter set model_init rejects (named by model_error_name), a rig log
 * whose period is not a whole multiple of dt or that is shorter than t_end,
 * a state that became non-finite (the time is given), too many steps.
 * The log's first sample is applied from t = 0, each held for
 * 1 / (sample_hz dt) steps.
 */
int sim_run(const sim_config *cfg, sim_trace *tr, char err[SIM_ERR_LEN]);

/* Steps of dt per input sample for a log at sample_hz, or 0 when
 * 1 / sample_hz is not a whole multiple of dt (to 1e-6 relative). */
uint32_t sim_input_hold_steps(double sample_hz, double dt_s);

void sim_trace_free(sim_trace *tr);

#endif
