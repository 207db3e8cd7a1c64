/* A simulated release as CSV (the simulate format) and as an SVG plot. */
#ifndef HOST_SIM_TRACE_OUT_H
#define HOST_SIM_TRACE_OUT_H

#include <stdio.h>

#include "sim.h"

/* The header of rollsim simulate's CSV. */
#define TRACE_CSV_HEADER "t_s,phi_rad,phidot_radps,x1,x2,xvb_r,xvb_l,cl"

/* The CSV rows of tr, %.9g (exact for the float model), to f. */
void trace_put_csv(FILE *f, const sim_trace *tr);

/* The CSV to path atomically; 0 or -1 with err "path: reason". */
int trace_write_csv(const char *path, const sim_trace *tr, char err[SIM_ERR_LEN]);

/* Roll angle and both breakdown locations against time; 0 or -1 with err. */
int trace_write_svg(const char *path, const sim_trace *tr, const char *title,
                    char err[SIM_ERR_LEN]);

#endif
