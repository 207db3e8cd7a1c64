/* rollsim simulate: one release of the model, CSV and SVG out. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "atomic_file.h"
#include "commands.h"
#include "model.h"
#include "numtext.h"
#include "paramfile.h"
#include "riglog.h"
#include "sim.h"
#include "trace_out.h"

#define DT_RK4_DEFAULT 0.001
#define DT_EULER_DEFAULT 0.0002
#define T_END_DEFAULT 3.0

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rollsim simulate (--preset NAME | --params FILE) --phi0 RAD [options]\n"
            "\n"
            "  --preset NAME        linear_ic1, linear_ic2, poly5_ic1 or poly5_ic2\n"
            "  --params FILE        a parameter file (key = value; docs/host-tools.md)\n"
            "  --phi0 RAD           release angle; with --input it defaults to the log's\n"
            "                       first angle\n"
            "  --t-end S            end time, default %g s; with --input, the log's span.\n"
            "                       The last row is the first step at or after it\n"
            "  --dt S               step, default %g s for rk4, %g s (the paper's)\n"
            "                       for euler; the delay T must be at least two steps\n"
            "  --integrator NAME    rk4 (default: reaches one encoder count at 1 ms) or euler\n"
            "  --input FILE.csv     rig log whose u_Nm column drives the servo torque, sample\n"
            "                       and hold from t = 0; its period must be a whole multiple\n"
            "                       of dt\n"
            "  --out FILE.csv       CSV with the header\n"
            "                       %s and one\n"
            "                       row per step from t = 0 (default, or -: standard output)\n"
            "  --svg FILE.svg       roll angle and breakdown locations against time\n"
            "\n"
            "Warns when X_vb leaves the parameter set's envelope; stops with an error when the\n"
            "state becomes non-finite. Exit status: 0 done, 1 failed, 2 bad command line.\n",
            T_END_DEFAULT, DT_RK4_DEFAULT, DT_EULER_DEFAULT, TRACE_CSV_HEADER);
}

typedef struct {
    const char *preset, *params, *input, *out, *svg, *integrator;
    const char *phi0, *t_end, *dt;
} options;

/* --name VALUE or --name=VALUE into *opt; 0, or -1 after a message. */
static int parse_options(int argc, char **argv, options *opt)
{
    struct {
        const char *name;
        const char **value;
    } table[] = {{"--preset", &opt->preset}, {"--params", &opt->params},
                 {"--phi0", &opt->phi0},     {"--t-end", &opt->t_end},
                 {"--dt", &opt->dt},         {"--integrator", &opt->integrator},
                 {"--input", &opt->input},   {"--out", &opt->out},
                 {"--svg", &opt->svg}};
    for (int i = 1; i < argc; ++i) {
        const char *arg = argv[i];
        const char *eq = strchr(arg, '=');
        const size_t name_len = eq != NULL ? (size_t)(eq - arg) : strlen(arg);
        size_t k = 0;
        while (k < sizeof table / sizeof table[0] &&
               !(strlen(table[k].name) == name_len && strncmp(arg, table[k].name, name_len) == 0)) {
            ++k;
        }
        if (k == sizeof table / sizeof table[0]) {
            fprintf(stderr, "rollsim simulate: unknown option '%.*s' (", (int)name_len, arg);
            for (size_t j = 0; j < sizeof table / sizeof table[0]; ++j) {
                fprintf(stderr, "%s%s", j ? ", " : "", table[j].name);
            }
            fprintf(stderr, ")\n");
            return -1;
        }
        if (*table[k].value != NULL) {
            fprintf(stderr, "rollsim simulate: %s given twice\n", table[k].name);
            return -1;
        }
        if (eq != NULL) {
            *table[k].value = eq + 1;
        } else if (i + 1 < argc) {
            *table[k].value = argv[++i];
        } else {
            fprintf(stderr, "rollsim simulate: %s needs a value\n", table[k].name);
            return -1;
        }
    }
    return 0;
}

/* A number option; positive: it must be a positive number of seconds. */
static int number_option(const char *name, const char *text, double fallback, bool positive,
                         double *out)
{
    if (text == NULL) {
        *out = fallback;
        return 0;
    }
    const int e = parse_number_str(text, out);
    if (e != NUMPARSE_OK) {
        fprintf(stderr, "rollsim simulate: %s '%s' is %s\n", name, text, numparse_reason(e));
        return -1;
    }
    if (positive && !(*out > 0.0)) {
        fprintf(stderr, "rollsim simulate: %s '%s' must be a positive number of seconds\n", name,
                text);
        return -1;
    }
    return 0;
}

static int load_params(const options *opt, model_params *p)
{
    if ((opt->preset == NULL) == (opt->params == NULL)) {
        fprintf(stderr, "rollsim simulate: give one of --preset NAME or --params FILE\n");
        return 2;
    }
    if (opt->preset != NULL) {
        if (model_preset(opt->preset, p) != MODEL_OK) {
            fprintf(stderr, "rollsim simulate: unknown preset '%s' (", opt->preset);
            for (uint32_t i = 0; model_preset_name(i) != NULL; ++i) {
                fprintf(stderr, "%s%s", i ? ", " : "", model_preset_name(i));
            }
            fprintf(stderr, ")\n");
            return 2;
        }
        return 0;
    }
    char err[PARAMFILE_ERR_LEN];
    if (paramfile_read(opt->params, p, err) != 0) {
        fprintf(stderr, "rollsim simulate: %s\n", err);
        return 1;
    }
    return 0;
}

/* Everything but the parameters from the options; 0, 1 or 2 (exit status). */
static int configure(const options *opt, riglog *input, sim_config *cfg)
{
    if (opt->integrator == NULL || strcmp(opt->integrator, "rk4") == 0) {
        cfg->integrator = MODEL_INTEGRATOR_RK4;
    } else if (strcmp(opt->integrator, "euler") == 0) {
        cfg->integrator = MODEL_INTEGRATOR_EULER;
    } else {
        fprintf(stderr, "rollsim simulate: --integrator '%s' is neither rk4 nor euler\n",
                opt->integrator);
        return 2;
    }
    const double dt_default =
        cfg->integrator == MODEL_INTEGRATOR_RK4 ? DT_RK4_DEFAULT : DT_EULER_DEFAULT;
    if (number_option("--dt", opt->dt, dt_default, true, &cfg->dt_s) != 0) {
        return 2;
    }
    cfg->input = NULL;
    double t_end_default = T_END_DEFAULT, phi0_default = NAN;
    if (opt->input != NULL) {
        char err[RIGLOG_ERR_LEN];
        if (riglog_read(opt->input, input, err) != 0) {
            fprintf(stderr, "rollsim simulate: %s\n", err);
            return 1;
        }
        if (input->n < 2 && opt->t_end == NULL) {
            fprintf(stderr, "rollsim simulate: %s: one sample spans no time: give --t-end\n",
                    opt->input);
            return 1;
        }
        cfg->input = input;
        t_end_default = input->t_s[input->n - 1] - input->t_s[0];
        phi0_default = input->phi_rad[0];
    }
    if (number_option("--t-end", opt->t_end, t_end_default, true, &cfg->t_end_s) != 0 ||
        number_option("--phi0", opt->phi0, phi0_default, false, &cfg->phi0_rad) != 0) {
        return 2;
    }
    if (isnan(cfg->phi0_rad)) {
        fprintf(stderr, "rollsim simulate: --phi0 RAD is required\n");
        return 2;
    }
    return 0;
}

static void warn_envelope(const sim_trace *tr)
{
    if (tr->envelope_rows > 0) {
        fprintf(stderr,
                "rollsim simulate: warning: X_vb outside the parameter set's envelope on %zu of "
                "%zu rows (first at t = %.9g s): C_l there is extrapolated\n",
                tr->envelope_rows, tr->n, tr->first_envelope_t_s);
    }
}

int cmd_simulate(int argc, char **argv)
{
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        }
    }
    options opt;
    memset(&opt, 0, sizeof opt);
    if (parse_options(argc, argv, &opt) != 0) {
        return 2;
    }
    const char *inputs[] = {opt.params, opt.input};
    const char *outputs[] = {opt.out, opt.svg};
    if (atomic_check_distinct("simulate", inputs, 2, outputs, 2) != 0) {
        return 2;
    }
    model_params params;
    int status = load_params(&opt, &params);
    if (status != 0) {
        return status;
    }
    riglog input;
    memset(&input, 0, sizeof input);
    sim_config cfg = {.params = &params};
    status = configure(&opt, &input, &cfg);
    sim_trace tr;
    memset(&tr, 0, sizeof tr);
    char err[SIM_ERR_LEN];
    if (status == 0 && sim_run(&cfg, &tr, err) != 0) {
        fprintf(stderr, "rollsim simulate: %s\n", err);
        status = 1;
    }
    if (status == 0) {
        warn_envelope(&tr);
        char title[256];
        snprintf(title, sizeof title, "%s, phi0 = %.9g rad, %s at dt = %.9g s%s",
                 opt.preset != NULL ? opt.preset : opt.params, cfg.phi0_rad,
                 cfg.integrator == MODEL_INTEGRATOR_RK4 ? "RK4" : "Euler", cfg.dt_s,
                 opt.input != NULL ? ", torque from the input log" : "");
        if (trace_write(opt.out, opt.svg, &tr, title, err) != 0) {
            fprintf(stderr, "rollsim simulate: %s\n", err);
            status = 1;
        } else if (opt.out == NULL) {
            trace_put_csv(stdout, &tr);
            if (fflush(stdout) != 0) {
                fprintf(stderr, "rollsim simulate: stdout: write failed\n");
                status = 1;
            }
        }
    }
    sim_trace_free(&tr);
    riglog_free(&input);
    return status;
}
