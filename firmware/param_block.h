/*
 * A parameter set as the board keeps it (a flash sector, or a file the
 * emulator reads): a versioned block with a CRC, so that a set written by
 * another firmware version, half-written, or corrupted in storage is
 * refused with a code saying which, and never used.
 *
 *   off   size
 *     0     4   magic "RRPB"
 *     4     2   version (PARAM_BLOCK_VERSION)
 *     6     2   payload length n (PARAM_BLOCK_PAYLOAD for this version)
 *     8     n   payload, little-endian; floats as their IEEE-754 bits:
 *               form, order, has_envelope, 0 (one byte each), T_s (64-bit
 *               double), e[0..8], the ten rig constants in model_rig order,
 *               envelope_r min max, envelope_l min max, the effects in the
 *               order of model/effects.def (32-bit floats)
 *   8+n     4   CRC-32 (crc32.h) of bytes 0 .. 8+n-1
 *
 * The checks run in the order of the codes below, so a block damaged
 * anywhere fails its CRC before its contents are looked at; a block intact
 * but from another version fails the version. Context: main (not the tick).
 */
#ifndef FIRMWARE_PARAM_BLOCK_H
#define FIRMWARE_PARAM_BLOCK_H

#include <stddef.h>
#include <stdint.h>

#include "effect_table.h"
#include "model.h"

#define PARAM_BLOCK_MAGIC 0x42505252u /* "RRPB" little-endian */
/* Layout 1 stored the first seven rows of effects.def; rows are only ever
 * appended, and each one appended is a layout of its own, so that a block
 * of another table is refused as "version" (not misread). */
#define PARAM_BLOCK_VERSION (1u + (unsigned)MODEL_EFFECT_COUNT - 7u)
#define PARAM_BLOCK_HEADER 8u
/* The real_t fields after T_s: e[], the rig, the envelope, the effects. */
#define PARAM_BLOCK_REALS (MODEL_MAX_COEFFS + 10u + 4u + (unsigned)MODEL_EFFECT_COUNT)
#define PARAM_BLOCK_PAYLOAD (4u + 8u + 4u * PARAM_BLOCK_REALS)
#define PARAM_BLOCK_SIZE (PARAM_BLOCK_HEADER + PARAM_BLOCK_PAYLOAD + 4u)

enum param_block_error {
    PARAM_BLOCK_OK = 0,
    PARAM_BLOCK_ESHORT = -1,   /* fewer bytes than a header and a CRC */
    PARAM_BLOCK_EMAGIC = -2,   /* not a parameter block (erased flash reads 0xFF) */
    PARAM_BLOCK_ELENGTH = -3,  /* the declared payload runs past the bytes given */
    PARAM_BLOCK_ECRC = -4,     /* damaged or half-written */
    PARAM_BLOCK_EVERSION = -5, /* intact, but another layout version */
    PARAM_BLOCK_ESIZE = -6,    /* payload length wrong for this version */
    PARAM_BLOCK_EFIELD = -7,   /* a form, flag or padding byte with no meaning */
    PARAM_BLOCK_EINVALID = -8, /* the set fails model_params_validate */
};

/* Write p as a block into out (PARAM_BLOCK_SIZE bytes); returns that size. */
size_t param_block_encode(const model_params *p, uint8_t out[PARAM_BLOCK_SIZE]);

/*
 * Read a block of len bytes and validate the set for control step dt_s.
 * Returns PARAM_BLOCK_OK with *p filled, or a negative code with *p
 * untouched; for PARAM_BLOCK_EINVALID, *model_error (may be NULL) gets the
 * model's validation code.
 */
int param_block_decode(const uint8_t *in, size_t len, double dt_s, model_params *p,
                       int *model_error);

/* Short name of a code, e.g. "crc". */
const char *param_block_error_name(int code);

#endif
