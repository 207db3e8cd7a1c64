/* model_effect_rows, generated from effects.def. */
#include "effect_table.h"

#define MODEL_EFFECT_KIND_TORQUE MODEL_EFFECT_TORQUE, MODEL_EFFECT_NO_ROW
#define MODEL_EFFECT_KIND_SHAPE(row) MODEL_EFFECT_SHAPE, MODEL_EFFECT_ROW_##row
#define MODEL_EFFECT_KIND_MEASUREMENT MODEL_EFFECT_MEASUREMENT, MODEL_EFFECT_NO_ROW
#define MODEL_EFFECT_SIGN_ANY MODEL_EFFECT_ANY, MODEL_EFFECT_NO_ROW
#define MODEL_EFFECT_SIGN_NONNEG MODEL_EFFECT_NONNEG, MODEL_EFFECT_NO_ROW
#define MODEL_EFFECT_SIGN_ZERO_OR_AT_LEAST(row) MODEL_EFFECT_NONNEG, MODEL_EFFECT_ROW_##row

const model_effect_row model_effect_rows[MODEL_EFFECT_COUNT] = {
#define MODEL_EFFECT(field, unit, kind, sign, q)                                                  \
    {"effect." #field, #field, unit, offsetof(model_effects, field), MODEL_EFFECT_KIND_##kind,    \
     MODEL_EFFECT_SIGN_##sign},
#include "effects.def"
#undef MODEL_EFFECT
};

/* Every field of model_effects is a row: the struct is generated from the
 * same rows (model.h). */
_Static_assert(sizeof(model_effects) == MODEL_EFFECT_COUNT * sizeof(real_t),
               "model_effects holds exactly the rows of effects.def");

real_t model_effect_value(const model_effects *fx, size_t row)
{
    return *(const real_t *)(const void *)((const unsigned char *)fx +
                                           model_effect_rows[row].offset);
}

real_t *model_effect_field(model_effects *fx, size_t row)
{
    return (real_t *)(void *)((unsigned char *)fx + model_effect_rows[row].offset);
}
