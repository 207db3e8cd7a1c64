/* Text reports of identification (Markdown, shared by identify and trace). */
#ifndef HOST_SIM_IDENT_REPORT_H
#define HOST_SIM_IDENT_REPORT_H

#include <stdio.h>

#include "ident/fit.h"

/* The identification section: window, sweep, parameters, bounds, step, refinement. */
void report_identification(FILE *f, const ident_fit_result *res, const ident_run *runs,
                           size_t n_runs);

/* The MSE-vs-T curve as CSV (T_s,mse); 0 or -1. */
int report_sweep_csv(const char *path, const ident_fit_result *res);

/* "e0", "e1", ... with the unit of coefficient j of structure p (rad^-1 for e1). */
const char *report_coeff_unit(const model_params *p, size_t j);

#endif
