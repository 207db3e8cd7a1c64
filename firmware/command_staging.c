#include "command_staging.h"

#include "param_keys.h"

int command_staging_apply(model_params *staging, const command *c, const char **what)
{
    if (c->kind == CMD_PRESET) {
        if (model_preset(c->name, staging) != MODEL_OK) {
            *what = "preset: no such preset";
            return CMD_EUNKNOWN;
        }
        *what = "preset";
        return CMD_OK;
    }
    const int err = param_key_set(staging, c->name, c->name_len, c->value);
    if (err == PARAM_KEY_EUNKNOWN) {
        *what = "param: no such key";
        return CMD_EKEY;
    }
    if (err != PARAM_KEY_OK) {
        *what = "param: value out of range";
        return CMD_ERANGE;
    }
    *what = "param";
    return CMD_OK;
}
