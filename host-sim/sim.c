/* Stepping the model over a release and keeping every row. */
#include "sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "measurement.h"
#include "model_errors.h"

uint32_t sim_input_hold_steps(double sample_hz, double dt_s)
{
    if (!(sample_hz > 0.0) || !(dt_s > 0.0)) {
        return 0;
    }
    const double ratio = 1.0 / (sample_hz * dt_s);
    const double k = floor(ratio + 0.5);
    if (k < 1.0 || k > 1e9 || fabs(ratio - k) > 1e-6 * k) {
        return 0;
    }
    return (uint32_t)k;
}

void sim_trace_free(sim_trace *tr)
{
    double **arrays[] = {&tr->t_s, &tr->phi_rad, &tr->phidot_radps, &tr->x1, &tr->x2,
                         &tr->xvb_r, &tr->xvb_l, &tr->cl, &tr->u_Nm};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i) {
        /* cppcheck reads free(*x[i]) as a declaration of x. */
        /* cppcheck-suppress shadowVariable */
        free(*arrays[i]);
        *arrays[i] = NULL;
    }
    tr->n = 0;
}

static int trace_alloc(sim_trace *tr, size_t n)
{
    memset(tr, 0, sizeof *tr);
    double **arrays[] = {&tr->t_s, &tr->phi_rad, &tr->phidot_radps, &tr->x1, &tr->x2,
                         &tr->xvb_r, &tr->xvb_l, &tr->cl, &tr->u_Nm};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i) {
        *arrays[i] = malloc(n * sizeof(double));
        if (*arrays[i] == NULL) {
            sim_trace_free(tr);
            return -1;
        }
    }
    tr->n = n;
    return 0;
}

static void keep_row(sim_trace *tr, size_t i, const model_state *s, real_t measured_phi, double u)
{
    tr->t_s[i] = (double)i * tr->dt_s;
    tr->phi_rad[i] = (double)measured_phi;
    tr->phidot_radps[i] = (double)s->x.phidot;
    tr->x1[i] = (double)s->x.x1;
    tr->x2[i] = (double)s->x.x2;
    tr->xvb_r[i] = (double)s->out.xvb_r;
    tr->xvb_l[i] = (double)s->out.xvb_l;
    tr->cl[i] = (double)s->out.cl;
    tr->u_Nm[i] = u;
    if ((s->out.flags & (MODEL_FLAG_ENVELOPE_R | MODEL_FLAG_ENVELOPE_L)) != 0u) {
        if (tr->envelope_rows++ == 0) {
            tr->first_envelope_t_s = tr->t_s[i];
        }
    }
}

static int finite_state(const model_state *s)
{
    return (s->out.flags & MODEL_FLAG_NONFINITE) == 0u && isfinite(s->x.phi) &&
           isfinite(s->x.phidot) && isfinite(s->x.x1) && isfinite(s->x.x2);
}

/* Rows for cfg, or 0 with err set. */
static size_t row_count(const sim_config *cfg, uint32_t *hold, char err[SIM_ERR_LEN])
{
    if (!isfinite(cfg->t_end_s) || !(cfg->t_end_s > 0.0)) {
        snprintf(err, SIM_ERR_LEN, "t-end must be a positive number of seconds");
        return 0;
    }
    if (!isfinite(cfg->dt_s) || !(cfg->dt_s > 0.0)) {
        snprintf(err, SIM_ERR_LEN, "dt must be a positive number of seconds");
        return 0;
    }
    const double steps = ceil(cfg->t_end_s / cfg->dt_s - 1e-9);
    if (steps > (double)SIM_MAX_STEPS) {
        snprintf(err, SIM_ERR_LEN, "t-end / dt = %.0f steps is more than the %u this tool keeps",
                 steps, SIM_MAX_STEPS);
        return 0;
    }
    *hold = 0;
    if (cfg->input != NULL) {
        const riglog *in = cfg->input;
        *hold = sim_input_hold_steps(in->sample_hz, cfg->dt_s);
        if (*hold == 0) {
            snprintf(err, SIM_ERR_LEN,
                     "the input log's period 1 / %.9g Hz is not a whole multiple of dt = %.9g s",
                     in->sample_hz, cfg->dt_s);
            return 0;
        }
        if (steps > (double)in->n * (double)*hold) {
            snprintf(err, SIM_ERR_LEN,
                     "the input log covers %.9g s (%zu samples at %.9g Hz), less than t-end = "
                     "%.9g s",
                     (double)in->n / in->sample_hz, in->n, in->sample_hz, cfg->t_end_s);
            return 0;
        }
    }
    return (size_t)steps + 1u;
}

int sim_run(const sim_config *cfg, sim_trace *tr, char err[SIM_ERR_LEN])
{
    memset(tr, 0, sizeof *tr);
    uint32_t hold = 0;
    const size_t n = row_count(cfg, &hold, err);
    if (n == 0) {
        return -1;
    }
    /* The delay line makes the state large: on the heap. */
    model_state *s = malloc(sizeof *s);
    if (s == NULL) {
        snprintf(err, SIM_ERR_LEN, "out of memory");
        return -1;
    }
    const int rc = model_init(s, cfg->params, cfg->dt_s, cfg->integrator, (real_t)cfg->phi0_rad);
    if (rc != MODEL_OK) {
        snprintf(err, SIM_ERR_LEN, "the model rejects the parameters at dt = %.9g s: %s (%s)",
                 cfg->dt_s, model_error_name(rc), model_error_text(rc));
        free(s);
        return -1;
    }
    model_measurement encoder;
    const int mrc = model_measurement_init(&encoder, &cfg->params->effects, cfg->dt_s,
                                           (real_t)cfg->phi0_rad);
    if (mrc != MODEL_OK) {
        snprintf(err, SIM_ERR_LEN,
                 "the measurement delay does not fit at dt = %.9g s: %s (%s)", cfg->dt_s,
                 model_error_name(mrc), model_error_text(mrc));
        free(s);
        return -1;
    }
    if (trace_alloc(tr, n) != 0) {
        snprintf(err, SIM_ERR_LEN, "out of memory for %zu rows", n);
        free(s);
        return -1;
    }
    tr->dt_s = cfg->dt_s;
    tr->first_envelope_t_s = NAN;
    int result = 0;
    for (size_t i = 0; i < n; ++i) {
        /* u of row i is the torque held over the step from row i to i + 1 */
        const double u = cfg->input != NULL && i / hold < cfg->input->n
                             ? cfg->input->u_Nm[i / hold]
                             : 0.0;
        const real_t measured = i == 0 ? model_measurement_now(&encoder)
                                       : model_measurement_push(&encoder, s->x.phi);
        keep_row(tr, i, s, measured, u);
        if (!finite_state(s)) {
            snprintf(err, SIM_ERR_LEN,
                     "the state became non-finite at t = %.9g s (step %zu): the model diverged",
                     tr->t_s[i], i);
            result = -1;
            break;
        }
        if (i + 1 < n) {
            model_step(s, (real_t)u);
        }
    }
    free(s);
    if (result != 0) {
        sim_trace_free(tr);
    }
    return result;
}
