/*
 * truthscore: scores one rollsim trace summary.json against the truth file
 * truthgen wrote for the case (docs/trace-suite.md, "Scoring").
 *
 *   truthscore TRUTH SUMMARY_JSON
 *   truthscore TRUTH --failed WHY
 *
 * Prints one tab-separated ROW line (case, excitation, truth, verdict,
 * size error, T, held-out RMS, false discovery, pass and why) and one
 * DETECT line per library effect in the truth. Reads the summary's
 * "effects", "partly_explained", "unexplained_peaks" and "T_interval_s"
 * when present, else "effect", "effect_params" and "unexplained_peak_hz".
 * With --failed WHY (trace wrote no summary) the row says so and fails.
 * Exit 0 scored (pass or fail is in the row), 1 unreadable input, 2 usage.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "truth_json.h"

#define MAX_KEYS 256
#define MAX_NAMED 8

typedef struct {
    char *key[MAX_KEYS];
    char *value[MAX_KEYS];
    size_t n;
    char *text;
} kv_file;

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "truthscore: %s: %s\n", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1u << 16, len = 0;
    char *buf = malloc(cap + 1u);
    size_t got;
    while (buf != NULL && (got = fread(buf + len, 1, cap - len, f)) > 0u) {
        len += got;
        if (len == cap) {
            char *bigger = realloc(buf, 2u * cap + 1u);
            if (bigger == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = bigger;
            cap *= 2u;
        }
    }
    fclose(f);
    if (buf != NULL) {
        buf[len] = '\0';
    }
    return buf;
}

static bool read_kv(const char *path, kv_file *kv)
{
    memset(kv, 0, sizeof *kv);
    kv->text = slurp(path);
    if (kv->text == NULL) {
        return false;
    }
    for (char *line = strtok(kv->text, "\n"); line != NULL; line = strtok(NULL, "\n")) {
        char *eq = strchr(line, '=');
        if (line[0] == '#' || eq == NULL || kv->n == MAX_KEYS) {
            continue;
        }
        *eq = '\0';
        kv->key[kv->n] = line;
        kv->value[kv->n] = eq + 1;
        ++kv->n;
    }
    return true;
}

static const char *kv_get(const kv_file *kv, const char *key)
{
    for (size_t i = 0; i < kv->n; ++i) {
        if (strcmp(kv->key[i], key) == 0) {
            return kv->value[i];
        }
    }
    return NULL;
}

static double kv_num(const kv_file *kv, const char *key)
{
    const char *v = kv_get(kv, key);
    return v != NULL ? strtod(v, NULL) : (double)NAN;
}

/* Is name one of the comma-separated words of list? */
static bool in_list(const char *list, const char *name)
{
    const size_t len = strlen(name);
    for (const char *p = list; p != NULL && *p != '\0';) {
        const char *comma = strchr(p, ',');
        const size_t wl = comma != NULL ? (size_t)(comma - p) : strlen(p);
        if (wl == len && strncmp(p, name, len) == 0) {
            return true;
        }
        p = comma != NULL ? comma + 1 : NULL;
    }
    return false;
}

/* The value that measures an effect's size (BOARD.md value names). */
static const char *primary_value(const char *effect)
{
    static const char *const table[][2] = {
        {"coulomb_friction", "coulomb_Nm"},       {"stick_slip_friction", "coulomb_Nm"},
        {"quadratic_damping", "quad_damping_Nms2"}, {"gravity_imbalance", "imbalance_Nm"},
        {"encoder_offset", "encoder_offset_rad"}, {"measurement_delay", "measurement_delay_s"},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; ++i) {
        if (strcmp(table[i][0], effect) == 0) {
            return table[i][1];
        }
    }
    return NULL;
}

typedef struct {
    const char *name;
    const json_value *params;
} named_effect;

/* The effects trace kept: "effects" when present, else "effect". */
static size_t kept_effects(const json_value *summary, named_effect *out)
{
    size_t n = 0;
    const json_value *list = json_member(summary, "effects");
    if (list != NULL && list->kind == JSON_ARRAY) {
        for (const json_value *e = list->child; e != NULL && n < MAX_NAMED; e = e->next) {
            const char *name = json_string(json_member(e, "name"));
            if (name != NULL) {
                out[n].name = name;
                out[n].params = json_member(e, "params");
                ++n;
            }
        }
        return n;
    }
    const char *effect = json_string(json_member(summary, "effect"));
    if (effect != NULL && strcmp(effect, "none") != 0 && strcmp(effect, "unexplained") != 0) {
        out[0].name = effect;
        out[0].params = json_member(summary, "effect_params");
        n = 1;
    }
    return n;
}

/* The strongest unexplained peak: "unexplained_peaks"[0].hz, else
 * "unexplained_peak_hz"; NAN when none. */
static double first_peak(const json_value *summary)
{
    const json_value *peaks = json_member(summary, "unexplained_peaks");
    if (peaks != NULL && peaks->kind == JSON_ARRAY) {
        return peaks->child != NULL ? json_number(json_member(peaks->child, "hz")) : (double)NAN;
    }
    return json_number(json_member(summary, "unexplained_peak_hz"));
}

static void append(char *buf, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static void append(char *buf, size_t size, const char *fmt, ...)
{
    const size_t used = strlen(buf);
    if (used + 1u < size) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(buf + used, size - used, fmt, ap);
        va_end(ap);
    }
}

int main(int argc, char **argv)
{
    const bool failed = argc == 4 && strcmp(argv[2], "--failed") == 0;
    if (argc != 3 && !failed) {
        fprintf(stderr, "usage: truthscore TRUTH SUMMARY_JSON | TRUTH --failed WHY\n");
        return 2;
    }
    kv_file truth;
    if (!read_kv(argv[1], &truth)) {
        return 1;
    }
    char *text = failed ? calloc(3, 1) : slurp(argv[2]);
    if (failed && text != NULL) {
        memcpy(text, "{}", 2); /* nothing from trace: every check fails */
    }
    if (text == NULL) {
        return 1;
    }
    size_t bad_at = 0;
    json_value *summary = json_parse(text, &bad_at);
    if (summary == NULL) {
        fprintf(stderr, "truthscore: %s: not JSON at byte %zu\n", argv[2], bad_at);
        return 1;
    }
    const char *case_name = kv_get(&truth, "case");
    const char *expect = kv_get(&truth, "expect");
    const char *lib = kv_get(&truth, "effects");
    const char *outside = kv_get(&truth, "outside");
    const char *excitation = kv_get(&truth, "excitation");
    if (case_name == NULL || expect == NULL || lib == NULL || outside == NULL || excitation == NULL) {
        fprintf(stderr, "truthscore: %s: not a truth file (case, expect, effects, outside, excitation)\n", argv[1]);
        return 1;
    }
    const double peak_true = kv_num(&truth, "peak_hz");
    const double T_true = kv_num(&truth, "T_s");

    named_effect kept[MAX_NAMED];
    const size_t n_kept = kept_effects(summary, kept);
    const char *effect = json_string(json_member(summary, "effect"));
    const json_value *partly = json_member(summary, "partly_explained");
    const double peak = first_peak(summary);
    const double T_got = json_number(json_member(summary, "T_s"));
    const double before = json_number(json_member(summary, "rms_before_rad"));
    const double after = json_number(json_member(summary, "rms_after_rad"));
    const json_value *interval = json_member(summary, "T_interval_s");

    char why[512] = "", got[512] = "", size[256] = "";
    bool used[MAX_NAMED] = {false};
    bool verdict_ok = true;
    const bool has_lib = strcmp(lib, "none") != 0;
    const bool has_outside = strcmp(outside, "none") != 0;
    /* Every library effect of the truth named (by one of its accepted
     * names), and its size. */
    char lib_copy[256];
    snprintf(lib_copy, sizeof lib_copy, "%s", has_lib ? lib : "");
    char detect[1024] = "";
    for (char *name = strtok(lib_copy, ","); name != NULL; name = strtok(NULL, ",")) {
        char key[128];
        snprintf(key, sizeof key, "accept.%s", name);
        const char *accept = kv_get(&truth, key);
        const char *value = primary_value(name);
        snprintf(key, sizeof key, "%s.%s", name, value != NULL ? value : "?");
        const double size_true = kv_num(&truth, key);
        size_t hit = MAX_NAMED;
        for (size_t i = 0; i < n_kept && hit == MAX_NAMED; ++i) {
            if (!used[i] && accept != NULL && in_list(accept, kept[i].name)) {
                hit = i;
            }
        }
        if (hit == MAX_NAMED) {
            verdict_ok = false;
            append(why, sizeof why, "%s missed; ", name);
            append(size, sizeof size, "%s-", size[0] ? "/" : "");
        } else {
            used[hit] = true;
            const double found = json_number(json_member(kept[hit].params, value));
            const double rel = (found - size_true) / fabs(size_true);
            if (isfinite(rel)) {
                append(size, sizeof size, "%s%+.1f%%", size[0] ? "/" : "", 100.0 * rel);
            } else {
                append(size, sizeof size, "%s?", size[0] ? "/" : "");
            }
        }
        append(detect, sizeof detect, "DETECT\t%s\t%.6g\t%s\t%d\n", name, size_true, excitation, hit != MAX_NAMED);
    }
    bool false_discovery = false;
    for (size_t i = 0; i < n_kept; ++i) {
        append(got, sizeof got, "%s", got[0] ? "+" : "");
        append(got, sizeof got, "%s", kept[i].name);
        if (!used[i]) {
            false_discovery = true;
            verdict_ok = false;
            append(why, sizeof why, "false %s; ", kept[i].name);
        }
    }
    if (n_kept == 0u) {
        append(got, sizeof got, "%s", failed ? "trace failed" : effect != NULL ? effect : "?");
    }
    const bool partly_true = partly != NULL && partly->kind == JSON_BOOL && partly->number != 0.0;
    if (partly_true) {
        append(got, sizeof got, "%s", " (partly)");
    }
    if (isfinite(peak)) {
        append(got, sizeof got, " @%.2fHz", peak);
    }
    if (strcmp(expect, "none") == 0) {
        if (effect == NULL || strcmp(effect, "none") != 0) {
            verdict_ok = false;
            append(why, sizeof why, "verdict %s, not none; ", effect != NULL ? effect : "?");
        }
    } else if (strcmp(expect, "unexplained") == 0) {
        if (effect == NULL || strcmp(effect, "unexplained") != 0) {
            verdict_ok = false;
            append(why, sizeof why, "verdict %s, not unexplained; ", effect != NULL ? effect : "?");
        }
    }
    if (has_outside && isfinite(peak_true)) {
        if (!(fabs(peak - peak_true) <= 0.1 * peak_true)) {
            verdict_ok = false;
            if (isfinite(peak)) {
                append(why, sizeof why, "peak %.2f Hz not within 10 %% of %.2f Hz; ", peak, peak_true);
            } else {
                append(why, sizeof why, "no unexplained peak (truth %.2f Hz); ", peak_true);
            }
        }
    }
    if (has_lib && has_outside && partly != NULL && !partly_true) {
        verdict_ok = false;
        append(why, sizeof why, "%s", "not partly_explained; ");
    }
    const bool T_ok = fabs(T_got - T_true) <= 0.01;
    if (!T_ok) {
        append(why, sizeof why, "T off by %.1f ms; ", 1e3 * (T_got - T_true));
    }
    /* Library effects alone: the held-out RMS at least halved, or brought
     * down to the quantization floor (an effect worth less than two floors
     * cannot be halved: the floor stays); with an effect outside the
     * library too, lowered. */
    const double floor_rad = json_number(json_member(summary, "noise_floor_rad"));
    bool rms_ok = true;
    if (has_lib) {
        rms_ok = has_outside ? after < before : after <= 0.5 * before || after <= 1.1 * floor_rad;
        if (!rms_ok) {
            append(why, sizeof why, "held-out RMS only x%.2f; ", after / before);
        }
    }
    const char *in_interval = "-";
    if (interval != NULL && interval->kind == JSON_ARRAY && interval->child != NULL && interval->child->next != NULL) {
        const double lo = json_number(interval->child), hi = json_number(interval->child->next);
        in_interval = T_true >= lo && T_true <= hi ? "yes" : "no";
    }
    char truth_desc[512] = "";
    snprintf(truth_desc, sizeof truth_desc, "%s", has_lib ? lib : "");
    if (has_outside) {
        append(truth_desc, sizeof truth_desc, "%s", truth_desc[0] ? "+" : "");
        append(truth_desc, sizeof truth_desc, "%s", outside);
        if (isfinite(peak_true)) {
            append(truth_desc, sizeof truth_desc, " @%.2fHz", peak_true);
        }
    }
    if (!truth_desc[0]) {
        snprintf(truth_desc, sizeof truth_desc, "none");
    }
    const bool pass = !failed && verdict_ok && T_ok && rms_ok;
    if (failed) {
        snprintf(why, sizeof why, "%s; ", argv[3]); /* the only reason that counts */
    }
    size_t wl = strlen(why);
    if (wl >= 2u) {
        why[wl - 2u] = '\0';
    }
    printf("ROW\t%s\t%s\t%s\t%s\t%s\t%.4f\t%.4f\t%+.1f\t%s\t%.3g\t%.3g\t%.2f\t%d\t%d\t%d\t%d\t%s\t%s\n", case_name,
           excitation, truth_desc, got, size[0] ? size : "-", T_true, T_got, 1e3 * (T_got - T_true), in_interval,
           before, after, after / before, false_discovery, verdict_ok, T_ok, rms_ok, pass ? "PASS" : "FAIL",
           why[0] ? why : "-");
    fputs(detect, stdout);
    json_free(summary);
    free(text);
    free(truth.text);
    return 0;
}
