/*
 * truthgen: rig logs made outside the project, with a truth file saying what
 * is in them (docs/trace-suite.md).
 *
 *   truthgen --case NAME --preset P --seed N --excite free|chirp|prbs|pulses
 *            --out DIR [--effect SPEC]... [--fit-runs K] [--holdout-runs K]
 *            [--duration S]
 *
 * Writes DIR/NAME1.csv .. (fit runs, then held-out runs) and DIR/NAME.truth.
 * The seed draws T (0.08 .. 0.12 s), a perturbation of every coefficient of
 * the preset (+-5 %), the release angles, the excitation and the effects'
 * free details (phases, widths, tones). Effects (sizes SI):
 *   stick_slip:RUN[:BREAKAWAY]  coulomb:T  quad:C2  imbalance:MGD  offset:RAD
 *   delay:S    (the library's physics, written as the rig's)
 *   sting:HZ:AMP_RAD  detent:NM:K  tunnel:NM:HZ  buffet:NM:HZ  motor_lag:S
 *   eccentricity:RAD  (outside the library on purpose)
 * Exit 0 done, 1 failed, 2 bad usage.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "truth_rng.h"
#include "truth_sim.h"

#define MAX_EFFECTS 4
#define MAX_RUNS 8
#define TRUTH_TEXT_BYTES 4096

static const double PI = 3.14159265358979323846;
static const double CPR = 16384.0;

typedef struct {
    char text[TRUTH_TEXT_BYTES];
    size_t used;
} truth_text;

static void say(truth_text *tt, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void say(truth_text *tt, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int n = vsnprintf(tt->text + tt->used, sizeof tt->text - tt->used, fmt, ap);
    va_end(ap);
    if (n > 0 && (size_t)n < sizeof tt->text - tt->used) {
        tt->used += (size_t)n;
    }
}

static int usage(const char *why)
{
    fprintf(stderr, "truthgen: %s\nusage: truthgen --case NAME --preset P --seed N "
                    "--excite free|chirp|prbs|pulses --out DIR [--effect SPEC]...\n"
                    "       [--fit-runs K] [--holdout-runs K] [--duration S]\n",
            why);
    return 2;
}

/* Parses "name:v1[:v2]"; returns the number of values, -1 on a bad number. */
static int split_spec(const char *spec, char *name, size_t name_size, double *v, int max_v)
{
    const char *colon = strchr(spec, ':');
    const size_t len = colon != NULL ? (size_t)(colon - spec) : strlen(spec);
    if (len == 0u || len >= name_size) {
        return -1;
    }
    memcpy(name, spec, len);
    name[len] = '\0';
    int n = 0;
    while (colon != NULL) {
        if (n == max_v) {
            return -1;
        }
        char *end;
        errno = 0;
        v[n] = strtod(colon + 1, &end);
        if (end == colon + 1 || errno != 0 || !isfinite(v[n]) || (*end != '\0' && *end != ':')) {
            return -1;
        }
        ++n;
        colon = *end == ':' ? end : NULL;
    }
    return n;
}

typedef struct {
    truth_text lib;      /* library effects: names, accepts, values */
    truth_text outside;  /* effects outside the library */
    char lib_names[256];
    char outside_names[256];
    double peak_hz;      /* the spectral line an outside effect puts in; 0: none */
    bool needs_servo;
} truth_record;

static void add_name(char *list, size_t size, const char *name)
{
    if (list[0] != '\0') {
        strncat(list, ",", size - strlen(list) - 1u);
    }
    strncat(list, name, size - strlen(list) - 1u);
}

static void add_tones(truth_tones *tn, truth_rng *rng, size_t n, double hz, double rel_spread,
                      double amp)
{
    for (size_t i = 0; i < n && tn->n < TRUTH_MAX_TONES; ++i) {
        tn->tone[tn->n].hz = hz * fmax(0.3, 1.0 + rel_spread * truth_rng_normal(rng));
        tn->tone[tn->n].amp = amp * truth_rng_uniform(rng, 0.5, 1.5);
        tn->tone[tn->n].phase = truth_rng_uniform(rng, 0.0, 2.0 * PI);
        ++tn->n;
    }
}

/* Applies one effect spec to the rig and records it; returns 0 or a usage
 * message. */
static const char *apply_effect(const char *spec, truth_rig *rig, truth_rng *rng, truth_record *rec)
{
    char name[32];
    double v[2] = {0.0, 0.0};
    const int n = split_spec(spec, name, sizeof name, v, 2);
    if (n < 1 || v[0] < 0.0 || v[1] < 0.0) {
        return "bad --effect (NAME:VALUE[:VALUE], values >= 0)";
    }
    if (strcmp(name, "stick_slip") == 0) {
        const double breakaway = n == 2 ? v[1] : v[0];
        if (breakaway < v[0]) {
            return "stick_slip: breakaway below the running torque";
        }
        rig->bearing_running_Nm = v[0];
        rig->bearing_breakaway_Nm = breakaway;
        add_name(rec->lib_names, sizeof rec->lib_names, "stick_slip_friction");
        /* Sticking at the running torque is hard to tell from smooth
         * Coulomb friction at the end of a decay; well above it, not. */
        say(&rec->lib, "accept.stick_slip_friction=%s\n",
            breakaway <= 1.25 * v[0] ? "stick_slip_friction,coulomb_friction" : "stick_slip_friction");
        say(&rec->lib, "stick_slip_friction.coulomb_Nm=%.9g\nstick_slip_friction.breakaway_Nm=%.9g\n", v[0],
            breakaway);
    } else if (strcmp(name, "coulomb") == 0) {
        rig->smooth_coulomb_Nm = v[0];
        rig->smooth_coulomb_radps = truth_rng_uniform(rng, 0.005, 0.02);
        add_name(rec->lib_names, sizeof rec->lib_names, "coulomb_friction");
        say(&rec->lib, "accept.coulomb_friction=coulomb_friction,stick_slip_friction\n");
        say(&rec->lib, "coulomb_friction.coulomb_Nm=%.9g\ncoulomb_friction.tanh_width_radps=%.9g\n", v[0],
            rig->smooth_coulomb_radps);
    } else if (strcmp(name, "quad") == 0) {
        rig->drag_Nms2 = v[0];
        add_name(rec->lib_names, sizeof rec->lib_names, "quadratic_damping");
        say(&rec->lib, "accept.quadratic_damping=quadratic_damping\nquadratic_damping.quad_damping_Nms2=%.9g\n",
            v[0]);
    } else if (strcmp(name, "imbalance") == 0) {
        /* The odd part of sin(phi + psi) is the wing's own stiffness at one
         * tunnel speed: the mass sits where the even part dominates. */
        rig->mass_kg = truth_rng_uniform(rng, 0.05, 0.2);
        rig->mass_radius_m = v[0] / (rig->mass_kg * 9.80665);
        rig->mass_angle_rad = truth_rng_uniform(rng, 0.25 * PI, 0.75 * PI) * truth_rng_sign(rng);
        add_name(rec->lib_names, sizeof rec->lib_names, "gravity_imbalance");
        say(&rec->lib, "accept.gravity_imbalance=gravity_imbalance\ngravity_imbalance.imbalance_Nm=%.9g\n"
                       "gravity_imbalance.imbalance_phase_rad=%.9g\ngravity_imbalance.mass_kg=%.9g\n"
                       "gravity_imbalance.radius_m=%.9g\n",
            v[0], rig->mass_angle_rad, rig->mass_kg, rig->mass_radius_m);
    } else if (strcmp(name, "offset") == 0) {
        rig->encoder_offset_rad = v[0] * truth_rng_sign(rng);
        add_name(rec->lib_names, sizeof rec->lib_names, "encoder_offset");
        say(&rec->lib, "accept.encoder_offset=encoder_offset\nencoder_offset.encoder_offset_rad=%.9g\n",
            rig->encoder_offset_rad);
    } else if (strcmp(name, "delay") == 0) {
        rig->transport_delay_s = v[0];
        add_name(rec->lib_names, sizeof rec->lib_names, "measurement_delay");
        say(&rec->lib, "accept.measurement_delay=measurement_delay\nmeasurement_delay.measurement_delay_s=%.9g\n",
            v[0]);
    } else if (strcmp(name, "sting") == 0 && n == 2) {
        rig->sting_hz = v[0] * truth_rng_uniform(rng, 0.97, 1.03);
        rig->sting_zeta = truth_rng_uniform(rng, 0.01, 0.03);
        rig->sting_stiffness_Nm = 3000.0;
        rig->sting_jolt_rad = v[1];
        /* Buffeting near the mode keeps it ringing at about half the jolt. */
        add_tones(&rig->sting_buffet, rng, 12, rig->sting_hz, 0.15,
                  0.25 * v[1] * rig->sting_stiffness_Nm * 2.0 * rig->sting_zeta);
        add_name(rec->outside_names, sizeof rec->outside_names, "sting_mode");
        say(&rec->outside, "sting_mode.sting_hz=%.9g\nsting_mode.sting_zeta=%.9g\nsting_mode.jolt_rad=%.9g\n",
            rig->sting_hz, rig->sting_zeta, v[1]);
        rec->peak_hz = rig->sting_hz;
    } else if (strcmp(name, "detent") == 0 && n == 2 && v[1] >= 2.0) {
        rig->detent_Nm = v[0];
        rig->detent_k = (unsigned)v[1];
        rig->detent_phase_rad = truth_rng_uniform(rng, 0.0, 2.0 * PI);
        add_name(rec->outside_names, sizeof rec->outside_names, "detent_torque");
        say(&rec->outside, "detent_torque.detent_Nm=%.9g\ndetent_torque.poles=%u\ndetent_torque.phase_rad=%.9g\n",
            v[0], rig->detent_k, rig->detent_phase_rad);
    } else if (strcmp(name, "tunnel") == 0 && n == 2) {
        const double hz = v[1] * truth_rng_uniform(rng, 0.97, 1.03);
        const size_t first = rig->tunnel.n;
        add_tones(&rig->tunnel, rng, 1, hz, 0.0, v[0]);
        rig->tunnel.tone[first].amp = v[0];
        /* Shedding wanders a little in phase and strength: two sidebands. */
        for (int side = -1; side <= 1; side += 2) {
            add_tones(&rig->tunnel, rng, 1, hz + side * truth_rng_uniform(rng, 0.2, 0.5), 0.0, 0.2 * v[0]);
        }
        add_name(rec->outside_names, sizeof rec->outside_names, "tunnel_shedding");
        say(&rec->outside, "tunnel_shedding.torque_Nm=%.9g\ntunnel_shedding.hz=%.9g\n", v[0], hz);
        rec->peak_hz = hz;
    } else if (strcmp(name, "buffet") == 0 && n == 2) {
        add_tones(&rig->tunnel, rng, 16, v[1], 0.05, 0.25 * v[0]);
        add_name(rec->outside_names, sizeof rec->outside_names, "tunnel_buffet");
        say(&rec->outside, "tunnel_buffet.torque_Nm=%.9g\ntunnel_buffet.hz=%.9g\n", v[0], v[1]);
        rec->peak_hz = v[1];
    } else if (strcmp(name, "motor_lag") == 0) {
        rig->motor_lag_s = v[0];
        rec->needs_servo = true;
        add_name(rec->outside_names, sizeof rec->outside_names, "motor_lag");
        say(&rec->outside, "motor_lag.lag_s=%.9g\n", v[0]);
    } else if (strcmp(name, "eccentricity") == 0) {
        rig->eccentricity_rad = v[0];
        rig->eccentricity_phase_rad = truth_rng_uniform(rng, -0.3, 0.3);
        add_name(rec->outside_names, sizeof rec->outside_names, "encoder_eccentricity");
        say(&rec->outside, "encoder_eccentricity.eccentricity_rad=%.9g\nencoder_eccentricity.phase_rad=%.9g\n",
            v[0], rig->eccentricity_phase_rad);
    } else {
        return "unknown --effect (or missing value)";
    }
    return NULL;
}

/* The board's open-loop modes (firmware/servo.h describes them; written
 * here from that description): chirp, a 9-bit PRBS, rectangular pulses. */
static void excitation(const char *kind, truth_rng *rng, double dt, size_t n, double *u)
{
    memset(u, 0, n * sizeof *u);
    const double duration = (double)(n - 1u) * dt - 0.4;
    if (strcmp(kind, "chirp") == 0) {
        const double a = truth_rng_uniform(rng, 0.8, 1.5), f0 = 0.5, f1 = truth_rng_uniform(rng, 5.0, 8.0);
        for (size_t k = 0; k < n && (double)k * dt < duration; ++k) {
            const double t = (double)k * dt;
            u[k] = a * sin(2.0 * PI * (f0 * t + 0.5 * (f1 - f0) * t * t / duration));
        }
    } else if (strcmp(kind, "prbs") == 0) {
        const double a = truth_rng_uniform(rng, 0.5, 1.0);
        const size_t bit = (size_t)truth_rng_uniform(rng, 20.0, 50.0);
        unsigned lfsr = 1u + (unsigned)truth_rng_uniform(rng, 0.0, 510.0);
        for (size_t k = 0; k < n && (double)k * dt < duration; ++k) {
            if (k % bit == 0u && k > 0u) {
                const unsigned b = ((lfsr >> 8) ^ (lfsr >> 4)) & 1u; /* x^9 + x^5 + 1 */
                lfsr = ((lfsr << 1) | b) & 0x1FFu;
            }
            u[k] = (lfsr & 1u) ? a : -a;
        }
    } else { /* pulses */
        double t0 = truth_rng_uniform(rng, 0.1, 0.3);
        while (t0 < duration - 0.3) {
            const double width = truth_rng_uniform(rng, 0.1, 0.3);
            const double a = truth_rng_uniform(rng, 0.8, 1.5) * truth_rng_sign(rng);
            for (size_t k = (size_t)(t0 / dt); k < n && (double)k * dt < t0 + width; ++k) {
                u[k] = a;
            }
            t0 += width + truth_rng_uniform(rng, 0.3, 0.7);
        }
    }
}

static int write_log(const char *path, const double *angle, const double *u, size_t n, double dt)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "truthgen: %s: %s\n", path, strerror(errno));
        return -1;
    }
    fprintf(f, "# rollrig-log 1\n# sample_hz=%.9g\n# encoder_cpr=%.0f\n# sigma0_rad=0.523\n# u_inf_mps=91\n"
               "# generator=tests/truth/truthgen\nt_s,enc_counts,u_Nm\n",
            1.0 / dt, CPR);
    for (size_t k = 0; k < n; ++k) {
        const long counts = lround(angle[k] * CPR / (2.0 * PI)); /* nearest count: zero at a count's centre */
        fprintf(f, "%.6f,%ld,%.9g\n", (double)k * dt, counts, u != NULL ? u[k] : 0.0);
    }
    if (fclose(f) != 0) {
        fprintf(stderr, "truthgen: %s: write failed\n", path);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *name = NULL, *preset = NULL, *excite = NULL, *out = NULL;
    const char *effects[MAX_EFFECTS];
    int n_effects = 0, fit_runs = 2, holdout_runs = 1;
    double duration = 3.0;
    long long seed = -1;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (i + 1 >= argc) {
            return usage("option without value");
        }
        const char *v = argv[++i];
        if (strcmp(a, "--case") == 0) {
            name = v;
        } else if (strcmp(a, "--preset") == 0) {
            preset = v;
        } else if (strcmp(a, "--excite") == 0) {
            excite = v;
        } else if (strcmp(a, "--out") == 0) {
            out = v;
        } else if (strcmp(a, "--seed") == 0) {
            char *end;
            seed = strtoll(v, &end, 10);
            if (end == v || *end != '\0') {
                return usage("--seed: a whole number >= 0");
            }
        } else if (strcmp(a, "--fit-runs") == 0) {
            fit_runs = atoi(v);
        } else if (strcmp(a, "--holdout-runs") == 0) {
            holdout_runs = atoi(v);
        } else if (strcmp(a, "--duration") == 0) {
            duration = atof(v);
        } else if (strcmp(a, "--effect") == 0) {
            if (n_effects == MAX_EFFECTS) {
                return usage("too many --effect");
            }
            effects[n_effects++] = v;
        } else {
            return usage("unknown option");
        }
    }
    if (name == NULL || preset == NULL || excite == NULL || out == NULL || seed < 0) {
        return usage("--case, --preset, --seed, --excite and --out are required");
    }
    const bool servo = strcmp(excite, "free") != 0;
    if (servo && strcmp(excite, "chirp") != 0 && strcmp(excite, "prbs") != 0 && strcmp(excite, "pulses") != 0) {
        return usage("--excite: free, chirp, prbs or pulses");
    }
    if (fit_runs < 1 || holdout_runs < 1 || fit_runs + holdout_runs > MAX_RUNS || !(duration >= 1.0 && duration <= 20.0)) {
        return usage("run counts 1.., at most 8 runs, duration 1 .. 20 s");
    }

    truth_rng rng = truth_rng_seed((uint64_t)seed);
    truth_rig rig = truth_rig_plain();
    if (truth_wing_preset(&rig.wing, preset) != 0) {
        return usage("unknown --preset");
    }
    for (unsigned k = 0; k < rig.wing.order + 2u; ++k) {
        rig.wing.e[k] *= 1.0 + truth_rng_uniform(&rng, -0.05, 0.05);
    }
    rig.wing.T_s = truth_rng_uniform(&rng, 0.08, 0.12);

    truth_record rec;
    memset(&rec, 0, sizeof rec);
    for (int i = 0; i < n_effects; ++i) {
        const char *why = apply_effect(effects[i], &rig, &rng, &rec);
        if (why != NULL) {
            fprintf(stderr, "truthgen: --effect %s: %s\n", effects[i], why);
            return 2;
        }
    }
    if (rec.needs_servo && !servo) {
        return usage("motor_lag needs a servo excitation");
    }

    const size_t n = (size_t)lround(duration / rig.sample_s) + 1u;
    double *angle = malloc(n * sizeof *angle), *u = malloc(n * sizeof *u);
    if (angle == NULL || u == NULL) {
        fprintf(stderr, "truthgen: out of memory\n");
        return 1;
    }
    truth_text runs;
    memset(&runs, 0, sizeof runs);
    const double first_sign = truth_rng_sign(&rng);
    double sting_rms = 0.0;
    for (int r = 0; r < fit_runs + holdout_runs; ++r) {
        double phi0;
        if (servo) {
            phi0 = truth_rng_uniform(&rng, -0.15, 0.15);
            excitation(excite, &rng, rig.sample_s, n, u);
        } else {
            phi0 = r < fit_runs ? first_sign * (r % 2 ? -1.0 : 1.0) * truth_rng_uniform(&rng, 0.7, 1.15)
                                : truth_rng_sign(&rng) * truth_rng_uniform(&rng, 0.5, 1.0);
        }
        truth_run_stats st;
        const int err = truth_release(&rig, phi0, servo ? u : NULL, n, angle, NULL, &st);
        if (err != 0) {
            fprintf(stderr, "truthgen: %s run %d: the release failed (%d)\n", name, r + 1, err);
            return 1;
        }
        sting_rms = fmax(sting_rms, st.sting_rms_rad);
        char path[4096];
        snprintf(path, sizeof path, "%s/%s%d.csv", out, name, r + 1);
        if (write_log(path, angle, servo ? u : NULL, n, rig.sample_s) != 0) {
            return 1;
        }
        say(&runs, "run%d=%s%d.csv,%s,phi0_rad=%.9g,sticks=%lu,slips=%lu\n", r + 1, name, r + 1,
            r < fit_runs ? "fit" : "holdout", phi0, st.stick_events, st.slip_events);
    }

    char path[4096];
    snprintf(path, sizeof path, "%s/%s.truth", out, name);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "truthgen: %s: %s\n", path, strerror(errno));
        return 1;
    }
    fprintf(f, "# rollrig-truth 1\ncase=%s\nseed=%lld\npreset=%s\nexcitation=%s\nT_s=%.9g\ne=", name, seed,
            preset, excite, rig.wing.T_s);
    for (unsigned k = 0; k < rig.wing.order + 2u; ++k) {
        fprintf(f, "%s%.9g", k ? "," : "", rig.wing.e[k]);
    }
    const char *expect = rec.lib_names[0] ? "effects" : rec.outside_names[0] ? "unexplained" : "none";
    fprintf(f, "\nfit_runs=%d\nholdout_runs=%d\n%sexpect=%s\neffects=%s\n%soutside=%s\n%s", fit_runs,
            holdout_runs, runs.text, expect, rec.lib_names[0] ? rec.lib_names : "none", rec.lib.text,
            rec.outside_names[0] ? rec.outside_names : "none", rec.outside.text);
    if (rec.peak_hz > 0.0) {
        fprintf(f, "peak_hz=%.9g\n", rec.peak_hz);
    }
    if (rig.sting_hz > 0.0) {
        fprintf(f, "sting_mode.sting_rms_rad=%.9g\n", sting_rms);
    }
    if (fclose(f) != 0) {
        fprintf(stderr, "truthgen: %s: write failed\n", path);
        return 1;
    }
    free(angle);
    free(u);
    return 0;
}
