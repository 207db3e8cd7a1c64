/* CSV and SVG output of a simulated release. */
#include "trace_out.h"

#include <errno.h>
#include <string.h>

#include "atomic_file.h"
#include "svgplot.h"

void trace_put_csv(FILE *f, const sim_trace *tr)
{
    fputs(TRACE_CSV_HEADER "\n", f);
    for (size_t i = 0; i < tr->n; ++i) {
        fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", tr->t_s[i], tr->phi_rad[i],
                tr->phidot_radps[i], tr->x1[i], tr->x2[i], tr->xvb_r[i], tr->xvb_l[i], tr->cl[i]);
    }
}

static void figure_of(const sim_trace *tr, const char *title, svg_series roll[1],
                      svg_series breakdown[2], svg_panel panels[2], svg_figure *fig)
{
    roll[0] = (svg_series){tr->t_s, tr->phi_rad, tr->n, "phi", NULL, 0};
    breakdown[0] = (svg_series){tr->t_s, tr->xvb_r, tr->n, "X_vbr (right)", NULL, 0};
    breakdown[1] = (svg_series){tr->t_s, tr->xvb_l, tr->n, "X_vbl (left)", NULL, 1};
    panels[0] = (svg_panel){"roll angle phi (rad)", roll, 1, 0};
    panels[1] = (svg_panel){"breakdown location X_vb (chord fraction)", breakdown, 2, 0};
    *fig = (svg_figure){title, "time t (s)", panels, 2};
}

/* Remove the temporary files still open (f[i] != NULL). */
static void abort_open(atomic_file files[2], FILE *f[2])
{
    for (int i = 0; i < 2; ++i) {
        if (f[i] != NULL) {
            atomic_abort(&files[i]);
            f[i] = NULL;
        }
    }
}

int trace_write(const char *csv_path, const char *svg_path, const sim_trace *tr,
                const char *title, char err[SIM_ERR_LEN])
{
    const char *paths[2] = {csv_path, svg_path};
    atomic_file files[2];
    FILE *f[2] = {NULL, NULL};
    for (int i = 0; i < 2; ++i) {
        if (paths[i] != NULL && (f[i] = atomic_open(&files[i], paths[i])) == NULL) {
            snprintf(err, SIM_ERR_LEN, "%s: cannot create: %s", paths[i], strerror(errno));
            abort_open(files, f);
            return -1;
        }
    }
    if (f[0] != NULL) {
        trace_put_csv(f[0], tr);
    }
    if (f[1] != NULL) {
        svg_series roll[1], breakdown[2];
        svg_panel panels[2];
        svg_figure fig;
        figure_of(tr, title, roll, breakdown, panels, &fig);
        if (svg_put(f[1], &fig) != 0) {
            snprintf(err, SIM_ERR_LEN, "%s: cannot draw the plot: %s", paths[1], strerror(errno));
            abort_open(files, f);
            return -1;
        }
    }
    /* Both are complete in their temporary files; only the renames remain. */
    for (int i = 0; i < 2; ++i) {
        if (f[i] != NULL && atomic_commit(&files[i]) != 0) {
            snprintf(err, SIM_ERR_LEN, "%s: write failed: %s", paths[i], strerror(errno));
            f[i] = NULL;
            abort_open(files, f);
            return -1;
        }
        f[i] = NULL;
    }
    return 0;
}
