/*
 * Host half of make bench: model steps per second for each integrator
 * against the convolution form (eqs. 19-20) with three kernels - tabulated
 * once (the strongest form), rm_sin per tap, the C library's sinf per tap
 * (the straightforward transcription) - at 0.2, 0.1, 0.05 and 1 ms, in one
 * process; every timed run is checked bit for bit against an untimed run
 * of the same kind (exit status 1 if one differs). Then accuracy per cost.
 *
 *   bench_host [--board-euler INSNS] [--board-rk4 INSNS]
 *
 * The board's instructions per step (poly5_ic1, from bench_board under
 * QEMU) turn steps per simulated second into instructions per simulated
 * second; without them that column is left out.
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "convolution.h"
#include "model.h"
#include "release_run.h"

#define SIM_SECONDS 3.0
#define MIN_TIMED_SECONDS 0.1
#define ROUNDS 5
/* A timed run is the release's first TIMED_STEPS_MAX steps at most (all
 * 3 s at 0.2 ms and coarser): the convolution's cost per step does not
 * depend on the state, and the sine per sample at 0.05 ms would otherwise
 * take seconds per run. */
#define TIMED_STEPS_MAX 15000u

typedef enum {
    RUN_EULER,
    RUN_RK4,
    RUN_CONV_TABLE,
    RUN_CONV_RM_SIN,
    RUN_CONV_SINF,
    RUN_KINDS
} run_kind;

static const char *const run_names[RUN_KINDS] = {
    "state-space Euler", "state-space RK4", "convolution, kernel tabulated",
    "convolution, kernel rm_sin per tap", "convolution, kernel libc sinf per tap"};

static int run(run_kind kind, const char *preset, double dt, uint32_t steps, double *phi)
{
    const double phi0 = release_angle(preset);
    switch (kind) {
    case RUN_EULER: return release_run(preset, phi0, dt, MODEL_INTEGRATOR_EULER, steps, phi);
    case RUN_RK4: return release_run(preset, phi0, dt, MODEL_INTEGRATOR_RK4, steps, phi);
    case RUN_CONV_TABLE: return conv_run(preset, phi0, dt, CONV_KERNEL_TABLE, steps, phi);
    case RUN_CONV_RM_SIN: return conv_run(preset, phi0, dt, CONV_KERNEL_RM_SIN, steps, phi);
    default: return conv_run(preset, phi0, dt, CONV_KERNEL_LIBC_SINF, steps, phi);
    }
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint32_t steps_for(double seconds, double dt)
{
    return (uint32_t)floor(seconds / dt + 0.5);
}

/* Runs whose trajectory differed from the untimed run of the same kind:
 * a timed loop that computed something else would time the wrong thing. */
typedef struct {
    uint32_t runs;
    uint32_t mismatched;
} run_audit;

/*
 * Steps per second of the fastest run of one timed round: the run repeated
 * for at least MIN_TIMED_SECONDS of run time (the fastest run is the one
 * the other processes of a shared machine disturbed least); each run's
 * trajectory is compared, outside the clock, with the untimed reference
 * ref (steps + 1 values).
 */
static double timed_round(run_kind kind, const char *preset, double dt, uint32_t steps,
                          const double *ref, double *phi, run_audit *audit)
{
    double elapsed = 0.0;
    double fastest = 0.0;
    while (elapsed < MIN_TIMED_SECONDS) {
        const double t0 = now_s();
        const int err = run(kind, preset, dt, steps, phi);
        const double run_s = now_s() - t0;
        elapsed += run_s;
        audit->runs++;
        if (err != 0 || memcmp(phi, ref, (steps + 1u) * sizeof *phi) != 0) {
            audit->mismatched++;
            return 0.0;
        }
        fastest = fmax(fastest, (double)steps / run_s);
    }
    return fastest;
}

/* Best-of-ROUNDS steps per second of every kind at step dt, rounds outside
 * and kinds inside, so that a change of machine load hits every kind alike. */
static int measure_rates(const char *preset, double dt, double rate[RUN_KINDS], run_audit *audit)
{
    const uint32_t steps = steps_for(SIM_SECONDS, dt) < TIMED_STEPS_MAX ? steps_for(SIM_SECONDS, dt)
                                                                        : TIMED_STEPS_MAX;
    double *phi = malloc((steps + 1u) * sizeof *phi);
    double *ref = malloc((size_t)RUN_KINDS * (steps + 1u) * sizeof *ref);
    int ok = phi != NULL && ref != NULL;
    for (int kind = 0; ok && kind < RUN_KINDS; ++kind) {
        rate[kind] = 0.0;
        ok = run((run_kind)kind, preset, dt, steps, ref + (size_t)kind * (steps + 1u)) == 0;
    }
    for (int round = 0; ok && round < ROUNDS; ++round) {
        for (int kind = 0; kind < RUN_KINDS; ++kind) {
            rate[kind] = fmax(rate[kind], timed_round((run_kind)kind, preset, dt, steps,
                                                      ref + (size_t)kind * (steps + 1u), phi, audit));
        }
    }
    free(phi);
    free(ref);
    return ok ? 0 : -1;
}

/* Returns 0, or -1 when a run failed or a timed run's trajectory differed. */
static int bench_throughput(void)
{
    const char *preset = "poly5_ic1";
    const double dts[] = {0.0002, 0.0001, 0.00005, 0.001};
    run_audit audit = {0u, 0u};
    printf("host: steps per second, %s from %.2f rad, release of %.0f s (its first %u steps at "
           "most), fastest run of %d interleaved rounds\n",
           preset, release_angle(preset), SIM_SECONDS, TIMED_STEPS_MAX, ROUNDS);
    printf("host:   %-7s %-38s %12s %9s %8s %8s %8s\n", "dt", "form", "steps/s", "ns/step",
           "x tab", "x rm_sin", "x sinf");
    double at_02ms[RUN_KINDS] = {0.0};
    for (size_t i = 0; i < sizeof dts / sizeof dts[0]; ++i) {
        double rate[RUN_KINDS];
        if (measure_rates(preset, dts[i], rate, &audit) != 0) {
            fprintf(stderr, "bench_host: a run at dt %g s failed\n", dts[i]);
            return -1;
        }
        if (audit.mismatched != 0u) {
            fprintf(stderr,
                    "bench_host: %u of %u timed runs at dt %g s did not reproduce their untimed "
                    "trajectory: the timing is not of the computation it names\n",
                    audit.mismatched, audit.runs, dts[i]);
            return -1;
        }
        if (i == 0u) {
            memcpy(at_02ms, rate, sizeof at_02ms);
        }
        for (int kind = 0; kind < RUN_KINDS; ++kind) {
            printf("host:   %4.2f ms %-38s %12.0f %9.1f %7.1fx %7.1fx %7.1fx\n", dts[i] * 1e3,
                   run_names[kind], rate[kind], 1e9 / rate[kind], rate[kind] / rate[RUN_CONV_TABLE],
                   rate[kind] / rate[RUN_CONV_RM_SIN], rate[kind] / rate[RUN_CONV_SINF]);
        }
    }
    /* The convolution step is the state-space Euler step's work (the same
     * evaluation and update) plus the dot product: the difference per tap
     * is the cost of one tap. */
    const uint32_t taps = conv_taps(preset, dts[0]);
    const double step_ns = 1e9 / at_02ms[RUN_EULER];
    const double tap_ns = (1e9 / at_02ms[RUN_CONV_TABLE] - step_ns) / (double)taps;
    const double needed_taps = 100.0 * step_ns / tap_ns;
    const double delay_s = dts[0] * (double)(taps + 1u);
    printf("host: why not 100x the tabulated kernel at 0.2 ms: its dot product is %u taps x %.2f ns "
           "(a multiply and an add each, every add waiting for the last) = %.0f ns per step, against "
           "one state-space Euler step of %.1f ns; 100x needs about %.0f taps (dt %.3f ms)\n",
           taps, tap_ns, tap_ns * (double)taps, step_ns, needed_taps,
           1e3 * delay_s / (needed_taps + 1.0));
    printf("host: all %u timed runs reproduced their untimed trajectory bit for bit\n", audit.runs);
    return 0;
}

static double max_abs_diff(const double *a, size_t stride_a, const double *b, size_t stride_b,
                           size_t n)
{
    double worst = 0.0;
    for (size_t k = 0; k < n; ++k) {
        const double d = fabs(a[k * stride_a] - b[k * stride_b]);
        worst = d > worst || isnan(d) ? d : worst;
    }
    return worst;
}

/* The paper's derivation: a x1 equals the convolution integral. */
static void bench_crosscheck(void)
{
    const double dt = 0.0002;
    const uint32_t steps = steps_for(SIM_SECONDS, dt);
    double *ss = malloc((steps + 1u) * sizeof *ss);
    double *conv = malloc((steps + 1u) * sizeof *conv);
    if (ss != NULL && conv != NULL && run(RUN_EULER, "poly5_ic1", dt, steps, ss) == 0 &&
        run(RUN_CONV_TABLE, "poly5_ic1", dt, steps, conv) == 0) {
        printf("host: state-space vs convolution form, Euler 0.2 ms, poly5_ic1: max |dphi| = %.2e "
               "rad over 3 s\n",
               max_abs_diff(ss, 1u, conv, 1u, steps + 1u));
    }
    free(ss);
    free(conv);
}

typedef struct {
    int integrator;
    double dt;
} accuracy_case;

static const accuracy_case accuracy_cases[] = {
    {MODEL_INTEGRATOR_EULER, 0.00005}, {MODEL_INTEGRATOR_EULER, 0.0001},
    {MODEL_INTEGRATOR_EULER, 0.0002},  {MODEL_INTEGRATOR_EULER, 0.0005},
    {MODEL_INTEGRATOR_EULER, 0.001},   {MODEL_INTEGRATOR_RK4, 0.00025},
    {MODEL_INTEGRATOR_RK4, 0.0005},    {MODEL_INTEGRATOR_RK4, 0.001},
    {MODEL_INTEGRATOR_RK4, 0.002},
};
#define ACCURACY_CASES (sizeof accuracy_cases / sizeof accuracy_cases[0])
#define REF_DT 0.000025

static void bench_accuracy(double euler_insns, double rk4_insns)
{
    const uint32_t ref_steps = steps_for(SIM_SECONDS, REF_DT);
    double *ref = malloc((ref_steps + 1u) * sizeof *ref);
    double *half = malloc((ref_steps / 2u + 1u) * sizeof *half);
    double *phi = malloc((ref_steps + 1u) * sizeof *phi);
    if (ref == NULL || half == NULL || phi == NULL) {
        free(ref);
        free(half);
        free(phi);
        return;
    }
    printf("accuracy: max |phi - phi_converged| over 3 s, float32 model; converged = float64 RK4 "
           "at %.3f ms\n",
           REF_DT * 1e3);
    double errors[4][ACCURACY_CASES];
    const char *presets[4];
    for (uint32_t i = 0; i < 4u; ++i) {
        const char *preset = model_preset_name(i);
        presets[i] = preset;
        const double phi0 = release_angle(preset);
        release_run_f64(preset, phi0, REF_DT, MODEL_INTEGRATOR_RK4, ref_steps, ref);
        release_run_f64(preset, phi0, 2.0 * REF_DT, MODEL_INTEGRATOR_RK4, ref_steps / 2u, half);
        /* Richardson: RK4 error scales as dt^4, so the reference is off by
         * about |ref(dt) - ref(2 dt)| / 15. */
        printf("accuracy:   %-10s converged solution error (Richardson) %.1e rad\n", preset,
               max_abs_diff(ref, 2u, half, 1u, ref_steps / 2u + 1u) / 15.0);
        for (size_t c = 0; c < ACCURACY_CASES; ++c) {
            const double dt = accuracy_cases[c].dt;
            const uint32_t steps = steps_for(SIM_SECONDS, dt);
            const size_t stride = (size_t)floor(dt / REF_DT + 0.5);
            errors[i][c] = release_run(preset, phi0, dt, accuracy_cases[c].integrator, steps, phi) == 0
                               ? max_abs_diff(phi, 1u, ref, stride, steps + 1u)
                               : (double)NAN;
        }
    }
    printf("accuracy: %-6s %8s", "integ", "dt ms");
    for (int i = 0; i < 4; ++i) {
        printf(" %11s", presets[i]);
    }
    printf(" %14s\n", "insns/sim s");
    for (size_t c = 0; c < ACCURACY_CASES; ++c) {
        const int euler = accuracy_cases[c].integrator == MODEL_INTEGRATOR_EULER;
        printf("accuracy: %-6s %8.3f", euler ? "euler" : "rk4", accuracy_cases[c].dt * 1e3);
        for (int i = 0; i < 4; ++i) {
            printf(" %11.2e", errors[i][c]);
        }
        const double insns = euler ? euler_insns : rk4_insns;
        if (insns > 0.0) {
            printf(" %14.3e\n", insns / accuracy_cases[c].dt);
        } else {
            printf(" %14s\n", "(no board)");
        }
    }
    printf("accuracy: one encoder count = %.2e rad\n", 2.0 * 3.14159265358979323846 / 16384.0);
    free(ref);
    free(half);
    free(phi);
}

int main(int argc, char **argv)
{
    double euler_insns = 0.0;
    double rk4_insns = 0.0;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--board-euler") == 0) {
            euler_insns = atof(argv[i + 1]);
        } else if (strcmp(argv[i], "--board-rk4") == 0) {
            rk4_insns = atof(argv[i + 1]);
        } else {
            fprintf(stderr, "bench_host: unknown option '%s'\n", argv[i]);
            return 2;
        }
    }
    if (bench_throughput() != 0) {
        return 1;
    }
    bench_crosscheck();
    bench_accuracy(euler_insns, rk4_insns);
    printf("host: sizeof(model_state) %zu bytes (MODEL_DELAY_CAPACITY %u)\n", sizeof(model_state),
           (unsigned)MODEL_DELAY_CAPACITY);
    return 0;
}
