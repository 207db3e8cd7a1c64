/*
 * The board's parameter storage: HAL_FLASH_SECTORS sectors of NOR flash
 * that the image never uses for code (boards/netduinoplus2-f405/link.ld), addressed by
 * their index here (0, 1) and a byte offset inside. NOR rules: an erase
 * sets every byte of a sector to 0xFF; programming only clears bits, so a
 * word written twice without an erase keeps the AND of both (a 1 over a 0
 * has no effect, and the read-back check reports it).
 *
 * Implemented by hal/stm32f4/flash.c (the chip's controller, RM0090 3.5)
 * and hal/host/flash_fake.c (a NOR model with power cuts, for tests).
 * Errors are the negative codes below or HAL_EINVAL / HAL_ETIMEOUT
 * (hal_errors.h). Context: main loop only, never an interrupt: on the
 * board an erase stalls every fetch from flash, interrupts included, for
 * up to HAL_FLASH_ERASE_MAX_MS (docs/firmware.md, "Parameters in flash").
 */
#ifndef HAL_FLASH_H
#define HAL_FLASH_H

#include <stddef.h>
#include <stdint.h>

#define HAL_FLASH_SECTORS 2u
#define HAL_FLASH_SECTOR_BYTES 16384u
/* Erase time of a 16 KB sector at x32 parallelism: 250 ms typical, 500 ms
 * at most (DS8626 table 40); a word takes 16 us, at most 100 us. */
#define HAL_FLASH_ERASE_MAX_MS 500u

enum hal_flash_error {
    HAL_FLASH_ELOCKED = -16,  /* the controller stayed locked after the key sequence */
    HAL_FLASH_EPROTECT = -17, /* WRPERR: the sector is write-protected (option bytes) */
    HAL_FLASH_EPROGRAM = -18, /* PGSERR, PGPERR, PGAERR or OPERR: the controller refused */
    HAL_FLASH_EVERIFY = -19,  /* reported done, but the memory reads otherwise (QEMU models
                                 no flash controller; a 1 written over a 0) */
    HAL_FLASH_EPOWER = -20,   /* the host fake's power cut: nothing more reaches the flash */
};

/* Erase sector (0 .. HAL_FLASH_SECTORS-1) to 0xFF and check that it reads
 * so. Blocks up to HAL_FLASH_ERASE_MAX_MS; the board's watchdog is widened
 * for that time and restored after. */
int hal_flash_erase(uint32_t sector);

/* Program len bytes (a multiple of 4) at offset (a multiple of 4) of
 * sector, as 32-bit words, little-endian, then check that they read back.
 * About 16 us a word. */
int hal_flash_program(uint32_t sector, uint32_t offset, const uint8_t *data, size_t len);

/* Copy len bytes from offset of sector. */
int hal_flash_read(uint32_t sector, uint32_t offset, uint8_t *out, size_t len);

#endif
