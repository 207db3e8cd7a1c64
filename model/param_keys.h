/*
 * Names of the fields of model_params, for the `param KEY VALUE` command:
 * the parameter file's keys (host-sim/paramfile.c) where they are one
 * number: T_s, order, e0 .. e8, lambda0_rad ... l_ref_s, and effect.NAME for
 * each row of effects.def; and where the file has a word or a pair,
 * structure (0 vortex, 1 static), envelope_xvbr_min, envelope_xvbr_max,
 * envelope_xvbl_min, envelope_xvbl_max (setting one marks the envelope as
 * identified; has_envelope 0 clears the mark).
 *
 * A model-level table: the board's command (firmware/command_staging.c) and
 * the host's parameter file share it.
 *
 * Context: main loop (the values are doubles, soft-float on the board).
 */
#ifndef MODEL_PARAM_KEYS_H
#define MODEL_PARAM_KEYS_H

#include <stddef.h>

#include "effect_table.h"
#include "model.h"

/* Negative codes of param_key_set(). */
enum param_key_error {
    PARAM_KEY_OK = 0,
    PARAM_KEY_EUNKNOWN = -1, /* no field of that name */
    PARAM_KEY_ERANGE = -2,   /* not finite, or not a valid value of an
                                integer or enumerated field */
};

/* A field of model_params that is one real_t, and its key. */
typedef struct {
    const char *name;
    size_t offset;
} param_scalar_key;

/* The rig constants (model_rig, the first PARAM_RIG_KEY_COUNT), then the
 * effects (the rows of effects.def), in the order the parameter file writes
 * them: one table for this command and for host-sim/paramfile.c. */
#define PARAM_RIG_KEY_COUNT 10u
#define PARAM_SCALAR_KEY_COUNT (PARAM_RIG_KEY_COUNT + (size_t)MODEL_EFFECT_COUNT)
extern const param_scalar_key param_scalar_keys[];

/* Set the field called key (len bytes, not terminated) of *p to value. */
int param_key_set(model_params *p, const char *key, size_t len, double value);

#endif
