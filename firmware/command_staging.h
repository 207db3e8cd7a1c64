/*
 * The commands that edit the staging parameter set, the same on both
 * images (app.c, fixed/app_q_main.c): "preset NAME" loads a preset,
 * "param KEY VALUE" sets one field (param_keys.h). The staging set is
 * main's alone until commit. Context: main loop.
 */
#ifndef FIRMWARE_COMMAND_STAGING_H
#define FIRMWARE_COMMAND_STAGING_H

#include "fw_commands.h"
#include "model.h"

/* Apply c (CMD_PRESET or CMD_PARAM) to *staging. Returns CMD_OK, with *what
 * the reply's name ("preset", "param"), or CMD_EUNKNOWN (no such preset),
 * CMD_EKEY (no such key), CMD_ERANGE (value out of range), with *what the
 * reply's text. */
int command_staging_apply(model_params *staging, const command *c, const char **what);

#endif
