/*
 * Rig log reader and writer (docs/model.md, "Rig log format").
 *
 * The reader takes one line at a time (from memory or from a file read in
 * chunks), so memory is the three sample arrays and one line, whatever the
 * input. Limits, each rejected with a clear message rather than exhausting
 * memory: RIGLOG_MAX_LINE bytes per line, RIGLOG_MAX_COLUMNS columns,
 * RIGLOG_MAX_SAMPLES rows (about 5.5 h at 1 kHz; 480 MB of arrays).
 *
 * Accepted: a first line "# rollrig-log 1" (a UTF-8 byte-order mark before
 * it is skipped); then '#' lines, "key=value" metadata or free comments, and
 * blank lines; one header row; one row per sample; blank lines at the end.
 * Lines end in \n or \r\n; the last may lack its newline. Fields may carry
 * blanks around them. Unknown columns are counted (rows must not be ragged)
 * but their text is not interpreted; unknown metadata keys are ignored.
 *
 * Time column tolerance: every step t_i - t_{i-1} must be within 1 % of
 * 1 / sample_hz when the metadata gives it, else of the median step; then
 * every t_i must be within 1 % of a step of t_0 + i dt, with dt =
 * 1 / sample_hz or (t_last - t_0) / (n - 1). Timestamps printed with
 * 6 decimals are off by at most 5e-7 s, 1 % of a 50 us step, so any rate up
 * to 20 kHz written that way passes, as does a 1 kHz log with 3 decimals;
 * a dropped or repeated sample (a 100 % step error) or a clock that drifts
 * by a hundredth of a step does not.
 */
#define _POSIX_C_SOURCE 200809L
#include "riglog.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "numtext.h"
#include "textlines.h"

#define RIGLOG_MAX_LINE 65536u
#define RIGLOG_MAX_COLUMNS 256u
#define RIGLOG_MAX_SAMPLES 20000000u
#define RIGLOG_TIME_TOL 0.01

static const double two_pi = 6.283185307179586476925;

enum phase { EXPECT_MAGIC, PREAMBLE, DATA };

typedef struct {
    const char *name;
    char *err;
    size_t line;
    enum phase phase;

    double sample_hz;   /* NAN: not given */
    long encoder_cpr;   /* 0: not given */
    double sigma0_rad;
    double u_inf_mps;

    size_t header_line;
    size_t n_columns;
    long col_t, col_phi, col_enc, col_u; /* -1: absent */
    size_t trailing_blank; /* first blank line after the data, 0: none */

    size_t n, cap;
    double *t, *angle, *u;
} parser;

/* "name:line: reason", or "name: reason" for line 0 (text_diag: a long
 * name is shortened, never the line or the reason). */
static int fail(parser *p, size_t line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    text_vdiag(p->err, RIGLOG_ERR_LEN, p->name, line, fmt, ap);
    va_end(ap);
    return -1;
}

static int check_magic(parser *p, const char *s, size_t len)
{
    if (len >= 3 && memcmp(s, "\xEF\xBB\xBF", 3) == 0) {
        s += 3;
        len -= 3;
    }
    text_trim(&s, &len);
    static const char prefix[] = "# rollrig-log ";
    const size_t plen = sizeof prefix - 1;
    char q[TEXT_EXCERPT_LEN];
    if (len < plen || memcmp(s, prefix, plen) != 0) {
        return fail(p, p->line, "not a rig log: the first line must be '# rollrig-log 1', not '%s'",
                    text_excerpt(s, len, q));
    }
    if (!text_equals(s + plen, len - plen, "1")) {
        return fail(p, p->line, "rollrig-log version '%s' is not supported (this reader knows 1)",
                    text_excerpt(s + plen, len - plen, q));
    }
    p->phase = PREAMBLE;
    return 0;
}

static int metadata_number(parser *p, const char *key, const char *v, size_t vlen, double *out)
{
    const int e = parse_number(v, vlen, out);
    if (e != NUMPARSE_OK) {
        char q[TEXT_EXCERPT_LEN];
        return fail(p, p->line, "metadata %s: '%s' is %s", key, text_excerpt(v, vlen, q),
                    numparse_reason(e));
    }
    return 0;
}

static int metadata(parser *p, const char *s, size_t len)
{
    const char *eq = memchr(s, '=', len);
    if (eq == NULL) {
        return 0; /* a free comment */
    }
    const char *key = s;
    size_t klen = (size_t)(eq - s);
    const char *v = eq + 1;
    size_t vlen = len - klen - 1;
    text_trim(&key, &klen);
    text_trim(&v, &vlen);
    double x;
    if (text_equals(key, klen, "sample_hz")) {
        if (!isnan(p->sample_hz)) {
            return fail(p, p->line, "metadata sample_hz given twice");
        }
        if (metadata_number(p, "sample_hz", v, vlen, &x) != 0) {
            return -1;
        }
        if (!(x > 0.0)) {
            return fail(p, p->line, "metadata sample_hz must be positive");
        }
        p->sample_hz = x;
    } else if (text_equals(key, klen, "encoder_cpr")) {
        if (p->encoder_cpr != 0) {
            return fail(p, p->line, "metadata encoder_cpr given twice");
        }
        if (metadata_number(p, "encoder_cpr", v, vlen, &x) != 0) {
            return -1;
        }
        if (!(x >= 1.0 && x <= 2147483647.0 && x == floor(x))) {
            return fail(p, p->line, "metadata encoder_cpr must be a whole number from 1 to 2^31-1");
        }
        p->encoder_cpr = (long)x;
    } else if (text_equals(key, klen, "sigma0_rad") || text_equals(key, klen, "u_inf_mps")) {
        const int sigma = key[0] == 's';
        double *dst = sigma ? &p->sigma0_rad : &p->u_inf_mps;
        if (!isnan(*dst)) {
            return fail(p, p->line, "metadata %s given twice", sigma ? "sigma0_rad" : "u_inf_mps");
        }
        if (metadata_number(p, sigma ? "sigma0_rad" : "u_inf_mps", v, vlen, dst) != 0) {
            return -1;
        }
    }
    return 0;
}

static int header(parser *p, const char *s, size_t len)
{
    const char *names[RIGLOG_MAX_COLUMNS];
    size_t lens[RIGLOG_MAX_COLUMNS];
    size_t n = 0;
    size_t start = 0;
    char q[TEXT_EXCERPT_LEN];
    for (size_t i = 0; i <= len; ++i) {
        if (i < len && s[i] != ',') {
            continue;
        }
        if (n == RIGLOG_MAX_COLUMNS) {
            return fail(p, p->line, "more than %u columns", RIGLOG_MAX_COLUMNS);
        }
        const char *name = s + start;
        size_t nlen = i - start;
        text_trim(&name, &nlen);
        if (nlen == 0) {
            return fail(p, p->line, "column %zu of the header has no name", n + 1);
        }
        for (size_t j = 0; j < n; ++j) {
            if (lens[j] == nlen && memcmp(names[j], name, nlen) == 0) {
                return fail(p, p->line, "column '%s' appears twice", text_excerpt(name, nlen, q));
            }
        }
        names[n] = name;
        lens[n] = nlen;
        if (text_equals(name, nlen, "t_s")) {
            p->col_t = (long)n;
        } else if (text_equals(name, nlen, "phi_rad")) {
            p->col_phi = (long)n;
        } else if (text_equals(name, nlen, "enc_counts")) {
            p->col_enc = (long)n;
        } else if (text_equals(name, nlen, "u_Nm")) {
            p->col_u = (long)n;
        }
        ++n;
        start = i + 1;
    }
    p->n_columns = n;
    p->header_line = p->line;
    if (p->col_t < 0) {
        return fail(p, p->line, "the header has no t_s column");
    }
    if (p->col_phi < 0 && p->col_enc < 0) {
        return fail(p, p->line, "the header has no roll angle column (phi_rad or enc_counts)");
    }
    if (p->col_phi >= 0 && p->col_enc >= 0) {
        return fail(p, p->line, "the header has both phi_rad and enc_counts; give one angle");
    }
    if (p->col_enc >= 0 && p->encoder_cpr == 0) {
        return fail(p, p->line, "enc_counts needs '# encoder_cpr=N' metadata before the header");
    }
    p->phase = DATA;
    return 0;
}

static int grow(parser *p)
{
    if (p->n < p->cap) {
        return 0;
    }
    if (p->n >= RIGLOG_MAX_SAMPLES) {
        return fail(p, p->line, "more than %u samples: too large for this reader",
                    RIGLOG_MAX_SAMPLES);
    }
    size_t cap = p->cap == 0 ? 4096 : p->cap * 2;
    if (cap > RIGLOG_MAX_SAMPLES) {
        cap = RIGLOG_MAX_SAMPLES;
    }
    double **arrays[] = {&p->t, &p->angle, &p->u};
    for (size_t i = 0; i < 3; ++i) {
        double *a = realloc(*arrays[i], cap * sizeof(double));
        if (a == NULL) {
            return fail(p, p->line, "out of memory at %zu samples", p->n);
        }
        *arrays[i] = a;
    }
    p->cap = cap;
    return 0;
}

static int field_number(parser *p, const char *column, const char *s, size_t len, double *out)
{
    if (len == 0) {
        return fail(p, p->line, "%s is empty", column);
    }
    const int e = parse_number(s, len, out);
    if (e != NUMPARSE_OK) {
        char q[TEXT_EXCERPT_LEN];
        return fail(p, p->line, "%s: '%s' is %s", column, text_excerpt(s, len, q), numparse_reason(e));
    }
    return 0;
}

static int row(parser *p, const char *s, size_t len)
{
    if (s[0] == '#') {
        return fail(p, p->line, "comment line after the header");
    }
    if (grow(p) != 0) {
        return -1;
    }
    double u = 0.0;
    size_t column = 0;
    size_t start = 0;
    for (size_t i = 0; i <= len; ++i) {
        if (i < len && s[i] != ',') {
            continue;
        }
        if (column < p->n_columns) {
            const char *f = s + start;
            size_t flen = i - start;
            text_trim(&f, &flen);
            const long c = (long)column;
            if (c == p->col_t && field_number(p, "t_s", f, flen, &p->t[p->n]) != 0) {
                return -1;
            }
            if (c == p->col_phi && field_number(p, "phi_rad", f, flen, &p->angle[p->n]) != 0) {
                return -1;
            }
            if (c == p->col_enc) {
                double counts;
                if (field_number(p, "enc_counts", f, flen, &counts) != 0) {
                    return -1;
                }
                if (counts != floor(counts) || fabs(counts) > 9007199254740992.0) {
                    char q[TEXT_EXCERPT_LEN];
                    return fail(p, p->line, "enc_counts: '%s' is not a whole number",
                                text_excerpt(f, flen, q));
                }
                p->angle[p->n] = counts;
            }
            if (c == p->col_u && field_number(p, "u_Nm", f, flen, &u) != 0) {
                return -1;
            }
        }
        ++column;
        start = i + 1;
    }
    if (column != p->n_columns) {
        return fail(p, p->line, "%zu fields, the header (line %zu) has %zu", column,
                    p->header_line, p->n_columns);
    }
    p->u[p->n] = u;
    p->n++;
    return 0;
}

/* One line, without its "\n" or "\r\n". */
static int feed_line(parser *p, const char *s, size_t len)
{
    p->line++;
    if (len > RIGLOG_MAX_LINE) {
        return fail(p, p->line, "line longer than %u bytes", RIGLOG_MAX_LINE);
    }
    if (memchr(s, '\0', len) != NULL) {
        return fail(p, p->line, "NUL byte: not a text file");
    }
    if (p->phase == EXPECT_MAGIC) {
        return check_magic(p, s, len);
    }
    const char *content = s;
    size_t clen = len;
    text_trim(&content, &clen);
    if (p->phase == PREAMBLE) {
        if (clen == 0) {
            return 0;
        }
        if (content[0] == '#') {
            return metadata(p, content + 1, clen - 1);
        }
        return header(p, content, clen);
    }
    if (clen == 0) {
        if (p->trailing_blank == 0) {
            p->trailing_blank = p->line;
        }
        return 0;
    }
    if (p->trailing_blank != 0) {
        return fail(p, p->trailing_blank, "blank line inside the data");
    }
    return row(p, content, clen);
}

static size_t row_line(const parser *p, size_t i)
{
    return p->header_line + 1 + i;
}

/* k-th smallest of v[0..n-1] (v is reordered): Hoare's selection. */
static double select_kth(double *v, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        const double pivot = v[lo + (hi - lo) / 2];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (v[i] < pivot) {
                ++i;
            }
            while (v[j] > pivot) {
                --j;
            }
            if (i <= j) {
                const double tmp = v[i];
                v[i] = v[j];
                v[j] = tmp;
                ++i;
                if (j == 0) {
                    break;
                }
                --j;
            }
        }
        if (k <= j) {
            hi = j;
        } else if (k >= i) {
            lo = i;
        } else {
            break;
        }
    }
    return v[k];
}

/* Median of the steps t_i - t_{i-1} (n >= 2): a dropped sample or a
 * glitch does not move it, so the row that breaks the rhythm is the one
 * reported. */
static int median_step(parser *p, double *out)
{
    const size_t m = p->n - 1;
    double *steps = malloc(m * sizeof(double));
    if (steps == NULL) {
        return fail(p, 0, "out of memory checking the time column");
    }
    for (size_t i = 0; i < m; ++i) {
        steps[i] = p->t[i + 1] - p->t[i];
    }
    *out = select_kth(steps, m, m / 2);
    free(steps);
    return 0;
}

/*
 * Increasing, then every step within tolerance of the median step (or of
 * 1 / sample_hz), then every sample within tolerance of the grid
 * t_0 + i dt, dt = 1 / sample_hz or the mean step (exact to the rounding of
 * two timestamps, where the median of rounded steps is not).
 */
static int check_time(parser *p, double *dt_out)
{
    const double *t = p->t;
    for (size_t i = 1; i < p->n; ++i) {
        if (!(t[i] > t[i - 1])) {
            return fail(p, row_line(p, i), "t_s = %.9g does not increase (previous row %.9g)", t[i],
                        t[i - 1]);
        }
    }
    const int given = !isnan(p->sample_hz);
    if (!given && p->n < 2) {
        return fail(p, row_line(p, 0), "one sample and no sample_hz metadata: the rate is unknown");
    }
    double step_ref = given ? 1.0 / p->sample_hz : 0.0;
    if (!given && median_step(p, &step_ref) != 0) {
        return -1;
    }
    const char *basis = given ? "1 / sample_hz is" : "the median step is";
    for (size_t i = 1; i < p->n; ++i) {
        const double step = t[i] - t[i - 1];
        if (fabs(step - step_ref) > RIGLOG_TIME_TOL * step_ref) {
            return fail(p, row_line(p, i),
                        "irregular time: step %.9g s from the previous row, %s %.9g s (1%% "
                        "tolerance)",
                        step, basis, step_ref);
        }
    }
    const double dt = given ? step_ref : (t[p->n - 1] - t[0]) / (double)(p->n - 1);
    for (size_t i = 1; i < p->n; ++i) {
        const double expected = t[0] + (double)i * dt;
        if (fabs(t[i] - expected) > RIGLOG_TIME_TOL * dt) {
            return fail(p, row_line(p, i),
                        "irregular time: t_s = %.9g drifted from t0 + i dt = %.9g (dt = %.9g s, "
                        "1%% tolerance)",
                        t[i], expected, dt);
        }
    }
    *dt_out = dt;
    return 0;
}

static void parser_init(parser *p, const char *name, char *err)
{
    memset(p, 0, sizeof *p);
    p->name = name;
    p->err = err;
    p->phase = EXPECT_MAGIC;
    p->sample_hz = NAN;
    p->sigma0_rad = NAN;
    p->u_inf_mps = NAN;
    p->col_t = p->col_phi = p->col_enc = p->col_u = -1;
}

static void parser_free(parser *p)
{
    free(p->t);
    free(p->angle);
    free(p->u);
    p->t = p->angle = p->u = NULL;
}

static void log_clear(riglog *log)
{
    memset(log, 0, sizeof *log);
    log->sigma0_rad = NAN;
    log->u_inf_mps = NAN;
}

static int finish(parser *p, riglog *log)
{
    if (p->phase == EXPECT_MAGIC) {
        return fail(p, 0, "empty file: not a rig log");
    }
    if (p->phase == PREAMBLE) {
        return fail(p, p->line, "end of file before the header row");
    }
    if (p->n == 0) {
        return fail(p, p->header_line, "no samples after the header");
    }
    double dt = 0.0;
    if (check_time(p, &dt) != 0) {
        return -1;
    }
    if (p->col_enc >= 0) {
        const double per_count = two_pi / (double)p->encoder_cpr;
        for (size_t i = 0; i < p->n; ++i) {
            p->angle[i] *= per_count;
        }
    }
    log->n = p->n;
    log->sample_hz = isnan(p->sample_hz) ? 1.0 / dt : p->sample_hz;
    log->encoder_cpr = p->col_enc >= 0 ? p->encoder_cpr : 0;
    log->sigma0_rad = p->sigma0_rad;
    log->u_inf_mps = p->u_inf_mps;
    log->t_s = p->t;
    log->phi_rad = p->angle;
    log->u_Nm = p->u;
    p->t = p->angle = p->u = NULL;
    return 0;
}

int riglog_parse(const char *name, const char *text, size_t len, riglog *log,
                 char err[RIGLOG_ERR_LEN])
{
    parser p;
    parser_init(&p, name, err);
    log_clear(log);
    size_t pos = 0;
    int rc = 0;
    const char *line;
    size_t line_len;
    while (rc == 0 && text_next_line(text, len, &pos, &line, &line_len)) {
        rc = feed_line(&p, line, line_len);
    }
    if (rc == 0) {
        rc = finish(&p, log);
    }
    parser_free(&p);
    return rc;
}

/* A line gathered by the file reader; overlong: it did not fit the buffer. */
static int feed_gathered(parser *p, const char *line, size_t len, int overlong)
{
    if (overlong) {
        p->line++;
        return fail(p, p->line, "line longer than %u bytes", RIGLOG_MAX_LINE);
    }
    if (len > 0 && line[len - 1] == '\r') {
        --len;
    }
    return feed_line(p, line, len);
}

int riglog_read(const char *path, riglog *log, char err[RIGLOG_ERR_LEN])
{
    enum { CHUNK = 65536 };
    parser p;
    parser_init(&p, path, err);
    log_clear(log);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return fail(&p, 0, "cannot open: %s", strerror(errno));
    }
    /* The longest line, its '\r', and one byte more to see it is longer. */
    const size_t line_cap = RIGLOG_MAX_LINE + 2;
    char *line = malloc(line_cap);
    char *chunk = malloc(CHUNK);
    int rc = (line == NULL || chunk == NULL) ? fail(&p, 0, "out of memory") : 0;
    size_t line_len = 0;
    int overlong = 0;
    size_t got;
    while (rc == 0 && (got = fread(chunk, 1, CHUNK, f)) > 0) {
        size_t pos = 0;
        while (rc == 0 && pos < got) {
            const char *nl = memchr(chunk + pos, '\n', got - pos);
            const size_t end = nl != NULL ? (size_t)(nl - chunk) : got;
            const size_t room = line_cap - line_len;
            const size_t take = end - pos < room ? end - pos : room;
            memcpy(line + line_len, chunk + pos, take);
            line_len += take;
            overlong |= take < end - pos;
            if (nl != NULL || overlong) {
                rc = feed_gathered(&p, line, line_len, overlong);
                line_len = 0;
            }
            pos = end + 1;
        }
    }
    if (rc == 0 && ferror(f)) {
        rc = fail(&p, 0, "read error: %s", strerror(errno));
    }
    if (rc == 0 && (line_len > 0 || overlong)) {
        rc = feed_gathered(&p, line, line_len, overlong);
    }
    if (rc == 0) {
        rc = finish(&p, log);
    }
    fclose(f);
    free(line);
    free(chunk);
    parser_free(&p);
    return rc;
}

int riglog_alloc(riglog *log, size_t n)
{
    log_clear(log);
    if (n == 0) {
        return 0;
    }
    log->t_s = calloc(n, sizeof(double));
    log->phi_rad = calloc(n, sizeof(double));
    log->u_Nm = calloc(n, sizeof(double));
    if (log->t_s == NULL || log->phi_rad == NULL || log->u_Nm == NULL) {
        riglog_free(log);
        return -1;
    }
    log->n = n;
    return 0;
}

void riglog_free(riglog *log)
{
    free(log->t_s);
    free(log->phi_rad);
    free(log->u_Nm);
    log_clear(log);
}

/* Decimals that print t_s to 1e-3 of a step, so the written log re-reads
 * well inside the 1 % time tolerance. */
static int time_decimals(double dt)
{
    int d = (int)ceil(-log10(dt)) + 3;
    return d < 3 ? 3 : (d > 15 ? 15 : d);
}

static int write_fail(char *err, const char *path, const char *reason)
{
    text_diag(err, RIGLOG_ERR_LEN, path, 0, "%s", reason);
    return -1;
}

int riglog_write(const char *path, const riglog *log, char err[RIGLOG_ERR_LEN])
{
    if (log->n == 0) {
        return write_fail(err, path, "cannot write a log without samples");
    }
    if (!(log->sample_hz > 0.0) || !isfinite(log->sample_hz)) {
        return write_fail(err, path, "cannot write a log without a positive sample_hz");
    }
    if (log->encoder_cpr < 0) {
        return write_fail(err, path, "encoder_cpr is negative");
    }
    for (size_t i = 0; i < log->n; ++i) {
        if (!isfinite(log->t_s[i]) || !isfinite(log->phi_rad[i]) || !isfinite(log->u_Nm[i])) {
            char reason[96];
            snprintf(reason, sizeof reason, "sample %zu is not finite", i);
            return write_fail(err, path, reason);
        }
    }
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        char reason[160];
        snprintf(reason, sizeof reason, "cannot create: %s", strerror(errno));
        return write_fail(err, path, reason);
    }
    const int decimals = time_decimals(1.0 / log->sample_hz);
    const int counts = log->encoder_cpr > 0;
    char num[NUMTEXT_LEN];
    format_double(log->sample_hz, num);
    fprintf(f, "# rollrig-log 1\n# sample_hz=%s\n", num);
    if (counts) {
        fprintf(f, "# encoder_cpr=%ld\n", log->encoder_cpr);
    }
    if (isfinite(log->sigma0_rad)) {
        format_double(log->sigma0_rad, num);
        fprintf(f, "# sigma0_rad=%s\n", num);
    }
    if (isfinite(log->u_inf_mps)) {
        format_double(log->u_inf_mps, num);
        fprintf(f, "# u_inf_mps=%s\n", num);
    }
    fprintf(f, "t_s,%s,u_Nm\n", counts ? "enc_counts" : "phi_rad");
    const double counts_per_rad = counts ? (double)log->encoder_cpr / two_pi : 0.0;
    for (size_t i = 0; i < log->n; ++i) {
        char angle[NUMTEXT_LEN], torque[NUMTEXT_LEN];
        if (counts) {
            /* + 0.0 turns a rounded -0 into 0 */
            snprintf(angle, sizeof angle, "%.0f", round(log->phi_rad[i] * counts_per_rad) + 0.0);
        } else {
            format_double(log->phi_rad[i], angle);
        }
        format_double(log->u_Nm[i], torque);
        fprintf(f, "%.*f,%s,%s\n", decimals, log->t_s[i], angle, torque);
    }
    if (atomic_commit(&af) != 0) {
        char reason[160];
        snprintf(reason, sizeof reason, "write failed: %s", strerror(errno));
        return write_fail(err, path, reason);
    }
    return 0;
}

int riglog_counts(const char *name, const riglog *log, double counts_per_rad, int32_t *counts,
                  char err[RIGLOG_ERR_LEN])
{
    for (size_t i = 0; i < log->n; ++i) {
        const double c = round(log->phi_rad[i] * counts_per_rad);
        if (!(c >= (double)INT32_MIN && c <= (double)INT32_MAX)) {
            text_diag(err, RIGLOG_ERR_LEN, name, 0,
                      "sample %zu (t = %.9g s): angle %.9g rad is %.17g counts, beyond the "
                      "board's 32-bit encoder position",
                      i + 1u, log->t_s[i], log->phi_rad[i], c);
            return -1;
        }
        counts[i] = (int32_t)c;
    }
    return 0;
}
