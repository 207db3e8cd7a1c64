/* Flash interface (RM0090 section 3.9; the F205's is the same, RM0033
 * section 2.3.7, without OPTCR1, which only the F42x/F43x have). */
#ifndef HAL_STM32F4_REGS_FLASH_H
#define HAL_STM32F4_REGS_FLASH_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    volatile uint32_t ACR;
    volatile uint32_t KEYR;
    volatile uint32_t OPTKEYR;
    volatile uint32_t SR;
    volatile uint32_t CR;
    volatile uint32_t OPTCR;
} flash_regs;
_Static_assert(offsetof(flash_regs, KEYR) == 0x04, "FLASH KEYR");
_Static_assert(offsetof(flash_regs, SR) == 0x0C, "FLASH SR");
_Static_assert(offsetof(flash_regs, CR) == 0x10, "FLASH CR");
_Static_assert(offsetof(flash_regs, OPTCR) == 0x14, "FLASH OPTCR");

#define FLASH_IF ((flash_regs *)0x40023C00u)

#define FLASH_ACR_LATENCY_MASK 0x7u
#define FLASH_ACR_PRFTEN (1u << 8)
#define FLASH_ACR_ICEN (1u << 9)
#define FLASH_ACR_DCEN (1u << 10)
#define FLASH_ACR_DCRST (1u << 12) /* write only while DCEN is 0 */

/* KEYR takes these two in order; any other write locks CR until reset. */
#define FLASH_KEY1 0x45670123u
#define FLASH_KEY2 0xCDEF89ABu

#define FLASH_SR_EOP (1u << 0)
#define FLASH_SR_OPERR (1u << 1)
#define FLASH_SR_WRPERR (1u << 4)
#define FLASH_SR_PGAERR (1u << 5)
#define FLASH_SR_PGPERR (1u << 6)
#define FLASH_SR_PGSERR (1u << 7)
#define FLASH_SR_BSY (1u << 16)
/* The flags a write of 1 clears. */
#define FLASH_SR_ERRORS \
    (FLASH_SR_OPERR | FLASH_SR_WRPERR | FLASH_SR_PGAERR | FLASH_SR_PGPERR | FLASH_SR_PGSERR)

#define FLASH_CR_PG (1u << 0)
#define FLASH_CR_SER (1u << 1)
#define FLASH_CR_SNB_SHIFT 3u /* 4 bits: sectors 0..11 */
#define FLASH_CR_PSIZE_X32 (2u << 8) /* 32-bit parallelism: VDD 2.7..3.6 V */
#define FLASH_CR_STRT (1u << 16)
#define FLASH_CR_LOCK (1u << 31)

#endif
