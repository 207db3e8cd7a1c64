/*
 * The flash controller (RM0090 3.5-3.6, registers 3.9; the F205's is the
 * same, RM0033 2.3) on the parameter store, chip sectors 1 and 2
 * (boards/netduinoplus2-f405/link.ld). x32 parallelism: the board runs at 3.3 V.
 *
 * The F405 has one flash bank, and the code runs from it: while an erase
 * or a program is busy, every fetch from flash stalls the bus (RM0090
 * 3.5), so the CPU, and with it every interrupt, waits for it: a sector
 * erase freezes the board for up to 500 ms. The independent watchdog
 * (100 ms) keeps counting through it, so the erase widens it first and
 * restores it after. Each wait for BSY is bounded all the same, by time
 * (the cycle counter) and by a count of polls (in case the counter does
 * not run, as under QEMU), and ends with HAL_ETIMEOUT.
 *
 * QEMU's netduinoplus2 models no flash controller: its registers read 0
 * (never busy, never an error), writes do nothing and the flash stays as
 * loaded, so every operation fails its read-back check (HAL_FLASH_EVERIFY).
 */
#include "hal_flash.h"

#include <stdbool.h>
#include <string.h>

#include "hal_clock.h"
#include "hal_errors.h"
#include "regs_flash.h"
#include "regs_iwdg.h"

#define FIRST_CHIP_SECTOR 1u
#define STORE_BASE 0x08004000u

/* A poll takes at least one core cycle at 168 MHz at most: the count of
 * polls bounds the wait even with a cycle counter that stands still. */
#define CYCLES_PER_MS 168000u
#define ERASE_TIMEOUT_MS (2u * HAL_FLASH_ERASE_MAX_MS)
#define PROGRAM_TIMEOUT_MS 1u /* a word: 100 us at most */

/* While erasing: prescaler /32 (1 ms a count at the nominal 32 kHz LSI),
 * 1500 counts: 1.0 s even with the fastest LSI (47 kHz), twice the
 * longest erase. */
#define IWDG_ERASE_PR 3u
#define IWDG_ERASE_RLR 1499u
#define IWDG_UPDATE_SPINS 100000u /* PR/RLR updates take 5 LSI periods */

static volatile uint32_t *word_at(uint32_t sector, uint32_t offset)
{
    return (volatile uint32_t *)(uintptr_t)(STORE_BASE + sector * HAL_FLASH_SECTOR_BYTES + offset);
}

static bool in_store(uint32_t sector, uint32_t offset, size_t len)
{
    return sector < HAL_FLASH_SECTORS && offset <= HAL_FLASH_SECTOR_BYTES &&
           len <= HAL_FLASH_SECTOR_BYTES - offset;
}

static int wait_idle(uint32_t timeout_ms)
{
    const uint32_t start = hal_cycles_I();
    const uint32_t limit = timeout_ms * CYCLES_PER_MS;
    for (uint32_t polls = 0u; (FLASH_IF->SR & FLASH_SR_BSY) != 0u; ++polls) {
        if (polls >= limit || hal_cycles_I() - start >= limit) {
            return HAL_ETIMEOUT;
        }
    }
    return HAL_OK;
}

/* The error flags of the operation just ended, cleared. */
static int take_errors(void)
{
    const uint32_t sr = FLASH_IF->SR;
    FLASH_IF->SR = sr & (FLASH_SR_ERRORS | FLASH_SR_EOP);
    if ((sr & FLASH_SR_WRPERR) != 0u) {
        return HAL_FLASH_EPROTECT;
    }
    return (sr & FLASH_SR_ERRORS) != 0u ? HAL_FLASH_EPROGRAM : HAL_OK;
}

static int unlock(void)
{
    if ((FLASH_IF->CR & FLASH_CR_LOCK) != 0u) {
        FLASH_IF->KEYR = FLASH_KEY1;
        FLASH_IF->KEYR = FLASH_KEY2;
    }
    return (FLASH_IF->CR & FLASH_CR_LOCK) != 0u ? HAL_FLASH_ELOCKED : HAL_OK;
}

/* Start an operation: idle, unlocked, no flag left from an earlier one. */
static int begin(void)
{
    int err = wait_idle(PROGRAM_TIMEOUT_MS);
    if (err == HAL_OK) {
        err = unlock();
    }
    if (err == HAL_OK) {
        FLASH_IF->SR = FLASH_SR_ERRORS | FLASH_SR_EOP;
    }
    return err;
}

/* Lock, and drop the data cache's lines: they may hold what the sector
 * read before (RM0090 3.5.2). DCRST works only with the cache off, and
 * is cleared before the cache is enabled again. */
static void end(void)
{
    FLASH_IF->CR = FLASH_CR_LOCK;
    const uint32_t acr = FLASH_IF->ACR & ~FLASH_ACR_DCRST;
    FLASH_IF->ACR = acr & ~FLASH_ACR_DCEN;
    FLASH_IF->ACR = (acr & ~FLASH_ACR_DCEN) | FLASH_ACR_DCRST;
    FLASH_IF->ACR = acr & ~FLASH_ACR_DCEN;
    FLASH_IF->ACR = acr;
}

typedef struct {
    uint32_t pr;
    uint32_t rlr;
} watchdog_setting;

static void iwdg_settle(void)
{
    for (uint32_t spin = 0u;
         (IWDG->SR & (IWDG_SR_PVU | IWDG_SR_RVU)) != 0u && spin < IWDG_UPDATE_SPINS; ++spin) {
    }
}

static void iwdg_set(uint32_t pr, uint32_t rlr)
{
    IWDG->KR = IWDG_KEY_UNLOCK;
    IWDG->PR = pr;
    IWDG->RLR = rlr;
    iwdg_settle();
    IWDG->KR = IWDG_KEY_REFRESH;
}

/* PR and RLR read back valid only once no update is running (RM0090
 * 21.4.3). Writing them does not start a watchdog that is not running. */
static watchdog_setting watchdog_widen(void)
{
    iwdg_settle();
    const watchdog_setting was = {IWDG->PR, IWDG->RLR};
    iwdg_set(IWDG_ERASE_PR, IWDG_ERASE_RLR);
    return was;
}

int hal_flash_erase(uint32_t sector)
{
    if (sector >= HAL_FLASH_SECTORS) {
        return HAL_EINVAL;
    }
    int err = begin();
    if (err == HAL_OK) {
        const watchdog_setting was = watchdog_widen();
        FLASH_IF->CR = FLASH_CR_PSIZE_X32 | FLASH_CR_SER |
                       ((FIRST_CHIP_SECTOR + sector) << FLASH_CR_SNB_SHIFT);
        FLASH_IF->CR |= FLASH_CR_STRT;
        err = wait_idle(ERASE_TIMEOUT_MS);
        iwdg_set(was.pr, was.rlr);
        if (err == HAL_OK) {
            err = take_errors();
        }
    }
    end();
    for (uint32_t at = 0u; err == HAL_OK && at < HAL_FLASH_SECTOR_BYTES; at += 4u) {
        if (*word_at(sector, at) != 0xFFFFFFFFu) {
            err = HAL_FLASH_EVERIFY;
        }
    }
    return err;
}

int hal_flash_program(uint32_t sector, uint32_t offset, const uint8_t *data, size_t len)
{
    if (!in_store(sector, offset, len) || offset % 4u != 0u || len % 4u != 0u) {
        return HAL_EINVAL;
    }
    int err = begin();
    if (err == HAL_OK) {
        FLASH_IF->CR = FLASH_CR_PSIZE_X32 | FLASH_CR_PG;
    }
    for (size_t i = 0u; err == HAL_OK && i < len; i += 4u) {
        uint32_t word;
        memcpy(&word, data + i, sizeof word);
        *word_at(sector, offset + (uint32_t)i) = word;
        /* The write must reach the controller before BSY is read. */
        __asm__ volatile("dsb" ::: "memory");
        err = wait_idle(PROGRAM_TIMEOUT_MS);
        if (err == HAL_OK) {
            err = take_errors();
        }
    }
    end();
    for (size_t i = 0u; err == HAL_OK && i < len; i += 4u) {
        uint32_t word;
        memcpy(&word, data + i, sizeof word);
        if (*word_at(sector, offset + (uint32_t)i) != word) {
            err = HAL_FLASH_EVERIFY;
        }
    }
    return err;
}

int hal_flash_read(uint32_t sector, uint32_t offset, uint8_t *out, size_t len)
{
    if (!in_store(sector, offset, len)) {
        return HAL_EINVAL;
    }
    memcpy(out, (const void *)(uintptr_t)(STORE_BASE + sector * HAL_FLASH_SECTOR_BYTES + offset),
           len);
    return HAL_OK;
}
