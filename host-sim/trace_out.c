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

int trace_write_csv(const char *path, const sim_trace *tr, char err[SIM_ERR_LEN])
{
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        snprintf(err, SIM_ERR_LEN, "%s: cannot create: %s", path, strerror(errno));
        return -1;
    }
    trace_put_csv(f, tr);
    if (atomic_commit(&af) != 0) {
        snprintf(err, SIM_ERR_LEN, "%s: write failed: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

int trace_write_svg(const char *path, const sim_trace *tr, const char *title,
                    char err[SIM_ERR_LEN])
{
    const svg_series roll[] = {{tr->t_s, tr->phi_rad, tr->n, "phi", NULL, 0}};
    const svg_series breakdown[] = {{tr->t_s, tr->xvb_r, tr->n, "X_vbr (right)", NULL, 0},
                                    {tr->t_s, tr->xvb_l, tr->n, "X_vbl (left)", NULL, 1}};
    const svg_panel panels[] = {
        {"roll angle phi (rad)", roll, 1, 0},
        {"breakdown location X_vb (chord fraction)", breakdown, 2, 0},
    };
    const svg_figure fig = {title, "time t (s)", panels, 2};
    if (svg_write(path, &fig) != 0) {
        snprintf(err, SIM_ERR_LEN, "%s: cannot write the plot: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}
