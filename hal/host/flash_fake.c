#include "flash_fake.h"

#include <stdbool.h>
#include <string.h>

#include "hal_errors.h"

/* Each byte is kept inverted, so that the zero-initialised state is the
 * erased one (0xFF) before any reset. */
static struct {
    uint8_t inverted[HAL_FLASH_SECTORS][HAL_FLASH_SECTOR_BYTES];
    uint64_t ops;
    bool cut_scheduled;
    uint64_t ops_left;
    bool off;
    void (*on_erase)(void);
} fake;

void flash_fake_reset(void)
{
    memset(&fake, 0, sizeof fake);
}

void flash_fake_cut_after(uint64_t ops)
{
    fake.cut_scheduled = true;
    fake.ops_left = ops;
}

void flash_fake_power_on(void)
{
    fake.off = false;
    fake.cut_scheduled = false;
}

uint64_t flash_fake_ops(void)
{
    return fake.ops;
}

void flash_fake_on_erase(void (*hook)(void))
{
    fake.on_erase = hook;
}

void flash_fake_fill(uint8_t value)
{
    memset(fake.inverted, (uint8_t)~value, sizeof fake.inverted);
}

uint8_t flash_fake_peek(uint32_t sector, uint32_t offset)
{
    return (uint8_t)~fake.inverted[sector][offset];
}

void flash_fake_poke(uint32_t sector, uint32_t offset, uint8_t value)
{
    fake.inverted[sector][offset] = (uint8_t)~value;
}

/* One operation's worth of power: false when the cut comes now. */
static bool power_for_one(void)
{
    if (fake.off) {
        return false;
    }
    if (fake.cut_scheduled) {
        if (fake.ops_left == 0u) {
            fake.off = true;
            return false;
        }
        fake.ops_left--;
    }
    fake.ops++;
    return true;
}

static bool in_store(uint32_t sector, uint32_t offset, size_t len)
{
    return sector < HAL_FLASH_SECTORS && offset <= HAL_FLASH_SECTOR_BYTES &&
           len <= HAL_FLASH_SECTOR_BYTES - offset;
}

int hal_flash_erase(uint32_t sector)
{
    if (sector >= HAL_FLASH_SECTORS) {
        return HAL_EINVAL;
    }
    const bool was_on = !fake.off;
    if (!power_for_one()) {
        if (was_on) {
            memset(fake.inverted[sector], 0, HAL_FLASH_SECTOR_BYTES / 2u);
        }
        return HAL_FLASH_EPOWER;
    }
    if (fake.on_erase != NULL) {
        fake.on_erase();
    }
    memset(fake.inverted[sector], 0, HAL_FLASH_SECTOR_BYTES);
    return HAL_OK;
}

int hal_flash_program(uint32_t sector, uint32_t offset, const uint8_t *data, size_t len)
{
    if (!in_store(sector, offset, len) || offset % 4u != 0u || len % 4u != 0u) {
        return HAL_EINVAL;
    }
    for (size_t i = 0u; i < len; ++i) {
        if (!power_for_one()) {
            return HAL_FLASH_EPOWER;
        }
        /* Programming clears the bits that are 0 in data, and only those. */
        fake.inverted[sector][offset + i] |= (uint8_t)~data[i];
    }
    for (size_t i = 0u; i < len; ++i) {
        if (flash_fake_peek(sector, offset + (uint32_t)i) != data[i]) {
            return HAL_FLASH_EVERIFY;
        }
    }
    return HAL_OK;
}

int hal_flash_read(uint32_t sector, uint32_t offset, uint8_t *out, size_t len)
{
    if (!in_store(sector, offset, len)) {
        return HAL_EINVAL;
    }
    if (fake.off) {
        return HAL_FLASH_EPOWER;
    }
    for (size_t i = 0u; i < len; ++i) {
        out[i] = flash_fake_peek(sector, offset + (uint32_t)i);
    }
    return HAL_OK;
}
