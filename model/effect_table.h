/*
 * The rows of model/effects.def as data: what a tool needs to know about
 * an effect without knowing the effect (keys, units, sign rules, kinds),
 * for synth, residual-trace candidates, load-time conversions and the
 * tests that walk every row. (The model's per-step and per-release checks
 * are generated from effects.def as code instead: params.c, dynamics.c.)
 *
 * Context: any (constant data).
 */
#ifndef MODEL_EFFECT_TABLE_H
#define MODEL_EFFECT_TABLE_H

#include <stddef.h>

#include "model.h"

typedef enum {
    MODEL_EFFECT_TORQUE,      /* acts on the roll equation by itself */
    MODEL_EFFECT_SHAPE,       /* changes how another row's torque acts */
    MODEL_EFFECT_MEASUREMENT, /* changes only what the encoder reports */
} model_effect_kind;

typedef enum {
    MODEL_EFFECT_ANY,    /* either sign */
    MODEL_EFFECT_NONNEG, /* >= 0 */
} model_effect_sign;

/* Row indices, MODEL_EFFECT_ROW_<field>, in the order of effects.def. */
enum {
#define MODEL_EFFECT(field, unit, kind, sign, q) MODEL_EFFECT_ROW_##field,
#include "effects.def"
#undef MODEL_EFFECT
    MODEL_EFFECT_COUNT
};

/* No row. */
#define MODEL_EFFECT_NO_ROW (-1)

typedef struct {
    const char *key;    /* "effect.<field>": parameter file and `param` command */
    const char *name;   /* "<field>": the value name (trace summary.json) */
    const char *unit;   /* e.g. "N m" */
    size_t offset;      /* of the field in model_effects */
    model_effect_kind kind;
    int shapes;         /* MODEL_EFFECT_SHAPE: the row it changes; else MODEL_EFFECT_NO_ROW */
    model_effect_sign sign;
    int at_least;       /* a row whose value this one must reach when non-zero,
                           or MODEL_EFFECT_NO_ROW */
} model_effect_row;

extern const model_effect_row model_effect_rows[MODEL_EFFECT_COUNT];

/* The value of row `row` in *fx. */
real_t model_effect_value(const model_effects *fx, size_t row);

/* The field of row `row` in *fx. */
real_t *model_effect_field(model_effects *fx, size_t row);

#endif
