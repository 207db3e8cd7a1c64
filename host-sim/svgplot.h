/*
 * SVG line plots that open in a browser: stacked panels sharing the x axis,
 * each with axes, ticks, axis labels with units, and a legend.
 */
#ifndef HOST_SIM_SVGPLOT_H
#define HOST_SIM_SVGPLOT_H

#include <stddef.h>

typedef struct {
    const double *x;
    const double *y;
    size_t n;
    const char *label; /* legend text */
    const char *color; /* CSS colour, NULL for the next of the palette */
    int dashed;
} svg_series;

typedef struct {
    const char *ylabel; /* with unit, e.g. "roll angle (rad)" */
    const svg_series *series;
    size_t n_series;
    int points;         /* draw markers instead of lines (spectra, sweeps) */
} svg_panel;

typedef struct {
    const char *title;
    const char *xlabel; /* with unit */
    const svg_panel *panels;
    size_t n_panels;
} svg_figure;

/* Write fig to path (atomically); 0 or -1 (errno set: EINVAL for a figure
 * without panels, or with more than 64 panels or 64 series in a panel). */
int svg_write(const char *path, const svg_figure *fig);

#endif
