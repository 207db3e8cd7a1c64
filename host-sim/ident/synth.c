/*
 * rollsim synth: truth data for identification tests. Runs the model with
 * effects the baseline does not declare (and optionally a periodic
 * disturbance torque that no model term describes) at a fine RK4 step,
 * and writes rig logs as the logger would: sampled at --rate, the angle
 * quantized to encoder counts. Deterministic: there is no random noise, the
 * quantization is the only measurement error.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "commands.h"
#include "effect_table.h"
#include "ident/cli.h"
#include "ident/sim.h"
#include "model_errors.h"
#include "numtext.h"
#include "paramfile.h"
#include "riglog.h"

#define CMD "rollsim synth"
#define MAX_RELEASES 32u
#define PI 3.14159265358979323846

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rollsim synth (--preset NAME | --params FILE) --phi0 A[,B,...] --out-prefix P\n"
            "         [--effect NAME=VALUE[,KEY=VALUE]]... [--disturbance AMP_Nm@FREQ_Hz]\n"
            "         [--u-pulse AMP_Nm@T0:T1] [--duration S] [--rate HZ] [--substeps K]\n"
            "         [--cpr COUNTS]\n"
            "Writes P1.csv, P2.csv, ... (one rig log per release angle phi0, rad).\n"
            "Effects (SI units): coulomb_friction=T_c[,band=RADPS] (band 0.02 by default),\n"
            "  stick_slip_friction=T_c,breakaway=T_B (T_B >= T_c: sticks at a rate reversal\n"
            "  while the other torques stay within T_B),\n"
            "  quadratic_damping=c_2, gravity_imbalance=mgd[,phase=RAD], encoder_offset=RAD,\n"
            "  measurement_delay=S. --disturbance adds AMP sin(2 pi FREQ t) to the roll torque\n"
            "  (not logged, in no model: tunnel unsteadiness). --u-pulse logs and applies a\n"
            "  servo torque AMP on [T0, T1). Defaults: 3 s at 1000 Hz, 10 RK4 steps per\n"
            "  sample, 16384 counts per revolution.\n");
}

/* "KEY=VALUE" at text (len bytes) -> key text and value; -1 on bad syntax. */
static int split_pair(const char *text, size_t len, char *key, size_t key_cap, double *value)
{
    const char *eq = memchr(text, '=', len);
    if (eq == NULL || (size_t)(eq - text) >= key_cap) {
        return -1;
    }
    memcpy(key, text, (size_t)(eq - text));
    key[eq - text] = '\0';
    const char *v = eq + 1;
    return parse_number(v, len - (size_t)(v - text), value) == NUMPARSE_OK ? 0 : -1;
}

/* The --effect names (the trace candidates' names) and the rows of
 * model/effects.def they set: VALUE into `row`, KEY=VALUE into `key_row`
 * (key_default when the key is absent; NAN: the key is required). */
typedef struct {
    const char *name;
    size_t row;
    const char *key;
    size_t key_row;
    double key_default;
} synth_effect;

static const synth_effect synth_effects[] = {
    {"coulomb_friction", MODEL_EFFECT_ROW_coulomb_Nm, "band", MODEL_EFFECT_ROW_stiction_band_radps,
     0.02},
    {"stick_slip_friction", MODEL_EFFECT_ROW_coulomb_Nm, "breakaway", MODEL_EFFECT_ROW_breakaway_Nm,
     NAN},
    {"quadratic_damping", MODEL_EFFECT_ROW_quad_damping_Nms2, NULL, 0u, 0.0},
    {"gravity_imbalance", MODEL_EFFECT_ROW_imbalance_Nm, "phase",
     MODEL_EFFECT_ROW_imbalance_phase_rad, 0.0},
    {"encoder_offset", MODEL_EFFECT_ROW_encoder_offset_rad, NULL, 0u, 0.0},
    {"measurement_delay", MODEL_EFFECT_ROW_measurement_delay_s, NULL, 0u, 0.0},
};

static const synth_effect *synth_effect_named(const char *name)
{
    for (size_t i = 0; i < sizeof synth_effects / sizeof synth_effects[0]; ++i) {
        if (strcmp(name, synth_effects[i].name) == 0) {
            return &synth_effects[i];
        }
    }
    return NULL;
}

static int parse_effect(const char *spec, model_effects *fx)
{
    char name[64];
    double value;
    const char *comma = strchr(spec, ',');
    const size_t len = comma != NULL ? (size_t)(comma - spec) : strlen(spec);
    if (split_pair(spec, len, name, sizeof name, &value) != 0) {
        fprintf(stderr, CMD ": --effect wants NAME=VALUE[,KEY=VALUE], not '%s'\n", spec);
        return -1;
    }
    double extra = 0.0;
    char key[64] = "";
    if (comma != NULL && split_pair(comma + 1, strlen(comma + 1), key, sizeof key, &extra) != 0) {
        fprintf(stderr, CMD ": --effect: bad KEY=VALUE in '%s'\n", spec);
        return -1;
    }
    const synth_effect *e = synth_effect_named(name);
    if (e == NULL) {
        fprintf(stderr, CMD ": unknown effect '%s' (", name);
        for (size_t i = 0; i < sizeof synth_effects / sizeof synth_effects[0]; ++i) {
            fprintf(stderr, "%s%s", i ? ", " : "", synth_effects[i].name);
        }
        fprintf(stderr, ")\n");
        return -1;
    }
    if (key[0] != '\0' && (e->key == NULL || strcmp(key, e->key) != 0)) {
        fprintf(stderr, CMD ": effect %s takes no key '%s'\n", name, key);
        return -1;
    }
    if (e->key != NULL && key[0] == '\0' && isnan(e->key_default)) {
        fprintf(stderr, CMD ": effect %s needs %s=VALUE\n", name, e->key);
        return -1;
    }
    *model_effect_field(fx, e->row) = (real_t)value;
    if (e->key != NULL) {
        *model_effect_field(fx, e->key_row) = (real_t)(key[0] != '\0' ? extra : e->key_default);
    }
    return 0;
}

/* "A@B" or "A@B:C" */
static int parse_at(const char *opt, const char *text, double *a, double *b, double *c)
{
    const char *at = strchr(text, '@');
    const char *colon = at != NULL ? strchr(at, ':') : NULL;
    const bool want_c = c != NULL;
    if (at == NULL || (want_c != (colon != NULL)) ||
        parse_number(text, (size_t)(at - text), a) != NUMPARSE_OK ||
        parse_number(at + 1, colon != NULL ? (size_t)(colon - at - 1) : strlen(at + 1), b) !=
            NUMPARSE_OK ||
        (want_c && parse_number_str(colon + 1, c) != NUMPARSE_OK)) {
        fprintf(stderr, CMD ": bad %s '%s'\n", opt, text);
        return -1;
    }
    return 0;
}

typedef struct {
    model_params params;
    double phi0[MAX_RELEASES];
    size_t n_releases;
    const char *prefix;
    const char *params_path;     /* --params, or NULL */
    double duration_s, rate_hz, cpr;
    double substeps;
    double dist_amp, dist_hz;
    double pulse_amp, pulse_t0, pulse_t1;
} synth_options;

static int parse_args(int argc, char **argv, synth_options *o)
{
    memset(o, 0, sizeof *o);
    o->duration_s = 3.0;
    o->rate_hz = 1000.0;
    o->cpr = 16384.0;
    o->substeps = 10.0;
    bool have_model = false;
    model_effects fx;
    memset(&fx, 0, sizeof fx);
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            exit(0);
        }
        const char *v = cli_value(CMD, "--preset, --params, --effect, --disturbance, --u-pulse, --phi0, "
                                       "--out-prefix, --duration, --rate, --substeps, --cpr", argc, argv, &i);
        if (v == NULL) {
            return -1;
        }
        int bad = 0;
        if (strcmp(a, "--preset") == 0) {
            bad = model_preset(v, &o->params) != 0;
            if (bad) {
                fprintf(stderr, CMD ": unknown preset '%s' (", v);
                for (uint32_t k = 0; model_preset_name(k) != NULL; ++k) {
                    fprintf(stderr, "%s%s", k ? ", " : "", model_preset_name(k));
                }
                fprintf(stderr, ")\n");
            }
            have_model = !bad;
        } else if (strcmp(a, "--params") == 0) {
            char err[PARAMFILE_ERR_LEN];
            bad = paramfile_read(v, &o->params, err) != 0;
            if (bad) {
                fprintf(stderr, CMD ": %s\n", err);
                return 1;
            }
            o->params_path = v;
            have_model = !bad;
        } else if (strcmp(a, "--effect") == 0) {
            bad = parse_effect(v, &fx);
        } else if (strcmp(a, "--disturbance") == 0) {
            bad = parse_at(a, v, &o->dist_amp, &o->dist_hz, NULL);
        } else if (strcmp(a, "--u-pulse") == 0) {
            bad = parse_at(a, v, &o->pulse_amp, &o->pulse_t0, &o->pulse_t1);
        } else if (strcmp(a, "--phi0") == 0) {
            bad = cli_number_list(CMD, a, v, o->phi0, MAX_RELEASES, &o->n_releases);
        } else if (strcmp(a, "--out-prefix") == 0) {
            o->prefix = v;
        } else if (strcmp(a, "--duration") == 0) {
            bad = cli_number(CMD, a, v, &o->duration_s);
        } else if (strcmp(a, "--rate") == 0) {
            bad = cli_number(CMD, a, v, &o->rate_hz);
        } else if (strcmp(a, "--substeps") == 0) {
            bad = cli_number(CMD, a, v, &o->substeps);
        } else { /* --cpr: cli_value let no other name through */
            bad = cli_number(CMD, a, v, &o->cpr);
        }
        if (bad) {
            return -1;
        }
    }
    if (!have_model || o->n_releases == 0u || o->prefix == NULL) {
        fprintf(stderr, CMD ": --preset or --params, --phi0 and --out-prefix are required\n");
        return -1;
    }
    o->params.effects = fx;
    if (!(o->duration_s > 0.0 && o->duration_s <= 600.0) || !(o->rate_hz >= 10.0) ||
        !(o->substeps >= 1.0 && o->substeps <= 1000.0 && o->substeps == floor(o->substeps)) ||
        !(o->cpr >= 0.0 && o->cpr == floor(o->cpr)) || !(o->dist_hz >= 0.0) ||
        !isfinite(o->dist_amp) || !(o->pulse_t1 >= o->pulse_t0)) {
        fprintf(stderr, CMD ": a value is out of range (see --help)\n");
        return -1;
    }
    const double dt = 1.0 / (o->rate_hz * o->substeps);
    const int err = model_params_validate(&o->params, dt);
    if (err != MODEL_OK) {
        fprintf(stderr, CMD ": the model rejects the parameters at dt = %.9g s: %s (%s)\n", dt,
                model_error_name(err), model_error_text(err));
        return -1;
    }
    return 0;
}

/* One release into log; 0, or the simulation's error. */
static int synthesize(const synth_options *o, double phi0, riglog *log)
{
    const size_t k = (size_t)o->substeps;
    const size_t n = (size_t)floor(o->duration_s * o->rate_hz + 0.5) + 1u;
    const size_t fine = (n - 1u) * k + 1u;
    const double dt_fine = 1.0 / (o->rate_hz * (double)k);
    double *u = calloc(fine, sizeof *u), *y = malloc(fine * sizeof *y);
    int err = (u == NULL || y == NULL || riglog_alloc(log, n) != 0) ? IDENT_SIM_ENOMEM : 0;
    if (err == 0) {
        for (size_t i = 0; i < fine; ++i) {
            const double t = (double)i * dt_fine;
            const double pulse = (t >= o->pulse_t0 && t < o->pulse_t1) ? o->pulse_amp : 0.0;
            u[i] = pulse + o->dist_amp * sin(2.0 * PI * o->dist_hz * t);
        }
        err = ident_simulate(&o->params, phi0, u, fine, dt_fine, 1u, y);
    }
    if (err == 0) {
        log->sample_hz = o->rate_hz;
        log->encoder_cpr = (long)o->cpr;
        log->sigma0_rad = (double)o->params.rig.sigma0_rad;
        log->u_inf_mps = (double)o->params.rig.u_inf_mps;
        for (size_t i = 0; i < n; ++i) {
            const double t = (double)i / o->rate_hz;
            log->t_s[i] = t;
            log->phi_rad[i] = y[i * k];
            /* Only the servo torque is logged; the disturbance is not. */
            log->u_Nm[i] = (t >= o->pulse_t0 && t < o->pulse_t1) ? o->pulse_amp : 0.0;
        }
    }
    free(u);
    free(y);
    return err;
}

/* The prefix's directory ("." without one) and its file-name part. */
static int split_prefix(const char *prefix, char dir[ATOMIC_PATH_MAX], const char **base)
{
    const char *slash = strrchr(prefix, '/');
    *base = slash != NULL ? slash + 1 : prefix;
    const size_t n = slash == NULL ? 0u : slash == prefix ? 1u : (size_t)(slash - prefix);
    if (n >= ATOMIC_PATH_MAX || **base == '\0') {
        fprintf(stderr, CMD ": --out-prefix '%s' names no file\n", prefix);
        return -1;
    }
    memcpy(dir, n > 0u ? prefix : ".", n > 0u ? n : 1u);
    dir[n > 0u ? n : 1u] = '\0';
    return 0;
}

/* Every log into the set's directory; 0, or 1 after a message. */
static int write_logs(const synth_options *o, const char *set_dir, const char *base)
{
    for (size_t r = 0; r < o->n_releases; ++r) {
        char path[ATOMIC_PATH_MAX];
        snprintf(path, sizeof path, "%s/%s%zu.csv", set_dir, base, r + 1u);
        riglog log;
        memset(&log, 0, sizeof log);
        const int err = synthesize(o, o->phi0[r], &log);
        if (err != 0) {
            fprintf(stderr, CMD ": release from %g rad: simulation failed (error %d)\n", o->phi0[r],
                    err);
            riglog_free(&log);
            return 1;
        }
        char werr[RIGLOG_ERR_LEN];
        const int rc = riglog_write(path, &log, werr);
        riglog_free(&log);
        if (rc != 0) {
            fprintf(stderr, CMD ": %s\n", werr);
            return 1;
        }
    }
    return 0;
}

int cmd_synth(int argc, char **argv)
{
    synth_options o;
    const int args = parse_args(argc, argv, &o);
    if (args != 0) {
        return args > 0 ? 1 : 2;
    }
    char dir[ATOMIC_PATH_MAX];
    const char *base;
    if (split_prefix(o.prefix, dir, &base) != 0) {
        return 2;
    }
    char paths[MAX_RELEASES][ATOMIC_PATH_MAX];
    const char *outputs[MAX_RELEASES];
    for (size_t r = 0; r < o.n_releases; ++r) {
        snprintf(paths[r], sizeof paths[r], "%s%zu.csv", o.prefix, r + 1u);
        outputs[r] = paths[r];
    }
    if (atomic_check_distinct("synth", &o.params_path, 1, outputs, o.n_releases) != 0) {
        return 2;
    }
    /* The logs of a set together or none: a failure leaves the old ones. */
    atomic_set set;
    const char *set_dir = atomic_set_begin(&set, dir);
    if (set_dir == NULL) {
        fprintf(stderr, CMD ": %s: %s\n", dir, strerror(errno));
        return 1;
    }
    if (write_logs(&o, set_dir, base) != 0) {
        atomic_set_abort(&set);
        return 1;
    }
    if (atomic_set_commit(&set) != 0) {
        fprintf(stderr, CMD ": %s: %s: no log written\n", dir, strerror(errno));
        return 1;
    }
    for (size_t r = 0; r < o.n_releases; ++r) {
        printf("%s\n", paths[r]);
    }
    return 0;
}
