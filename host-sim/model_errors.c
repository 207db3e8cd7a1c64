/* The enum model_error of model.h as text. */
#include "model_errors.h"

#include <stddef.h>

#include "model.h"

typedef struct {
    int code;
    const char *name;
    const char *text;
} model_error_info;

static const model_error_info errors[] = {
    {MODEL_OK, "MODEL_OK", "no error"},
    {MODEL_ENONFINITE, "MODEL_ENONFINITE", "a parameter or the initial angle is NaN or infinite"},
    {MODEL_ET_RANGE, "MODEL_ET_RANGE", "the delay T_s must be in (0, 0.25] s"},
    {MODEL_EDT, "MODEL_EDT", "the step dt must be positive and finite"},
    {MODEL_EDELAY_CAPACITY, "MODEL_EDELAY_CAPACITY",
     "T_s / dt is below 2 or does not fit the delay line: choose a larger or smaller dt"},
    {MODEL_EORDER, "MODEL_EORDER", "the order N must be 1 .. 7"},
    {MODEL_EFORM, "MODEL_EFORM", "unknown rolling-moment structure"},
    {MODEL_ERIG, "MODEL_ERIG", "a rig constant is outside its physical range"},
    {MODEL_EENVELOPE, "MODEL_EENVELOPE", "an envelope has MIN > MAX"},
    {MODEL_EEFFECT, "MODEL_EEFFECT",
     "an added effect has a non-physical sign, or a breakaway below the Coulomb torque"},
    {MODEL_EINTEGRATOR, "MODEL_EINTEGRATOR", "unknown integrator"},
    {MODEL_EPRESET, "MODEL_EPRESET", "unknown preset name"},
};

static const model_error_info *find(int err)
{
    for (size_t i = 0; i < sizeof errors / sizeof errors[0]; ++i) {
        if (errors[i].code == err) {
            return &errors[i];
        }
    }
    return NULL;
}

const char *model_error_name(int err)
{
    const model_error_info *e = find(err);
    return e != NULL ? e->name : "MODEL_E?";
}

const char *model_error_text(int err)
{
    const model_error_info *e = find(err);
    return e != NULL ? e->text : "an error code the model does not define";
}
