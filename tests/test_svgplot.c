/* SVG plots: well-formed markup, finite coordinates inside the canvas,
 * escaped text, nice tick labels (engineering notation for tiny and huge
 * values, inside the canvas, clear of the axis label), broken lines at NaN,
 * bounded size, no empty legend entries. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "harness.h"
#include "svgplot.h"

static char path[64];

static char *slurp(const char *p, size_t *len)
{
    FILE *f = fopen(p, "rb");
    if (f == NULL) {
        return NULL;
    }
    fseek(f, 0, SEEK_END);
    *len = (size_t)ftell(f);
    rewind(f);
    char *s = malloc(*len + 1);
    *len = fread(s, 1, *len, f);
    s[*len] = '\0';
    fclose(f);
    return s;
}

/* Every element closed in order, every '&' an entity; returns 1 if so. */
static int well_formed(const char *s)
{
    const char *stack[64];
    size_t lens[64], depth = 0;
    for (const char *c = s; *c != '\0'; ++c) {
        if (*c == '&') {
            static const char *entities[] = {"&amp;", "&lt;", "&gt;", "&quot;", "&#39;"};
            int ok = 0;
            for (size_t i = 0; i < 5; ++i) {
                ok |= strncmp(c, entities[i], strlen(entities[i])) == 0;
            }
            if (!ok) {
                return 0;
            }
            continue;
        }
        if (*c == '>') {
            return 0; /* outside a tag */
        }
        if (*c != '<') {
            continue;
        }
        const char *end = strchr(c, '>');
        if (end == NULL || memchr(c + 1, '<', (size_t)(end - c - 1)) != NULL) {
            return 0;
        }
        if (c[1] == '?') {
            c = end;
            continue;
        }
        const int closing = c[1] == '/';
        const char *name = c + 1 + closing;
        const size_t n = strcspn(name, " />");
        if (closing) {
            if (depth == 0 || lens[depth - 1] != n || strncmp(stack[depth - 1], name, n) != 0) {
                return 0;
            }
            --depth;
        } else if (end[-1] != '/') {
            if (depth == 64) {
                return 0;
            }
            stack[depth] = name;
            lens[depth++] = n;
        }
        c = end;
    }
    return depth == 0;
}

/* Every coordinate attribute finite and inside the canvas. */
static int coordinates_inside(const char *s, double width, double height, size_t *count)
{
    static const char *attrs[] = {" x=\"", " y=\"", " x1=\"", " x2=\"", " y1=\"", " y2=\"",
                                  " cx=\"", " cy=\""};
    *count = 0;
    for (size_t a = 0; a < sizeof attrs / sizeof attrs[0]; ++a) {
        const double limit = attrs[a][1] == 'x' || attrs[a][2] == 'x' ? width : height;
        for (const char *p = strstr(s, attrs[a]); p != NULL; p = strstr(p + 1, attrs[a])) {
            char *end;
            const double v = strtod(p + strlen(attrs[a]), &end);
            if (*end != '"' || !isfinite(v) || v < 0.0 || v > limit) {
                return 0;
            }
            ++*count;
        }
    }
    for (const char *p = strstr(s, "points=\""); p != NULL; p = strstr(p + 1, "points=\"")) {
        const char *c = p + 8;
        while (*c != '"') {
            char *end;
            const double x = strtod(c, &end);
            if (*end != ',' || !isfinite(x) || x < 0.0 || x > width) {
                return 0;
            }
            const double y = strtod(end + 1, &end);
            if (*end != ' ' || !isfinite(y) || y < 0.0 || y > height) {
                return 0;
            }
            c = end + 1;
            ++*count;
        }
    }
    return 1;
}

static size_t occurrences(const char *s, const char *needle)
{
    size_t n = 0;
    for (const char *p = strstr(s, needle); p != NULL; p = strstr(p + 1, needle)) {
        ++n;
    }
    return n;
}

static void canvas_size(const char *s, double *w, double *h)
{
    const char *p = strstr(s, "<svg ");
    *w = strtod(strstr(p, "width=\"") + 7, NULL);
    *h = strtod(strstr(p, "height=\"") + 8, NULL);
}

static void test_two_panel_figure(void)
{
    enum { N = 3001 };
    static double t[N], phi[N], xr[N], xl[N];
    for (int i = 0; i < N; ++i) {
        t[i] = 0.001 * i;
        phi[i] = -1.12 * exp(-t[i]) * cos(15.0 * t[i]);
        phi[i] = phi[i] > 0.73 ? 0.73 : phi[i];
        xr[i] = 0.64 + 0.5 * sin(15.0 * t[i]);
        xl[i] = 0.64 - 0.5 * sin(15.0 * t[i]);
    }
    phi[1500] = NAN;
    const svg_series top[] = {{t, phi, N, "phi <model> & \"data\"", NULL, 0}};
    const svg_series bottom[] = {{t, xr, N, "X_vbr", NULL, 0}, {t, xl, N, "X_vbl", "#000", 1}};
    const svg_panel panels[] = {{"roll angle (rad)", top, 1, 0}, {"X_vb (-)", bottom, 2, 0}};
    const svg_figure fig = {"IC 1: a<b", "time (s)", panels, 2};
    CHECK_EQ_INT(svg_write(path, &fig), 0);
    size_t len;
    char *s = slurp(path, &len);
    if (!CHECK(s != NULL)) {
        return;
    }
    CHECK(strncmp(s, "<?xml", 5) == 0);
    CHECK(strcmp(s + len - 7, "</svg>\n") == 0);
    CHECK(well_formed(s));
    double w, h;
    canvas_size(s, &w, &h);
    size_t coords = 0;
    CHECK(coordinates_inside(s, w, h, &coords));
    CHECK(coords > 3 * N);
    CHECK(strstr(s, "nan") == NULL && strstr(s, "inf") == NULL);
    CHECK(strstr(s, ">IC 1: a&lt;b</text>") != NULL);
    CHECK(strstr(s, ">phi &lt;model&gt; &amp; &quot;data&quot;</text>") != NULL);
    CHECK(strstr(s, ">time (s)</text>") != NULL && strstr(s, ">roll angle (rad)</text>") != NULL);
    /* the NaN splits phi in two lines; each X_vb is one */
    CHECK_EQ_INT(occurrences(s, "<polyline"), 4);
    CHECK_EQ_INT(occurrences(s, "stroke-dasharray"), 2); /* the line and its legend sample */
    /* x: 0 .. 3 s in steps of 0.5, labelled once, under the bottom panel */
    CHECK_EQ_INT(occurrences(s, ">0.5</text>"), 1);
    CHECK_EQ_INT(occurrences(s, ">3.0</text>"), 1);
    CHECK(strstr(s, ">3.5</text>") == NULL);
    /* phi: -1.12 .. 0.73 widens to -1.2 .. 0.8 in steps of 0.2, zero unsigned */
    CHECK(strstr(s, ">-1.2</text>") != NULL && strstr(s, ">0.8</text>") != NULL);
    CHECK(strstr(s, ">0.0</text>") != NULL && strstr(s, ">-0.0</text>") == NULL);
    CHECK(strstr(s, ">-1.4</text>") == NULL);
    free(s);
}

/* A million samples are thinned to the extremes of each pixel column: the
 * file stays small and the drawn extremes are the data's. */
/* y of the first panel frame: the rect drawn with fill="none". */
static double frame_top(const char *s)
{
    for (const char *r = strstr(s, "<rect "); r != NULL; r = strstr(r + 1, "<rect ")) {
        const char *end = strchr(r, '>');
        const char *fill = strstr(r, "fill=\"none\"");
        if (fill != NULL && fill < end) {
            return strtod(strstr(r, " y=\"") + 4, NULL);
        }
    }
    return -1.0;
}

static void test_thinning_keeps_extremes(void)
{
    enum { N = 1000000 };
    double *t = malloc(N * sizeof(double)), *y = malloc(N * sizeof(double));
    for (int i = 0; i < N; ++i) {
        t[i] = (double)i / N;
        y[i] = sin(2000.0 * t[i]) * (1.0 + t[i]);
    }
    y[N / 3] = 5.0; /* one spike must survive */
    const svg_series series[] = {{t, y, N, "fast", NULL, 0}};
    const svg_panel panels[] = {{"y (m)", series, 1, 0}};
    const svg_figure fig = {"thin", "t (s)", panels, 1};
    CHECK_EQ_INT(svg_write(path, &fig), 0);
    size_t len;
    char *s = slurp(path, &len);
    CHECK(len < 200000);
    CHECK(well_formed(s));
    /* y axis 5 units high in steps of 1: the spike at 5.0 is the panel top */
    const char *pts = strstr(s, "points=\"") + 8;
    double top = 1e9;
    for (const char *c = pts; *c != '"';) {
        char *end;
        strtod(c, &end);
        const double py = strtod(end + 1, &end);
        top = py < top ? py : top;
        c = end + 1;
    }
    CHECK_NEAR(top, frame_top(s), 0.01);
    free(s);
    free(t);
    free(y);
}

static void test_points_flat_and_empty(void)
{
    const double x[] = {1.0, 2.0, 3.0}, y[] = {2.0, 2.0, 2.0};
    const svg_series pts[] = {{x, y, 3, "flat", NULL, 0}};
    const svg_series none[] = {{x, y, 0, "empty", NULL, 0}};
    const svg_panel panels[] = {{"power (dB)", pts, 1, 1}, {"nothing (-)", none, 1, 0}};
    const svg_figure fig = {"points", "f (Hz)", panels, 2};
    CHECK_EQ_INT(svg_write(path, &fig), 0);
    size_t len;
    char *s = slurp(path, &len);
    CHECK(well_formed(s));
    double w, h;
    canvas_size(s, &w, &h);
    size_t coords;
    CHECK(coordinates_inside(s, w, h, &coords));
    CHECK_EQ_INT(occurrences(s, "<circle"), 4); /* three points and the legend mark */
    CHECK(strstr(s, "nan") == NULL && strstr(s, "inf") == NULL);
    free(s);
}

static void test_rejects(void)
{
    const svg_figure empty = {"t", "x", NULL, 0};
    errno = 0;
    CHECK_EQ_INT(svg_write(path, &empty), -1);
    CHECK_EQ_INT(errno, EINVAL);
    const double x[] = {0.0, 1.0};
    const svg_series s[] = {{x, x, 2, "a", NULL, 0}};
    const svg_panel panels[] = {{"y", s, 1, 0}};
    const svg_figure fig = {"t", "x", panels, 1};
    CHECK_EQ_INT(svg_write("/nonexistent/dir/x.svg", &fig), -1);
    CHECK_EQ_INT(errno, ENOENT);
}

/* fig written and read back (to be freed), or NULL after a failed check. */
static char *drawn(const svg_figure *fig)
{
    CHECK_EQ_INT(svg_write(path, fig), 0);
    size_t len;
    char *s = slurp(path, &len);
    CHECK(s != NULL);
    return s;
}

/* The y tick labels of the ticks groups, bottom to top: each label's text
 * and its anchor x (they end there: text-anchor="end"). */
static size_t y_tick_labels(const char *s, char labels[][32], double *anchor, size_t max)
{
    size_t n = 0;
    for (const char *g = strstr(s, "<g class=\"ticks\""); g != NULL;
         g = strstr(g + 1, "<g class=\"ticks\"")) {
        const char *end = strstr(g, "</g>");
        for (const char *t = strstr(g, "<text "); t != NULL && t < end && n < max;
             t = strstr(t + 1, "<text ")) {
            const char *close = strchr(t, '>');
            if (strstr(t, "text-anchor=\"end\"") == NULL || strstr(t, "text-anchor=\"end\"") > close) {
                continue;
            }
            anchor[n] = strtod(strstr(t, " x=\"") + 4, NULL);
            const size_t len = strcspn(close + 1, "<");
            snprintf(labels[n], 32, "%.*s", (int)(len < 31 ? len : 31), close + 1);
            ++n;
        }
    }
    return n;
}

/* Engineering notation: "0", or a mantissa of magnitude in [1, 1000)
 * followed by e and an exponent that is a multiple of 3. */
static int engineering(const char *label)
{
    if (strcmp(label, "0") == 0) {
        return 1;
    }
    const char *e = strchr(label, 'e');
    char mantissa[32];
    if (e == NULL || (size_t)(e - label) >= sizeof mantissa) {
        return 0;
    }
    snprintf(mantissa, sizeof mantissa, "%.*s", (int)(e - label), label);
    char *m_end;
    const double m = strtod(mantissa, &m_end);
    if (*m_end != '\0' || !(fabs(m) >= 1.0 && fabs(m) < 1000.0)) {
        return 0;
    }
    char *end;
    const long x = strtol(e + 1, &end, 10);
    return *end == '\0' && x % 3 == 0 && x != 0;
}

/*
 * The mse_vs_T case (values 1.455e-9 .. 1.49e-9, step 5e-12) and a huge
 * one: every y label in engineering notation, reading back as a tick of
 * the axis, distinct, and inside the canvas clear of the rotated y label
 * (which ends at x = 30): 0.6 em (7.8 px at 13 px) a character bounds a
 * sans-serif label's width.
 */
static void check_y_labels(const char *what, const double *y, size_t n, double step,
                           size_t labels_expected)
{
    double x[8];
    for (size_t i = 0; i < n; ++i) {
        x[i] = 0.04 + 0.02 * (double)i;
    }
    const svg_series series[] = {{x, y, n, "equation-error MSE", NULL, 0}};
    const svg_panel panel = {"mean squared C_l error (1)", series, 1, 1};
    const svg_figure fig = {what, "T (s)", &panel, 1};
    char *s = drawn(&fig);
    if (s == NULL) {
        return;
    }
    CHECK(well_formed(s));
    double w, h;
    canvas_size(s, &w, &h);
    size_t coords = 0;
    CHECK(coordinates_inside(s, w, h, &coords));
    char labels[32][32];
    double anchor[32];
    const size_t count = y_tick_labels(s, labels, anchor, 32);
    CHECK_EQ_INT(count, labels_expected);
    int not_engineering = 0, off_tick = 0, not_distinct = 0, overlaps = 0;
    for (size_t i = 0; i < count; ++i) {
        not_engineering += !engineering(labels[i]);
        const double v = strtod(labels[i], NULL);
        off_tick += fabs(v / step - floor(v / step + 0.5)) > 1e-6;
        not_distinct += i > 0 && strcmp(labels[i], labels[i - 1]) == 0;
        overlaps += anchor[i] - 7.8 * (double)strlen(labels[i]) < 30.0 || anchor[i] > w;
    }
    printf("  %s: %s .. %s\n", what, labels[0], labels[count - 1]);
    CHECK_EQ_INT(not_engineering, 0);
    CHECK_EQ_INT(off_tick, 0);
    CHECK_EQ_INT(not_distinct, 0);
    CHECK_EQ_INT(overlaps, 0);
    free(s);
}

static void test_engineering_tick_labels(void)
{
    const double tiny[] = {1.4551e-9, 1.4602e-9, 1.4655e-9, 1.4703e-9, 1.4899e-9};
    check_y_labels("tiny", tiny, 5, 5e-12, 8); /* 1.455e-9 .. 1.490e-9 */
    const double huge[] = {1.02e6, 2.5e6, 4.96e6};
    check_y_labels("huge", huge, 3, 5e5, 9); /* 1.0e6 .. 5.0e6 */
    /* plain values stay plain: -0.003 .. 0.003 in steps of 0.001 */
    const double small[] = {-0.0025, 0.001, 0.0025};
    double x[3] = {0.0, 1.0, 2.0};
    const svg_series series[] = {{x, small, 3, "residual", NULL, 0}};
    const svg_panel panel = {"angle residual (rad)", series, 1, 0};
    const svg_figure fig = {"plain", "time (s)", &panel, 1};
    char *s = drawn(&fig);
    if (s == NULL) {
        return;
    }
    char labels[32][32];
    double anchor[32];
    const size_t count = y_tick_labels(s, labels, anchor, 32);
    CHECK_EQ_INT(count, 7);
    CHECK(strcmp(labels[0], "-0.003") == 0 && strcmp(labels[3], "0.000") == 0 &&
          strcmp(labels[6], "0.003") == 0);
    for (size_t i = 0; i < count; ++i) {
        CHECK(anchor[i] - 7.8 * (double)strlen(labels[i]) >= 30.0);
    }
    free(s);
}

/* A series labelled "" or NULL has no legend entry: two of four here. */
static void test_no_empty_legend_entries(void)
{
    double x[2] = {0.0, 1.0}, a[2] = {0.0, 1.0}, b[2] = {1.0, 0.0};
    const svg_series series[] = {{x, a, 2, "autocorrelation", NULL, 0},
                                 {x, b, 2, "95 % band (white)", "#888888", 1},
                                 {x, a, 2, "", "#888888", 1},
                                 {x, b, 2, NULL, NULL, 0}};
    const svg_panel panel = {"autocorrelation (1)", series, 4, 0};
    const svg_figure fig = {"legend", "lag (s)", &panel, 1};
    char *s = drawn(&fig);
    if (s == NULL) {
        return;
    }
    const char *legend = strstr(s, "<g class=\"legend\"");
    if (CHECK(legend != NULL)) {
        const char *end = strstr(legend, "</g>");
        size_t texts = 0, empty = 0;
        for (const char *t = strstr(legend, "<text "); t != NULL && t < end;
             t = strstr(t + 1, "<text ")) {
            ++texts;
            empty += strncmp(strchr(t, '>'), "></text>", 8) == 0;
        }
        CHECK_EQ_INT(texts, 2);
        CHECK_EQ_INT(empty, 0);
    }
    CHECK_EQ_INT(occurrences(s, "<polyline"), 4);
    free(s);
}

int main(void)
{
    snprintf(path, sizeof path, "/tmp/test_svgplot.%ld.svg", (long)getpid());
    RUN_TEST(test_two_panel_figure);
    RUN_TEST(test_thinning_keeps_extremes);
    RUN_TEST(test_points_flat_and_empty);
    RUN_TEST(test_rejects);
    RUN_TEST(test_engineering_tick_labels);
    RUN_TEST(test_no_empty_legend_entries);
    unlink(path);
    return harness_finish("test_svgplot");
}
