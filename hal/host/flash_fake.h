/*
 * Test-side controls of the host flash (flash_fake.c, which implements
 * hal_flash.h as NOR flash behaves): erase sets 0xFF, programming only
 * clears bits (a 1 over a 0 has no effect, and the read-back check
 * reports HAL_FLASH_EVERIFY), and the power can be cut after any number
 * of byte operations. Starts erased with the power on. Host only.
 */
#ifndef HAL_HOST_FLASH_FAKE_H
#define HAL_HOST_FLASH_FAKE_H

#include <stddef.h>
#include <stdint.h>

#include "hal_flash.h"

/* Both sectors erased, the power on, the operation count at 0, no hook. */
void flash_fake_reset(void);

/*
 * Cut the power after `ops` more operations: each programmed byte is one,
 * in address order, and each erase is one. The operation the cut falls in
 * is left half done: an erase with the sector's first half erased and the
 * rest as it was; a byte is either written or not (the cut comes after
 * it). From then on every call returns HAL_FLASH_EPOWER and changes
 * nothing, until flash_fake_power_on().
 */
void flash_fake_cut_after(uint64_t ops);

/* The power back (a reboot), with no cut scheduled. */
void flash_fake_power_on(void);

/* Operations done since the reset: a save's cost, to cut at each of them. */
uint64_t flash_fake_ops(void);

/* Called inside every erase that has power (NULL: none): what the world
 * does while the board is frozen, e.g. the wing rolling on. */
void flash_fake_on_erase(void (*hook)(void));

/* Every byte of both sectors set to value, as an emulator's flash reads
 * where the image loads nothing. */
void flash_fake_fill(uint8_t value);

/* What a byte reads, and a byte set to anything (damage in storage). */
uint8_t flash_fake_peek(uint32_t sector, uint32_t offset);
void flash_fake_poke(uint32_t sector, uint32_t offset, uint8_t value);

#endif
