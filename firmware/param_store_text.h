/*
 * The parameter store as both board images report it (param_store.h):
 * where the set in force came from at boot, each sector's state, and the
 * reply to `save`. Context: main loop.
 */
#ifndef FIRMWARE_PARAM_STORE_TEXT_H
#define FIRMWARE_PARAM_STORE_TEXT_H

#include <stdint.h>

#include "param_store.h"
#include "text_out.h"

/* Where the set in force came from: a sector and its record's sequence
 * number, or sector PARAM_STORE_NONE (the preset). */
typedef struct {
    uint32_t sector;
    uint32_t seq;
} param_store_origin;

/* The newest saved set into *p (left as it is, the preset, when none is
 * valid); *o says which it was. */
void param_store_boot(param_store *s, param_store_origin *o, double dt_s, model_params *p);

/* Appends " params=A:17 store=17,erased": the boot origin ("preset" when
 * none), then each sector's valid sequence number or why it holds none. */
void param_store_text_status(text_out *t, const param_store *s, const param_store_origin *o);

/* The reply to a save that returned err: "ok save B:2", or "err -12
 * flash: save: STEP SECTOR: CAUSE CODE". */
void param_store_text_save(text_out *t, const param_store *s, int err);

#endif
