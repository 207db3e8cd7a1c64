/*
 * replaylog: write the replay log the emulated board reads (and the same
 * motion as a rig-log CSV, for the host tools): the wing held at phi0 for
 * the rest time, released, and simulated by the model at the log's rate;
 * the angle quantised to whole encoder counts as the rig records it.
 *
 *   replaylog OUT.rrpl [--csv OUT.csv] [--preset NAME] [--phi0 RAD]
 *             [--rest S] [--duration S] [--hz N] [--cpr N]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "replay_file.h"
#include "tool_output.h"

typedef struct {
    const char *out;
    const char *csv;
    const char *preset;
    double phi0_rad;
    double rest_s;
    double duration_s;
    unsigned long hz;
    unsigned long cpr;
} options;

static int usage(const char *why)
{
    fprintf(stderr,
            "replaylog: %s\n"
            "usage: replaylog OUT.rrpl [--csv OUT.csv] [--preset NAME] [--phi0 RAD]\n"
            "                 [--rest S] [--duration S] [--hz N] [--cpr N]\n",
            why);
    return 2;
}

static int parse_number(const char *text, double lo, double hi, double *out)
{
    char *end;
    const double v = strtod(text, &end);
    if (end == text || *end != '\0' || !(v >= lo && v <= hi)) {
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_options(int argc, char **argv, options *o)
{
    *o = (options){NULL, NULL, "poly5_ic1", -1.12, 0.3, 3.5, 1000, 16384};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        double v;
        if (a[0] != '-') {
            if (o->out != NULL) {
                return usage("more than one output file");
            }
            o->out = a;
            continue;
        }
        if (i + 1 >= argc) {
            return usage("an option without its value");
        }
        const char *value = argv[++i];
        if (strcmp(a, "--csv") == 0) {
            o->csv = value;
        } else if (strcmp(a, "--preset") == 0) {
            o->preset = value;
        } else if (strcmp(a, "--phi0") == 0 && parse_number(value, -3.0, 3.0, &v) == 0) {
            o->phi0_rad = v;
        } else if (strcmp(a, "--rest") == 0 && parse_number(value, 0.0, 60.0, &v) == 0) {
            o->rest_s = v;
        } else if (strcmp(a, "--duration") == 0 && parse_number(value, 0.01, 3600.0, &v) == 0) {
            o->duration_s = v;
        } else if (strcmp(a, "--hz") == 0 && parse_number(value, 100.0, 20000.0, &v) == 0) {
            o->hz = (unsigned long)v;
        } else if (strcmp(a, "--cpr") == 0 && parse_number(value, 4.0, 65536.0, &v) == 0) {
            o->cpr = (unsigned long)v;
        } else {
            fprintf(stderr, "replaylog: bad option or value: %s %s\n", a, value);
            return 2;
        }
    }
    return o->out == NULL ? usage("no output file") : 0;
}

typedef struct {
    const options *o;
    const replay_log *log;
} csv_job;

static int fill_csv(FILE *f, const void *ctx)
{
    const csv_job *job = ctx;
    const options *o = job->o;
    fprintf(f, "# rollrig-log 1\n# sample_hz=%lu\n# encoder_cpr=%lu\n# sigma0_rad=0.523\n"
               "# u_inf_mps=91\n# source=replaylog preset=%s phi0_rad=%.6f rest_s=%.6f\n"
               "t_s,enc_counts,u_Nm\n",
            o->hz, o->cpr, o->preset, o->phi0_rad, o->rest_s);
    for (uint32_t k = 0; k < job->log->header.count; ++k) {
        fprintf(f, "%.6f,%ld,0\n", (double)k / (double)o->hz, (long)job->log->counts[k]);
    }
    return 0;
}

int main(int argc, char **argv)
{
    options o;
    const int bad = parse_options(argc, argv, &o);
    if (bad != 0) {
        return bad;
    }
    model_params p;
    if (model_preset(o.preset, &p) != MODEL_OK) {
        fprintf(stderr, "replaylog: unknown preset %s\n", o.preset);
        return 2;
    }
    const double dt = 1.0 / (double)o.hz;
    model_state *s = malloc(sizeof *s);
    replay_log log = {{REPLAY_MAGIC, REPLAY_VERSION, (uint32_t)o.hz, (uint32_t)o.cpr,
                       (uint32_t)lround(o.duration_s * (double)o.hz)},
                      NULL};
    log.counts = malloc(log.header.count * sizeof *log.counts);
    if (s == NULL || log.counts == NULL) {
        fprintf(stderr, "replaylog: out of memory\n");
        return 1;
    }
    const int err = model_init(s, &p, dt, MODEL_INTEGRATOR_RK4, (real_t)o.phi0_rad);
    if (err != MODEL_OK) {
        fprintf(stderr, "replaylog: model_init failed (%d) at %lu Hz\n", err, o.hz);
        return 1;
    }
    const uint32_t rest = (uint32_t)lround(o.rest_s * (double)o.hz);
    const double counts_per_rad = (double)o.cpr / 6.283185307179586;
    for (uint32_t k = 0; k < log.header.count; ++k) {
        if (k > rest) {
            model_step(s, 0.0f);
        }
        log.counts[k] = (int32_t)lround((double)s->x.phi * counts_per_rad);
    }
    char msg[REPLAY_ERR_LEN];
    int status = 0;
    if (replay_write(o.out, &log, msg) != 0) {
        fprintf(stderr, "replaylog: %s\n", msg);
        status = 1;
    } else if (o.csv != NULL && tool_write_atomic(o.csv, fill_csv, &(csv_job){&o, &log}, msg) != 0) {
        fprintf(stderr, "replaylog: %s\n", msg);
        status = 1;
    }
    free(s);
    replay_free(&log);
    return status;
}
