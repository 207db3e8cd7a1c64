#include "param_store_text.h"

#include "fw_commands.h"
#include "reply.h"

static const char *const sector_names[HAL_FLASH_SECTORS] = {"A", "B"};

void param_store_boot(param_store *s, param_store_origin *o, double dt_s, model_params *p)
{
    o->sector = PARAM_STORE_NONE;
    o->seq = 0u;
    if (param_store_load(s, dt_s, p) == PARAM_STORE_OK) {
        o->sector = s->newest;
        o->seq = s->seq[s->newest];
    }
}

void param_store_text_status(text_out *t, const param_store *s, const param_store_origin *o)
{
    text_str(t, " params=");
    if (o->sector == PARAM_STORE_NONE) {
        text_str(t, "preset");
    } else {
        text_str(t, sector_names[o->sector]);
        text_str(t, ":");
        text_uint(t, o->seq);
    }
    text_str(t, " store=");
    for (uint32_t k = 0u; k < HAL_FLASH_SECTORS; ++k) {
        text_str(t, k == 0u ? "" : ",");
        if (s->state[k] == PARAM_STORE_OK) {
            text_uint(t, s->seq[k]);
        } else {
            text_str(t, param_store_error_name(s->state[k]));
        }
    }
}

void param_store_text_save(text_out *t, const param_store *s, int err)
{
    if (err == PARAM_STORE_OK) {
        reply_text_ok(t, "save ");
        text_str(t, sector_names[s->written]);
        text_str(t, ":");
        text_uint(t, s->seq[s->written]);
        return;
    }
    static const char *const steps[] = {"", "erase", "program", "check"};
    reply_text_error(t, CMD_EFLASH, "save: ", 0, NULL);
    text_str(t, steps[s->failed_step]);
    text_str(t, " ");
    text_str(t, sector_names[s->written]);
    text_str(t, ": ");
    text_str(t, param_store_error_name(err));
    text_str(t, " ");
    text_int(t, err);
}
