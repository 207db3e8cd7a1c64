/*
 * An independent transcription of docs/model.md in double precision with
 * the C library's functions, written apart from model/ and sharing none of
 * its code: the yardstick that the model library and rollsim are held to.
 * Forward Euler only, as in MODEL.md's checkpoints.
 */
#ifndef TESTS_REFERENCE_MODEL_H
#define TESTS_REFERENCE_MODEL_H

#include <stddef.h>

typedef struct {
    int order;        /* N of eq. (47) */
    double T;         /* s */
    double e[9];      /* physical coefficients */
} reference_preset;

/* The presets of MODEL.md by name; 0, or -1 for an unknown name. */
int reference_preset_get(const char *name, reference_preset *p);

/* Static breakdown locations at phi (eqs. 7-18). */
void reference_static(double phi, double *xs_r, double *xs_l);

/* Forward Euler from rest at phi0 with step dt over n steps: phi[k] and
 * phidot[k] for k = 0..n (n + 1 values each). 0, or -1 when T/dt is not
 * an integer or memory runs out. */
int reference_euler(const reference_preset *p, double phi0, double dt, size_t n, double *phi,
                    double *phidot);

#endif
