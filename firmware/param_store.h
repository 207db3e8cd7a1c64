/*
 * The parameter set kept on the board across resets: two flash sectors
 * (hal_flash.h), A and B, used in turn. Each save writes one record into
 * the sector that does not hold the newest one, so the newest record is
 * never touched while another is written: a save cut short at any byte
 * leaves it in force, and the board boots on it (the old set) or on the
 * complete new record (the new set), never on a mixture.
 *
 *   off   size
 *     0     4   magic "RRPS"
 *     4     4   sequence number: one more than the newest record's when
 *               written; the larger (mod 2^32, serial arithmetic) is newer
 *     8     B   the set as a parameter block (param_block.h), B =
 *               PARAM_BLOCK_SIZE, then 0xFF up to a multiple of 4
 *   8+B'    4   CRC-32 (crc32.h) of bytes 0 .. 8+B'-1, written last
 *
 * A record is valid when its magic, its CRC and its block all pass
 * (param_block_decode at the control step). Context: main loop only: an
 * erase freezes the board for up to HAL_FLASH_ERASE_MAX_MS.
 */
#ifndef FIRMWARE_PARAM_STORE_H
#define FIRMWARE_PARAM_STORE_H

#include <stdint.h>

#include "hal_flash.h"
#include "model.h"

#define PARAM_STORE_MAGIC 0x53505252u /* "RRPS" little-endian */
#define PARAM_STORE_NONE 2u           /* newest: no sector holds a valid record */

/* A sector's state; besides these, the flash's own codes (hal_flash.h,
 * hal_errors.h) when it could not be read. */
enum param_store_error {
    PARAM_STORE_OK = 0,
    PARAM_STORE_EERASED = -32, /* nothing was written there since its erase */
    PARAM_STORE_EMAGIC = -33,  /* not a record */
    PARAM_STORE_ECRC = -34,    /* a record cut short, or damaged */
    PARAM_STORE_EBLOCK = -35,  /* an intact record whose block param_block_decode refuses */
};

/* Which step of a save failed. */
typedef enum {
    PARAM_STORE_STEP_NONE = 0,
    PARAM_STORE_STEP_ERASE,
    PARAM_STORE_STEP_PROGRAM,
    PARAM_STORE_STEP_CHECK, /* written, but it does not read back as a valid record */
} param_store_step;

typedef struct {
    int state[HAL_FLASH_SECTORS];     /* PARAM_STORE_OK or why the sector holds no set */
    uint32_t seq[HAL_FLASH_SECTORS];  /* its record's sequence number when OK */
    uint32_t newest;                  /* the sector of the newest valid record, or NONE */
    uint32_t written;                 /* the sector the last save went to */
    param_store_step failed_step;     /* the step where it failed, or NONE */
} param_store;

/*
 * Read both sectors; *p gets the newest valid record's set (validated for
 * control step dt_s). Returns PARAM_STORE_OK, or PARAM_STORE_EERASED when
 * no sector holds a valid set (then *p is untouched: the caller keeps its
 * preset, s->state says why).
 */
int param_store_load(param_store *s, double dt_s, model_params *p);

/*
 * Write p as a new record into the sector that does not hold the newest,
 * then read it back as boot would. Returns PARAM_STORE_OK, or the negative
 * code of the step that failed (s->failed_step): the flash's, or
 * PARAM_STORE_E* when the written record does not read back valid. Either
 * way the other sector is untouched and s describes both sectors after it.
 */
int param_store_save(param_store *s, const model_params *p, double dt_s);

/* Short name of a code above or of the flash's, e.g. "crc", "verify". */
const char *param_store_error_name(int code);

#endif
