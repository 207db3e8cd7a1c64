/*
 * replaylog: the replay log the emulated board reads (hal/replay/
 * replay_format.h), from a rig log or synthesised from the model.
 *
 *   replaylog OUT.rrpl --from-log LOG.csv [--cpr N]
 *       a recorded rig log: enc_counts as they are; a phi_rad log is
 *       quantised to the nearest count of an N-count encoder (default the
 *       log's encoder_cpr, else 16384), as tools/fw_replay does
 *   replaylog OUT.rrpl --csv OUT.csv [--preset NAME] [--phi0 RAD] [--rest S]
 *                      [--duration S] [--hz N] [--cpr N]
 *       the wing held at phi0 for the rest time, released, and simulated by
 *       the model (RK4 at the log's rate), quantised to whole counts; also
 *       written as a rig log (enc_counts), so fw_replay and the board see
 *       the same counts
 *
 * Exit status 0, 1 (a file could not be read or written), 2 (command line).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "model.h"
#include "numtext.h"
#include "replay/replay_format.h"
#include "riglog.h"

#define TWO_PI 6.283185307179586476925
#define DEFAULT_CPR 16384L

typedef struct {
    const char *out;
    const char *from_log;
    const char *csv;
    const char *preset;
    double phi0_rad;
    double rest_s;
    double duration_s;
    double hz;
    double cpr; /* 0: the log's, else DEFAULT_CPR */
} options;

static int usage(const char *why)
{
    fprintf(stderr,
            "replaylog: %s\n"
            "usage: replaylog OUT.rrpl --from-log LOG.csv [--cpr N]\n"
            "       replaylog OUT.rrpl --csv OUT.csv [--preset NAME] [--phi0 RAD] [--rest S]\n"
            "                 [--duration S] [--hz N] [--cpr N]\n",
            why);
    return 2;
}

/* A number of the option's range, or -1 after a message. */
static int number(const char *opt, const char *text, double lo, double hi, double *out)
{
    if (parse_number_str(text, out) != NUMPARSE_OK || !(*out >= lo && *out <= hi)) {
        fprintf(stderr, "replaylog: %s: '%s' is not a number in %g..%g\n", opt, text, lo, hi);
        return -1;
    }
    return 0;
}

static int parse_options(int argc, char **argv, options *o)
{
    *o = (options){NULL, NULL, NULL, "poly5_ic1", -1.12, 0.3, 3.5, 1000.0, 0.0};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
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
        const char *v = argv[++i];
        int bad = 0;
        if (strcmp(a, "--from-log") == 0) {
            o->from_log = v;
        } else if (strcmp(a, "--csv") == 0) {
            o->csv = v;
        } else if (strcmp(a, "--preset") == 0) {
            o->preset = v;
        } else if (strcmp(a, "--phi0") == 0) {
            bad = number(a, v, -3.0, 3.0, &o->phi0_rad);
        } else if (strcmp(a, "--rest") == 0) {
            bad = number(a, v, 0.0, 60.0, &o->rest_s);
        } else if (strcmp(a, "--duration") == 0) {
            bad = number(a, v, 0.01, 3600.0, &o->duration_s);
        } else if (strcmp(a, "--hz") == 0) {
            bad = number(a, v, 100.0, 20000.0, &o->hz);
        } else if (strcmp(a, "--cpr") == 0) {
            bad = number(a, v, 4.0, 65536.0, &o->cpr);
        } else {
            return usage(a);
        }
        if (bad != 0) {
            return 2;
        }
    }
    if (o->out == NULL) {
        return usage("no output file");
    }
    if ((o->from_log != NULL) == (o->csv != NULL)) {
        return usage("give --from-log or --csv, not both");
    }
    return 0;
}

static int write_replay(const char *path, const replay_header *h, const int32_t *counts)
{
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        perror(path);
        return -1;
    }
    if (fwrite(h, sizeof *h, 1, f) != 1 || fwrite(counts, sizeof *counts, h->count, f) != h->count) {
        fprintf(stderr, "replaylog: %s: write failed\n", path);
        atomic_abort(&af);
        return -1;
    }
    if (atomic_commit(&af) != 0) {
        perror(path);
        return -1;
    }
    return 0;
}

/* The synthetic release as a rig log with the angle on the count grid. */
static int synthesise(const options *o, riglog *log)
{
    model_params p;
    if (model_preset(o->preset, &p) != MODEL_OK) {
        fprintf(stderr, "replaylog: unknown preset %s\n", o->preset);
        return 2;
    }
    const long cpr = o->cpr > 0.0 ? lround(o->cpr) : DEFAULT_CPR;
    const size_t n = (size_t)lround(o->duration_s * o->hz);
    model_state *s = malloc(sizeof *s);
    if (s == NULL || riglog_alloc(log, n) != 0) {
        free(s);
        fprintf(stderr, "replaylog: out of memory\n");
        return 1;
    }
    const int err = model_init(s, &p, 1.0 / o->hz, MODEL_INTEGRATOR_RK4, (real_t)o->phi0_rad);
    if (err != MODEL_OK) {
        fprintf(stderr, "replaylog: the model refused %s at %g Hz (error %d)\n", o->preset, o->hz,
                err);
        free(s);
        return 1;
    }
    log->sample_hz = o->hz;
    log->encoder_cpr = cpr;
    log->sigma0_rad = (double)p.rig.sigma0_rad;
    log->u_inf_mps = (double)p.rig.u_inf_mps;
    const size_t rest = (size_t)lround(o->rest_s * o->hz);
    for (size_t k = 0; k < n; ++k) {
        if (k > rest) {
            model_step(s, 0.0f);
        }
        log->t_s[k] = (double)k / o->hz;
        log->phi_rad[k] = (double)lround((double)s->x.phi * (double)cpr / TWO_PI) * TWO_PI /
                          (double)cpr;
    }
    free(s);
    return 0;
}

int main(int argc, char **argv)
{
    options o;
    int status = parse_options(argc, argv, &o);
    if (status != 0) {
        return status;
    }
    riglog log;
    char err[RIGLOG_ERR_LEN];
    if (o.from_log != NULL) {
        if (riglog_read(o.from_log, &log, err) != 0) {
            fprintf(stderr, "replaylog: %s\n", err);
            return 1;
        }
    } else if ((status = synthesise(&o, &log)) != 0) {
        return status;
    }
    const long cpr = o.cpr > 0.0 ? lround(o.cpr) : log.encoder_cpr > 0 ? log.encoder_cpr : DEFAULT_CPR;
    const replay_header h = {REPLAY_MAGIC, REPLAY_VERSION, (uint32_t)lround(log.sample_hz),
                             (uint32_t)cpr, (uint32_t)log.n};
    int32_t *counts = malloc(log.n * sizeof *counts);
    if (counts == NULL) {
        fprintf(stderr, "replaylog: out of memory\n");
        riglog_free(&log);
        return 1;
    }
    if (riglog_counts(o.from_log != NULL ? o.from_log : "the synthesised log", &log,
                      (double)cpr / TWO_PI, counts, err) != 0) {
        fprintf(stderr, "replaylog: %s\n", err);
        free(counts);
        riglog_free(&log);
        return 1;
    }
    status = write_replay(o.out, &h, counts);
    if (status == 0 && o.csv != NULL && riglog_write(o.csv, &log, err) != 0) {
        fprintf(stderr, "replaylog: %s\n", err);
        status = -1;
    }
    free(counts);
    riglog_free(&log);
    return status == 0 ? 0 : 1;
}
