/* One release of the rig as the identification sees it: the measured roll
 * angle and the servo torque at a fixed sample step, t = 0 the release. */
#ifndef HOST_SIM_IDENT_RUN_H
#define HOST_SIM_IDENT_RUN_H

#include <stddef.h>

typedef struct {
    const char *name;  /* file name, for reports */
    size_t n;          /* samples */
    double dt;         /* sample step, s */
    const double *phi; /* measured roll angle, rad */
    const double *u;   /* servo torque, N m */
    double quantum;    /* encoder count, rad (0: the log gave phi_rad) */
} ident_run;

#endif
