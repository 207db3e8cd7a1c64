#include "param_store.h"

#include <stdbool.h>
#include <string.h>

#include "crc32.h"
#include "hal_errors.h"
#include "param_block.h"

#define RECORD_HEADER 8u
#define BLOCK_SPACE ((PARAM_BLOCK_SIZE + 3u) / 4u * 4u)
#define RECORD_CRC_AT (RECORD_HEADER + BLOCK_SPACE)
#define RECORD_SIZE (RECORD_CRC_AT + 4u)
_Static_assert(RECORD_SIZE <= HAL_FLASH_SECTOR_BYTES, "a record fits a sector");

static void put_le32(uint8_t *p, uint32_t v)
{
    for (unsigned i = 0u; i < 4u; ++i) {
        p[i] = (uint8_t)(v >> (8u * i));
    }
}

static uint32_t get_le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static bool all_erased(const uint8_t *p, size_t len)
{
    for (size_t i = 0u; i < len; ++i) {
        if (p[i] != 0xFFu) {
            return false;
        }
    }
    return true;
}

/* Read sector's record: its state and sequence number, and the set when
 * p is not NULL and the record is valid. */
static int read_record(uint32_t sector, double dt_s, uint32_t *seq, model_params *p)
{
    uint8_t r[RECORD_SIZE];
    const int err = hal_flash_read(sector, 0u, r, sizeof r);
    if (err != HAL_OK) {
        return err;
    }
    if (all_erased(r, sizeof r)) {
        return PARAM_STORE_EERASED;
    }
    if (get_le32(r) != PARAM_STORE_MAGIC) {
        return PARAM_STORE_EMAGIC;
    }
    if (crc32_I(r, RECORD_CRC_AT) != get_le32(r + RECORD_CRC_AT)) {
        return PARAM_STORE_ECRC;
    }
    model_params q;
    if (param_block_decode(r + RECORD_HEADER, PARAM_BLOCK_SIZE, dt_s, &q, NULL) !=
        PARAM_BLOCK_OK) {
        return PARAM_STORE_EBLOCK;
    }
    *seq = get_le32(r + 4u);
    if (p != NULL) {
        *p = q;
    }
    return PARAM_STORE_OK;
}

/* a is newer than b, in serial-number arithmetic (RFC 1982): the
 * sequence wraps from 2^32-1 to 0 and stays ordered. */
static bool newer(uint32_t a, uint32_t b)
{
    return (int32_t)(a - b) > 0;
}

static void find_newest(param_store *s)
{
    s->newest = PARAM_STORE_NONE;
    for (uint32_t k = 0u; k < HAL_FLASH_SECTORS; ++k) {
        if (s->state[k] == PARAM_STORE_OK &&
            (s->newest == PARAM_STORE_NONE || newer(s->seq[k], s->seq[s->newest]))) {
            s->newest = k;
        }
    }
}

int param_store_load(param_store *s, double dt_s, model_params *p)
{
    memset(s, 0, sizeof *s);
    for (uint32_t k = 0u; k < HAL_FLASH_SECTORS; ++k) {
        s->state[k] = read_record(k, dt_s, &s->seq[k], NULL);
    }
    find_newest(s);
    if (s->newest == PARAM_STORE_NONE) {
        return PARAM_STORE_EERASED;
    }
    uint32_t seq;
    return read_record(s->newest, dt_s, &seq, p);
}

int param_store_save(param_store *s, const model_params *p, double dt_s)
{
    const uint32_t target = s->newest == 0u ? 1u : 0u;
    const uint32_t seq = s->newest == PARAM_STORE_NONE ? 1u : s->seq[s->newest] + 1u;
    uint8_t r[RECORD_SIZE];
    memset(r, 0xFF, sizeof r);
    put_le32(r, PARAM_STORE_MAGIC);
    put_le32(r + 4u, seq);
    (void)param_block_encode(p, r + RECORD_HEADER);
    put_le32(r + RECORD_CRC_AT, crc32_I(r, RECORD_CRC_AT));

    s->written = target;
    s->failed_step = PARAM_STORE_STEP_ERASE;
    int err = hal_flash_erase(target);
    if (err == HAL_OK) {
        s->failed_step = PARAM_STORE_STEP_PROGRAM;
        err = hal_flash_program(target, 0u, r, sizeof r);
    }
    if (err == HAL_OK) {
        s->failed_step = PARAM_STORE_STEP_CHECK;
        err = read_record(target, dt_s, &s->seq[target], NULL);
        s->state[target] = err;
    } else {
        /* Half erased or half written: whatever it reads as now. */
        s->state[target] = read_record(target, dt_s, &s->seq[target], NULL);
    }
    if (err == HAL_OK) {
        s->failed_step = PARAM_STORE_STEP_NONE;
    }
    find_newest(s);
    return err;
}

const char *param_store_error_name(int code)
{
    switch (code) {
    case PARAM_STORE_OK:
        return "ok";
    case PARAM_STORE_EERASED:
        return "erased";
    case PARAM_STORE_EMAGIC:
        return "magic";
    case PARAM_STORE_ECRC:
        return "crc";
    case PARAM_STORE_EBLOCK:
        return "block";
    case HAL_EINVAL:
        return "invalid";
    case HAL_ETIMEOUT:
        return "timeout";
    case HAL_FLASH_ELOCKED:
        return "locked";
    case HAL_FLASH_EPROTECT:
        return "write-protected";
    case HAL_FLASH_EPROGRAM:
        return "refused";
    case HAL_FLASH_EVERIFY:
        return "verify";
    case HAL_FLASH_EPOWER:
        return "power";
    default:
        return "?";
    }
}
