/*
 * The selection rule of rollsim trace (trace_select.c explains it): is a
 * candidate, added to the model of the current step, a discovery?
 */
#ifndef HOST_SIM_IDENT_TRACE_SELECT_H
#define HOST_SIM_IDENT_TRACE_SELECT_H

#include "ident/trace.h"

/* The model of one step: fitted on the fit runs, simulated on all. */
typedef struct {
    model_params params;
    trace_effects effects;
    const oe_result *oe;         /* its fit (the baseline's or a candidate's) */
    double **sim, **res;         /* [run][i], every run */
    trace_errors fit, hold;
    double **cv_res;             /* [run][i] each run predicted by the model fitted on the
                                    others; filled by the first cross-validation of a step */
    bool cv_ready;
} trace_model;

/* Output-error setup for params with the given effects (their theta the
 * start), T free over the identification grid (ident_oe_setup). */
void trace_oe_setup(const trace_result *t, const model_params *params, const trace_effects *fx,
                    int max_iterations, oe_setup *setup);

/* Plausibility of c's size (candidates.h): c->size_share, 1 at the bound. */
void select_size(const trace_result *t, trace_candidate *c);

/* On the fit runs: c->e_shift, how far c's re-tuned e_i and T alone move
 * the simulated angle from m's, over the RMS of the measured motion; and
 * c->own_rad, the RMS change the effect itself makes (sim_with[run][i] is
 * c's model simulated, against c's model without the effect). 0 or -1. */
int select_angle_changes(const trace_result *t, const trace_model *m, trace_candidate *c,
                         double **sim_with);

/* Leave-one-run-out cross-validation of c against m over every run (fills
 * m->cv_res once per step). 0 or -1 (out of memory, or a fit failed). */
int select_cross_validate(const trace_result *t, trace_model *m, trace_candidate *c);

/* The screening verdict on the user's held-out runs (c->why set): may the
 * candidate go on to cross-validation? */
bool select_screen(const trace_result *t, trace_candidate *c);

/* Among the n candidates of one step, screened[k] false (c[k].why says
 * so) for every screened one that predicts the held-out runs no better
 * than a candidate rejected only for an implausible size or e_i shift. */
void select_ambiguity(const trace_result *t, trace_candidate *c, size_t n, bool *screened);

/* The verdict after cross-validation: c->accepted and c->why. */
void select_judge(trace_candidate *c);

#endif
