#include "fw_commands.h"

#include <string.h>

#define MAX_TOKENS 7u

typedef struct {
    const char *s;
    size_t len;
} token;

static bool token_is(const token *t, const char *word)
{
    return strlen(word) == t->len && memcmp(word, t->s, t->len) == 0;
}

static int hex_digit(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

/* "0x" and exactly 8 hex digits: the bits of a float. */
static bool parse_float_bits(const token *t, double *out)
{
    if (t->len != 10u || t->s[0] != '0' || (t->s[1] != 'x' && t->s[1] != 'X')) {
        return false;
    }
    uint32_t bits = 0u;
    for (size_t i = 2u; i < 10u; ++i) {
        const int d = hex_digit(t->s[i]);
        if (d < 0) {
            return false;
        }
        bits = (bits << 4) | (uint32_t)d;
    }
    float f;
    memcpy(&f, &bits, sizeof f);
    *out = (double)f;
    return true;
}

/*
 * [+-]digits[.digits][(e|E)[+-]digits], at least one mantissa digit. Up to
 * 19 significant digits are kept, the exponent is bounded, so nothing
 * overflows; the value is mantissa * 10^exponent in double, which rounds to
 * the nearest float for any decimal a person or a tool writes (for exact
 * bits use the 0x form).
 */
static bool parse_decimal(const token *t, double *out)
{
    size_t i = 0u;
    bool negative = false;
    if (i < t->len && (t->s[i] == '+' || t->s[i] == '-')) {
        negative = t->s[i] == '-';
        i++;
    }
    uint64_t mantissa = 0u;
    int digits = 0;
    int kept = 0;
    int exponent = 0;
    for (; i < t->len && t->s[i] >= '0' && t->s[i] <= '9'; ++i, ++digits) {
        if (kept < 19) {
            mantissa = mantissa * 10u + (uint64_t)(t->s[i] - '0');
            kept += mantissa != 0u;
        } else {
            exponent++;
        }
    }
    if (i < t->len && t->s[i] == '.') {
        for (++i; i < t->len && t->s[i] >= '0' && t->s[i] <= '9'; ++i, ++digits) {
            if (kept < 19) {
                mantissa = mantissa * 10u + (uint64_t)(t->s[i] - '0');
                kept += mantissa != 0u;
                exponent--;
            }
        }
    }
    if (digits == 0) {
        return false;
    }
    if (i < t->len && (t->s[i] == 'e' || t->s[i] == 'E')) {
        ++i;
        bool exp_negative = false;
        if (i < t->len && (t->s[i] == '+' || t->s[i] == '-')) {
            exp_negative = t->s[i] == '-';
            i++;
        }
        int e = 0;
        int exp_digits = 0;
        for (; i < t->len && t->s[i] >= '0' && t->s[i] <= '9'; ++i, ++exp_digits) {
            if (e < 1000) {
                e = e * 10 + (t->s[i] - '0');
            }
        }
        if (exp_digits == 0) {
            return false;
        }
        exponent += exp_negative ? -e : e;
    }
    if (i != t->len) {
        return false;
    }
    double v = (double)mantissa;
    if (mantissa != 0u) {
        /* Past these the value is 0 or infinite in float either way. */
        if (exponent > 60) {
            exponent = 60;
        } else if (exponent < -80) {
            exponent = -80;
        }
        for (; exponent > 0; --exponent) {
            v *= 10.0;
        }
        for (; exponent < 0; ++exponent) {
            v /= 10.0;
        }
    }
    *out = negative ? -v : v;
    return true;
}

static bool parse_number(const token *t, double *out)
{
    return parse_float_bits(t, out) || parse_decimal(t, out);
}

static bool finite_in(double v, double lo, double hi)
{
    return v >= lo && v <= hi;
}

/* Numbers of tokens [first, n) into v; CMD_ENUMBER on the first bad one. */
static int numbers(const token *tok, size_t first, size_t n, double *v)
{
    for (size_t i = first; i < n; ++i) {
        if (!parse_number(&tok[i], &v[i - first])) {
            return CMD_ENUMBER;
        }
    }
    return CMD_OK;
}

/* Longest open-loop profile: 10 minutes. */
#define MAX_DURATION_S 600.0
#define MIN_HOLD_BANDWIDTH 1.0
#define MAX_HOLD_BANDWIDTH 200.0
#define DEFAULT_HOLD_BANDWIDTH 20.0f

static int parse_mode(const token *tok, size_t n, const command_limits *lim, servo_command *sc)
{
    *sc = (servo_command){.mode = SERVO_OFF};
    if (n < 2u) {
        return CMD_EARGS;
    }
    const token *m = &tok[1];
    double v[5];
    const double amp = (double)lim->torque_limit_Nm;
    if (token_is(m, "off")) {
        if (n != 2u) {
            return CMD_EARGS;
        }
        sc->mode = SERVO_OFF;
        return CMD_OK;
    }
    if (token_is(m, "step")) {
        if (n != 4u) {
            return CMD_EARGS;
        }
        int err = numbers(tok, 2u, n, v);
        if (err != CMD_OK) {
            return err;
        }
        if (!finite_in(v[0], -amp, amp) || !finite_in(v[1], 0.0, MAX_DURATION_S)) {
            return CMD_ERANGE;
        }
        sc->mode = SERVO_STEP;
        sc->amplitude_Nm = (float)v[0];
        sc->duration_s = (float)v[1];
        return CMD_OK;
    }
    if (token_is(m, "chirp")) {
        if (n != 6u) {
            return CMD_EARGS;
        }
        int err = numbers(tok, 2u, n, v);
        if (err != CMD_OK) {
            return err;
        }
        /* Below Nyquist with four samples per period. */
        const double f_max = (double)lim->control_hz / 4.0;
        if (!finite_in(v[0], -amp, amp) || !finite_in(v[1], 0.0, f_max) ||
            !finite_in(v[2], 0.0, f_max) || !finite_in(v[3], 1e-3, MAX_DURATION_S)) {
            return CMD_ERANGE;
        }
        sc->mode = SERVO_CHIRP;
        sc->amplitude_Nm = (float)v[0];
        sc->f0_hz = (float)v[1];
        sc->f1_hz = (float)v[2];
        sc->duration_s = (float)v[3];
        return CMD_OK;
    }
    if (token_is(m, "prbs")) {
        if (n != 5u) {
            return CMD_EARGS;
        }
        int err = numbers(tok, 2u, n, v);
        if (err != CMD_OK) {
            return err;
        }
        const double bit_ticks = v[1] * (double)lim->control_hz;
        if (!finite_in(v[0], -amp, amp) || !finite_in(bit_ticks, 0.5, 65535.0) ||
            !finite_in(v[2], 0.0, MAX_DURATION_S)) {
            return CMD_ERANGE;
        }
        sc->mode = SERVO_PRBS;
        sc->amplitude_Nm = (float)v[0];
        sc->bit_ticks = (uint32_t)(bit_ticks + 0.5);
        sc->duration_s = (float)v[2];
        return CMD_OK;
    }
    if (token_is(m, "hold")) {
        if (n != 3u && n != 4u) {
            return CMD_EARGS;
        }
        int err = numbers(tok, 2u, n, v);
        if (err != CMD_OK) {
            return err;
        }
        /* Beyond the angle limit the hold would drive into it and latch a fault. */
        if (!finite_in(v[0], (double)lim->phi_min_rad, (double)lim->phi_max_rad) ||
            (n == 4u && !finite_in(v[1], MIN_HOLD_BANDWIDTH, MAX_HOLD_BANDWIDTH))) {
            return CMD_ERANGE;
        }
        sc->mode = SERVO_HOLD;
        sc->setpoint_rad = (float)v[0];
        sc->bandwidth_radps = n == 4u ? (float)v[1] : DEFAULT_HOLD_BANDWIDTH;
        return CMD_OK;
    }
    return CMD_EUNKNOWN;
}

static int copy_name(const token *t, command *out)
{
    if (t->len > CMD_NAME_MAX) {
        return CMD_ERANGE;
    }
    memcpy(out->name, t->s, t->len);
    out->name[t->len] = '\0';
    out->name_len = t->len;
    return CMD_OK;
}

/* Commands that take no argument. */
static const struct {
    const char *word;
    command_kind kind;
} bare[] = {
    {"start", CMD_START},   {"stop", CMD_STOP},     {"release", CMD_RELEASE},
    {"reset", CMD_RESET},   {"commit", CMD_COMMIT}, {"status", CMD_STATUS},
    {"counters", CMD_COUNTERS}, {"save", CMD_SAVE},
};

int command_parse(const char *line, size_t len, const command_limits *lim, command *out)
{
    *out = (command){.kind = CMD_MODE};
    if (len > CMD_LINE_MAX) {
        return CMD_ETOOLONG;
    }
    token tok[MAX_TOKENS];
    size_t n = 0u;
    for (size_t i = 0u; i < len;) {
        if (line[i] == ' ') {
            ++i;
            continue;
        }
        if ((unsigned char)line[i] < 0x21u || (unsigned char)line[i] > 0x7Eu) {
            return CMD_EBADCHAR;
        }
        if (n == MAX_TOKENS) {
            return CMD_EARGS;
        }
        tok[n].s = line + i;
        while (i < len && line[i] != ' ') {
            if ((unsigned char)line[i] < 0x21u || (unsigned char)line[i] > 0x7Eu) {
                return CMD_EBADCHAR;
            }
            ++i;
        }
        tok[n].len = (size_t)(line + i - tok[n].s);
        ++n;
    }
    if (n == 0u) {
        return CMD_EEMPTY;
    }
    const token *word = &tok[0];
    for (size_t b = 0u; b < sizeof bare / sizeof bare[0]; ++b) {
        if (token_is(word, bare[b].word)) {
            out->kind = bare[b].kind;
            return n == 1u ? CMD_OK : CMD_EARGS;
        }
    }
    if (token_is(word, "mode")) {
        out->kind = CMD_MODE;
        return parse_mode(tok, n, lim, &out->servo);
    }
    if (token_is(word, "preset")) {
        out->kind = CMD_PRESET;
        return n == 2u ? copy_name(&tok[1], out) : CMD_EARGS;
    }
    if (token_is(word, "param")) {
        out->kind = CMD_PARAM;
        if (n != 3u) {
            return CMD_EARGS;
        }
        const int err = copy_name(&tok[1], out);
        if (err != CMD_OK) {
            return CMD_EKEY;
        }
        return parse_number(&tok[2], &out->value) ? CMD_OK : CMD_ENUMBER;
    }
    if (token_is(word, "lookahead")) {
        out->kind = CMD_LOOKAHEAD;
        if (n != 2u && n != 3u) {
            return CMD_EARGS;
        }
        double v[2] = {0.0, 1.0};
        const int err = numbers(tok, 1u, n, v);
        if (err != CMD_OK) {
            return err;
        }
        if (!finite_in(v[0], 0.0, 1.0) || !finite_in(v[1], 1.0, 255.0) ||
            (double)(uint32_t)v[1] != v[1]) {
            return CMD_ERANGE;
        }
        out->value = v[0];
        out->count = n == 3u ? (uint32_t)v[1] : 0u;
        return CMD_OK;
    }
    if (token_is(word, "decimate")) {
        out->kind = CMD_DECIMATE;
        if (n != 2u) {
            return CMD_EARGS;
        }
        double v;
        if (!parse_number(&tok[1], &v)) {
            return CMD_ENUMBER;
        }
        if (!finite_in(v, 1.0, 1000.0) || (double)(uint32_t)v != v) {
            return CMD_ERANGE;
        }
        out->count = (uint32_t)v;
        return CMD_OK;
    }
    return CMD_EUNKNOWN;
}

const char *command_error_name(int code)
{
    static const char *const names[] = {
        "ok",       "unknown", "args",  "number", "range", "too-long",
        "bad-char", "busy",    "params", "key",   "fault", "empty",
        "flash",   "lost",
    };
    const int index = -code;
    if (index < 0 || (size_t)index >= sizeof names / sizeof names[0]) {
        return "?";
    }
    return names[index];
}

void line_buffer_init(line_buffer *lb)
{
    line_buffer_clear(lb);
}

void line_buffer_clear(line_buffer *lb)
{
    lb->len = 0u;
    lb->overflow = false;
    lb->bad_char = false;
    lb->lost = 0u;
}

bool line_buffer_push(line_buffer *lb, uint8_t byte, int *status)
{
    if (byte == '\n') {
        *status = lb->lost != 0u  ? CMD_ELOST
                  : lb->overflow ? CMD_ETOOLONG
                  : lb->bad_char ? CMD_EBADCHAR
                                 : CMD_OK;
        return true;
    }
    if (byte == '\r') {
        return false;
    }
    if (byte < 0x20u || byte > 0x7Eu) {
        lb->bad_char = true;
        return false;
    }
    if (lb->len == sizeof lb->buf) {
        lb->overflow = true;
        return false;
    }
    lb->buf[lb->len++] = (char)byte;
    return false;
}
