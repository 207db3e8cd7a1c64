/*
 * SVG line plots: stacked panels sharing the x axis. Each panel gets a frame,
 * a grid at "nice" ticks (1, 2 or 5 times a power of ten) with labels, a
 * y label, and a legend beside it; the figure gets a title and the x label under the
 * bottom panel. Tick labels of very small or very large values are in
 * engineering notation (1.455e-9), and the left margin widens to the widest
 * y label. Non-finite samples break a line rather than reaching the
 * file; long series are thinned to the minimum and maximum of each pixel
 * column, which draws the same picture with a bounded file size.
 */
#include "svgplot.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "atomic_file.h"

#define MARGIN_LEFT 90.0 /* at least: the y label and tick labels of 6 characters */
#define YLABEL_SPACE 40.0 /* left of the tick labels: the rotated y label */
#define TICK_GAP 8.0
/* Width of a character of the 13 px tick labels, generous for sans-serif
 * digits (about 7.2 px), so that an estimate is an upper bound. */
#define TICK_CHAR_WIDTH 7.8
/* Plain decimals up to this many; beyond, or from ENGINEERING_FROM up,
 * engineering notation. */
#define MAX_PLAIN_DECIMALS 4
#define ENGINEERING_FROM 1e5
#define MARGIN_RIGHT 20.0
#define LEGEND_GAP 14.0
#define MARGIN_TOP 56.0
#define MARGIN_BOTTOM 60.0
#define PANEL_HEIGHT 250.0
#define PANEL_GAP 28.0
#define PLOT_WIDTH 840.0
#define TARGET_TICKS 6.0
/* Bounds that keep a figure readable (and its colour table on the stack). */
#define MAX_PANELS 64u
#define MAX_SERIES 64u

static const char *const palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                      "#9467bd", "#8c564b", "#e377c2", "#17becf"};
#define PALETTE_SIZE (sizeof palette / sizeof palette[0])

typedef struct {
    double lo, hi, step; /* axis range, a whole number of steps */
    int exponent;        /* of the labels' engineering notation; 0: plain */
    int decimals;        /* of the labels (of the mantissa in engineering notation) */
} axis;

static void put_escaped(FILE *f, const char *s)
{
    for (; s != NULL && *s != '\0'; ++s) {
        switch (*s) {
        case '&':
            fputs("&amp;", f);
            break;
        case '<':
            fputs("&lt;", f);
            break;
        case '>':
            fputs("&gt;", f);
            break;
        case '"':
            fputs("&quot;", f);
            break;
        case '\'':
            fputs("&#39;", f);
            break;
        default:
            fputc(*s, f);
        }
    }
}

/* 1, 2 or 5 times a power of ten, near span / TARGET_TICKS. */
static double nice_step(double span)
{
    const double raw = span / TARGET_TICKS;
    const double magnitude = pow(10.0, floor(log10(raw)));
    const double r = raw / magnitude;
    const double m = r < 1.5 ? 1.0 : (r < 3.5 ? 2.0 : (r < 7.5 ? 5.0 : 10.0));
    return m * magnitude;
}

/* The range [lo, hi] widened to whole ticks; a flat or empty range gets a
 * span of its own. */
static axis make_axis(double lo, double hi)
{
    if (!(lo <= hi)) {
        lo = 0.0;
        hi = 1.0;
    }
    if (hi - lo < 1e-12 * fmax(1.0, fmax(fabs(lo), fabs(hi)))) {
        const double pad = lo == 0.0 ? 1.0 : 0.1 * fabs(lo);
        lo -= pad;
        hi += pad;
    }
    axis a;
    a.step = nice_step(hi - lo);
    a.lo = floor(lo / a.step + 1e-9) * a.step;
    a.hi = ceil(hi / a.step - 1e-9) * a.step;
    /* as many decimals as the step needs; engineering notation when that
     * is too many, or the values too large, for a label that fits */
    const double largest = fmax(fabs(a.lo), fabs(a.hi));
    const int plain = (int)ceil(-log10(a.step) - 1e-9);
    a.exponent = 0;
    if (plain > MAX_PLAIN_DECIMALS || largest >= ENGINEERING_FROM) {
        a.exponent = 3 * (int)floor(log10(largest) / 3.0);
    }
    const int decimals = (int)ceil(-log10(a.step / pow(10.0, a.exponent)) - 1e-9);
    a.decimals = decimals < 0 ? 0 : decimals;
    return a;
}

static void data_range(const svg_series *s, int want_x, double *lo, double *hi)
{
    for (size_t i = 0; i < s->n; ++i) {
        const double x = s->x[i], y = s->y[i];
        if (!isfinite(x) || !isfinite(y)) {
            continue;
        }
        const double v = want_x ? x : y;
        *lo = fmin(*lo, v);
        *hi = fmax(*hi, v);
    }
}

/* A tick value as its axis writes it (plain, or mantissa "e" exponent
 * with the exponent a multiple of 3), zero as "0" unsigned. */
static void tick_label(double v, const axis *a, char out[32])
{
    if (fabs(v) < 0.5 * a->step) {
        v = 0.0;
    }
    if (a->exponent == 0) {
        snprintf(out, 32, "%.*f", a->decimals, v);
    } else if (v == 0.0) {
        snprintf(out, 32, "0");
    } else {
        snprintf(out, 32, "%.*fe%d", a->decimals, v / pow(10.0, a->exponent), a->exponent);
    }
}

/* The longest tick label of an axis, characters. */
static size_t widest_label(const axis *a)
{
    char label[32];
    tick_label(a->lo, a, label);
    const size_t lo = strlen(label);
    tick_label(a->hi, a, label);
    const size_t hi = strlen(label);
    return lo > hi ? lo : hi;
}

typedef struct {
    axis x, y;
    double top;  /* pixel row of the panel's top edge */
    double left; /* pixel column of its left edge (the figure's margin) */
} frame;

static double px(const frame *fr, double x)
{
    return fr->left + (x - fr->x.lo) / (fr->x.hi - fr->x.lo) * PLOT_WIDTH;
}

static double py(const frame *fr, double y)
{
    return fr->top + (fr->y.hi - y) / (fr->y.hi - fr->y.lo) * PANEL_HEIGHT;
}

static size_t tick_count(const axis *a)
{
    return (size_t)floor((a->hi - a->lo) / a->step + 0.5) + 1u;
}

static void draw_grid(FILE *f, const frame *fr, int x_labels, const char *ylabel)
{
    const double bottom = fr->top + PANEL_HEIGHT;
    char label[32];
    fprintf(f, "<g class=\"grid\" stroke=\"#dddddd\" stroke-width=\"1\">\n");
    for (size_t i = 0; i < tick_count(&fr->x); ++i) {
        const double x = px(fr, fr->x.lo + (double)i * fr->x.step);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", x, fr->top, x,
                bottom);
    }
    for (size_t i = 0; i < tick_count(&fr->y); ++i) {
        const double y = py(fr, fr->y.lo + (double)i * fr->y.step);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", fr->left, y,
                fr->left + PLOT_WIDTH, y);
    }
    fprintf(f, "</g>\n<g class=\"ticks\" font-size=\"13\" fill=\"#222222\">\n");
    for (size_t i = 0; i < tick_count(&fr->y); ++i) {
        const double v = fr->y.lo + (double)i * fr->y.step;
        tick_label(v, &fr->y, label);
        fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\">%s</text>\n",
                fr->left - TICK_GAP, py(fr, v) + 4.5, label);
    }
    if (x_labels) {
        for (size_t i = 0; i < tick_count(&fr->x); ++i) {
            const double v = fr->x.lo + (double)i * fr->x.step;
            tick_label(v, &fr->x, label);
            fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">%s</text>\n",
                    px(fr, v), bottom + 20.0, label);
        }
    }
    fprintf(f, "</g>\n");
    fprintf(f,
            "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\" "
            "stroke=\"#444444\" stroke-width=\"1\"/>\n",
            fr->left, fr->top, PLOT_WIDTH, PANEL_HEIGHT);
    const double mid = fr->top + 0.5 * PANEL_HEIGHT;
    fprintf(f,
            "<text x=\"22\" y=\"%.2f\" font-size=\"14\" text-anchor=\"middle\" "
            "transform=\"rotate(-90 22 %.2f)\">",
            mid, mid);
    put_escaped(f, ylabel);
    fprintf(f, "</text>\n");
}

static void style(FILE *f, const char *color, int dashed)
{
    fputs("stroke=\"", f);
    put_escaped(f, color);
    fprintf(f, "\" stroke-width=\"1.6\" fill=\"none\"%s", dashed ? " stroke-dasharray=\"7 4\"" : "");
}

/* One polyline per run of finite samples. With more samples than four per
 * pixel column, each column keeps its extremes, in the order they occur. */
static void draw_line(FILE *f, const frame *fr, const svg_series *s, const char *color)
{
    const int thin = s->n > (size_t)(4.0 * PLOT_WIDTH);
    int open = 0;
    size_t i = 0;
    while (i < s->n) {
        if (!isfinite(s->x[i]) || !isfinite(s->y[i])) {
            if (open) {
                fputs("\"/>\n", f);
                open = 0;
            }
            ++i;
            continue;
        }
        if (!open) {
            fputs("<polyline ", f);
            style(f, color, s->dashed);
            fputs(" points=\"", f);
            open = 1;
        }
        if (!thin) {
            fprintf(f, "%.2f,%.2f ", px(fr, s->x[i]), py(fr, s->y[i]));
            ++i;
            continue;
        }
        /* the finite samples in this pixel column */
        const long column = (long)floor(px(fr, s->x[i]));
        size_t lo = i, hi = i, j = i;
        while (j < s->n && isfinite(s->x[j]) && isfinite(s->y[j]) &&
               (long)floor(px(fr, s->x[j])) == column) {
            lo = s->y[j] < s->y[lo] ? j : lo;
            hi = s->y[j] > s->y[hi] ? j : hi;
            ++j;
        }
        const size_t first = lo < hi ? lo : hi, second = lo < hi ? hi : lo;
        fprintf(f, "%.2f,%.2f ", px(fr, s->x[first]), py(fr, s->y[first]));
        if (second != first) {
            fprintf(f, "%.2f,%.2f ", px(fr, s->x[second]), py(fr, s->y[second]));
        }
        i = j;
    }
    if (open) {
        fputs("\"/>\n", f);
    }
}

static void draw_points(FILE *f, const frame *fr, const svg_series *s, const char *color)
{
    fputs("<g fill=\"", f);
    put_escaped(f, color);
    fputs("\">\n", f);
    for (size_t i = 0; i < s->n; ++i) {
        if (isfinite(s->x[i]) && isfinite(s->y[i])) {
            fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"2.2\"/>\n", px(fr, s->x[i]),
                    py(fr, s->y[i]));
        }
    }
    fputs("</g>\n", f);
}

typedef struct {
    double x, y, w, h; /* pixels; w == 0: no legend */
} box;

/* A series with no label, or an empty one, has no legend entry. */
static int labelled(const svg_series *s)
{
    return s->label != NULL && s->label[0] != '\0';
}

static box legend_size(const svg_panel *panel)
{
    size_t labelled_n = 0, longest = 0;
    for (size_t k = 0; k < panel->n_series; ++k) {
        if (labelled(&panel->series[k])) {
            ++labelled_n;
            const size_t len = strlen(panel->series[k].label);
            longest = len > longest ? len : longest;
        }
    }
    box b = {0.0, 0.0, 0.0, 0.0};
    if (labelled_n > 0) {
        b.w = 48.0 + 6.6 * (double)longest;
        b.h = 8.0 + 20.0 * (double)labelled_n;
    }
    return b;
}

/* The legend sits right of its panel, top aligned, never over the data. */
static box place_legend(const frame *fr, const svg_panel *panel)
{
    box b = legend_size(panel);
    b.x = fr->left + PLOT_WIDTH + LEGEND_GAP;
    b.y = fr->top;
    return b;
}

/* The canvas width: the left margin, the plot and the widest legend. */
static double canvas_width(const svg_figure *fig, double left)
{
    double widest = 0.0;
    for (size_t p = 0; p < fig->n_panels; ++p) {
        widest = fmax(widest, legend_size(&fig->panels[p]).w);
    }
    return left + PLOT_WIDTH + (widest > 0.0 ? LEGEND_GAP + widest : 0.0) + MARGIN_RIGHT;
}

static void draw_legend(FILE *f, const box *b, const svg_panel *panel, const char **colors)
{
    if (b->w == 0.0) {
        return;
    }
    fprintf(f,
            "<g class=\"legend\" font-size=\"13\">\n<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
            "height=\"%.2f\" fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#999999\"/>\n",
            b->x, b->y, b->w, b->h);
    size_t row = 0;
    for (size_t k = 0; k < panel->n_series; ++k) {
        const svg_series *s = &panel->series[k];
        if (!labelled(s)) {
            continue;
        }
        const double y = b->y + 18.0 + 20.0 * (double)row++;
        if (panel->points) {
            fputs("<circle fill=\"", f);
            put_escaped(f, colors[k]);
            fprintf(f, "\" cx=\"%.2f\" cy=\"%.2f\" r=\"3\"/>\n", b->x + 20.0, y - 4.0);
        } else {
            fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" ", b->x + 8.0,
                    y - 4.0, b->x + 34.0, y - 4.0);
            style(f, colors[k], s->dashed);
            fputs("/>\n", f);
        }
        fprintf(f, "<text x=\"%.2f\" y=\"%.2f\">", b->x + 40.0, y);
        put_escaped(f, s->label);
        fputs("</text>\n", f);
    }
    fputs("</g>\n", f);
}

static int valid(const svg_figure *fig)
{
    if (fig == NULL || fig->panels == NULL || fig->n_panels == 0 || fig->n_panels > MAX_PANELS) {
        return 0;
    }
    for (size_t p = 0; p < fig->n_panels; ++p) {
        const svg_panel *panel = &fig->panels[p];
        if (panel->n_series > MAX_SERIES || (panel->n_series > 0 && panel->series == NULL)) {
            return 0;
        }
        for (size_t k = 0; k < panel->n_series; ++k) {
            const svg_series *s = &panel->series[k];
            if (s->n > 0 && (s->x == NULL || s->y == NULL)) {
                return 0;
            }
        }
    }
    return 1;
}

/* The y axis of panel p. */
static axis panel_axis(const svg_panel *panel)
{
    double y_lo = INFINITY, y_hi = -INFINITY;
    for (size_t k = 0; k < panel->n_series; ++k) {
        data_range(&panel->series[k], 0, &y_lo, &y_hi);
    }
    return make_axis(y_lo, y_hi);
}

/* The left margin: room for the y label and the widest y tick label. */
static double left_margin(const svg_figure *fig)
{
    size_t widest = 0;
    for (size_t p = 0; p < fig->n_panels; ++p) {
        const axis y = panel_axis(&fig->panels[p]);
        const size_t w = widest_label(&y);
        widest = w > widest ? w : widest;
    }
    return fmax(MARGIN_LEFT, YLABEL_SPACE + TICK_CHAR_WIDTH * (double)widest + TICK_GAP);
}

static void write_figure(FILE *f, const svg_figure *fig)
{
    const double left = left_margin(fig);
    const double width = canvas_width(fig, left);
    const double height = MARGIN_TOP + (double)fig->n_panels * PANEL_HEIGHT +
                          (double)(fig->n_panels - 1) * PANEL_GAP + MARGIN_BOTTOM;
    fprintf(f,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
            "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\">\n"
            "<rect width=\"100%%\" height=\"100%%\" fill=\"#ffffff\"/>\n",
            width, height, width, height);
    fprintf(f, "<text x=\"%.2f\" y=\"32\" font-size=\"18\" text-anchor=\"middle\">",
            left + 0.5 * PLOT_WIDTH);
    put_escaped(f, fig->title);
    fputs("</text>\n", f);

    double x_lo = INFINITY, x_hi = -INFINITY;
    for (size_t p = 0; p < fig->n_panels; ++p) {
        for (size_t k = 0; k < fig->panels[p].n_series; ++k) {
            data_range(&fig->panels[p].series[k], 1, &x_lo, &x_hi);
        }
    }
    const axis x = make_axis(x_lo, x_hi);
    size_t next_color = 0;
    for (size_t p = 0; p < fig->n_panels; ++p) {
        const svg_panel *panel = &fig->panels[p];
        frame fr = {x, panel_axis(panel), MARGIN_TOP + (double)p * (PANEL_HEIGHT + PANEL_GAP),
                    left};
        const box legend = place_legend(&fr, panel);
        const int bottom_panel = p + 1 == fig->n_panels;
        fprintf(f, "<g class=\"panel\">\n");
        draw_grid(f, &fr, bottom_panel, panel->ylabel);
        const char *colors[MAX_SERIES];
        for (size_t k = 0; k < panel->n_series; ++k) {
            const svg_series *s = &panel->series[k];
            const char *c = s->color != NULL ? s->color : palette[next_color++ % PALETTE_SIZE];
            colors[k] = c;
            if (panel->points) {
                draw_points(f, &fr, s, c);
            } else {
                draw_line(f, &fr, s, c);
            }
        }
        draw_legend(f, &legend, panel, colors);
        fprintf(f, "</g>\n");
        if (bottom_panel) {
            fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"14\" text-anchor=\"middle\">",
                    left + 0.5 * PLOT_WIDTH, fr.top + PANEL_HEIGHT + 46.0);
            put_escaped(f, fig->xlabel);
            fputs("</text>\n", f);
        }
    }
    fputs("</svg>\n", f);
}

int svg_put(FILE *f, const svg_figure *fig)
{
    if (!valid(fig)) {
        errno = EINVAL;
        return -1;
    }
    write_figure(f, fig);
    return 0;
}

int svg_write(const char *path, const svg_figure *fig)
{
    if (!valid(fig)) {
        errno = EINVAL;
        return -1;
    }
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        return -1;
    }
    write_figure(f, fig);
    return atomic_commit(&af);
}
