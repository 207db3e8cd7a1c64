/* SVG plots: well-formed markup, finite coordinates inside the canvas,
 * escaped text, nice tick labels, broken lines at NaN, bounded size. */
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

int main(void)
{
    snprintf(path, sizeof path, "/tmp/test_svgplot.%ld.svg", (long)getpid());
    RUN_TEST(test_two_panel_figure);
    RUN_TEST(test_thinning_keeps_extremes);
    RUN_TEST(test_points_flat_and_empty);
    RUN_TEST(test_rejects);
    unlink(path);
    return harness_finish("test_svgplot");
}
