/*
 * Cortex-M core registers used by the board HAL (ARMv7-M ARM, B3.2 and
 * C1.8; Cortex-M4 TRM): SCB, NVIC, DWT, CoreDebug, FPU access control.
 * Overlays are checked against the architecture's offsets at build time.
 */
#ifndef HAL_CORTEX_M_REGS_CORE_H
#define HAL_CORTEX_M_REGS_CORE_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    volatile uint32_t CPUID;
    volatile uint32_t ICSR;
    volatile uint32_t VTOR;
    volatile uint32_t AIRCR;
    volatile uint32_t SCR;
    volatile uint32_t CCR;
    volatile uint8_t SHPR[12]; /* priority of system handlers 4..15 */
    volatile uint32_t SHCSR;
    volatile uint32_t CFSR;
    volatile uint32_t HFSR;
    volatile uint32_t DFSR;
    volatile uint32_t MMFAR;
    volatile uint32_t BFAR;
    volatile uint32_t AFSR;
    uint32_t reserved0[18];
    volatile uint32_t CPACR;
} scb_regs;
_Static_assert(offsetof(scb_regs, AIRCR) == 0x0C, "SCB AIRCR");
_Static_assert(offsetof(scb_regs, SHPR) == 0x18, "SCB SHPR");
_Static_assert(offsetof(scb_regs, CFSR) == 0x28, "SCB CFSR");
_Static_assert(offsetof(scb_regs, CPACR) == 0x88, "SCB CPACR");

typedef struct {
    volatile uint32_t ISER[8];
    uint32_t reserved0[24];
    volatile uint32_t ICER[8];
    uint32_t reserved1[24];
    volatile uint32_t ISPR[8];
    uint32_t reserved2[24];
    volatile uint32_t ICPR[8];
    uint32_t reserved3[24];
    volatile uint32_t IABR[8];
    uint32_t reserved4[56];
    volatile uint8_t IP[240];
} nvic_regs;
_Static_assert(offsetof(nvic_regs, ICER) == 0x080, "NVIC ICER");
_Static_assert(offsetof(nvic_regs, ICPR) == 0x180, "NVIC ICPR");
_Static_assert(offsetof(nvic_regs, IP) == 0x300, "NVIC IP");

typedef struct {
    volatile uint32_t CTRL;
    volatile uint32_t CYCCNT;
} dwt_regs;
_Static_assert(offsetof(dwt_regs, CYCCNT) == 0x04, "DWT CYCCNT");

typedef struct {
    volatile uint32_t DHCSR;
    volatile uint32_t DCRSR;
    volatile uint32_t DCRDR;
    volatile uint32_t DEMCR;
} coredebug_regs;
_Static_assert(offsetof(coredebug_regs, DEMCR) == 0x0C, "CoreDebug DEMCR");

#define SCB ((scb_regs *)0xE000ED00u)
#define NVIC ((nvic_regs *)0xE000E100u)
#define DWT ((dwt_regs *)0xE0001000u)
#define COREDEBUG ((coredebug_regs *)0xE000EDF0u)

#define SCB_ICSR_PENDSVSET (1u << 28)
#define SCB_AIRCR_VECTKEY (0x05FAu << 16)
#define SCB_AIRCR_SYSRESETREQ (1u << 2)
#define SCB_CPACR_CP10_CP11_FULL (0xFu << 20)
#define SCB_SHPR_INDEX_PENDSV 10u /* handler 14 */
#define DWT_CTRL_CYCCNTENA (1u << 0)
#define COREDEBUG_DEMCR_TRCENA (1u << 24)

#endif
