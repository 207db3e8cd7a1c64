/*
 * Names of the fields of model_params, for the `param KEY VALUE` command:
 * the parameter file's keys (host-sim/paramfile.c) where they are one
 * number: T_s, order, e0 .. e8, lambda0_rad ... l_ref_s, effect.coulomb_Nm
 * ... effect.measurement_delay_s; and where the file has a word or a pair,
 * structure (0 vortex, 1 static), envelope_xvbr_min, envelope_xvbr_max,
 * envelope_xvbl_min, envelope_xvbl_max (setting one marks the envelope as
 * identified; has_envelope 0 clears the mark).
 *
 * Context: main loop (the values are doubles, soft-float on the board).
 */
#ifndef FIRMWARE_PARAM_KEYS_H
#define FIRMWARE_PARAM_KEYS_H

#include <stddef.h>

#include "model.h"

/* Negative codes of param_key_set(). */
enum param_key_error {
    PARAM_KEY_OK = 0,
    PARAM_KEY_EUNKNOWN = -1, /* no field of that name */
    PARAM_KEY_ERANGE = -2,   /* not finite, or not a valid value of an
                                integer or enumerated field */
};

/* Set the field called key (len bytes, not terminated) of *p to value. */
int param_key_set(model_params *p, const char *key, size_t len, double value);

#endif
