/*
 * Names of the fields of model_params, for the `param KEY VALUE` command:
 * the C field names (rig and effect fields without their struct prefix),
 * e.g. T_s, order, form, e0 .. e8, lambda0_rad, I_w_kgm2, coulomb_Nm,
 * has_envelope, envelope_r_min.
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
