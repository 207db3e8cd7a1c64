/*
 * What every Cortex-M vector table has (ARMv7-M ARM B1.5.2): the initial
 * stack pointer, Reset_Handler and the system exceptions in slots 0..15.
 * A chip's table (hal/stm32f4/startup.c, hal/stm32f2/startup.c) starts
 * with CORTEX_M_SYSTEM_VECTORS and adds its device interrupts; the file
 * defines Reset_Handler and Default_Handler (an alias's target must be in
 * the same file) and writes CORTEX_M_SYSTEM_HANDLERS, which makes every
 * system handler but HardFault's (c_runtime.c) a weak alias of
 * Default_Handler: a driver provides one by defining the name.
 */
#ifndef HAL_CORTEX_M_VECTORS_H
#define HAL_CORTEX_M_VECTORS_H

#include <stdint.h>

#include "c_runtime.h"

typedef void (*vector)(void);

extern uint32_t _estack;

void Reset_Handler(void);
/* Servo off, then halt (HAL_HALT_UNEXPECTED_IRQ): an interrupt or
 * exception nobody handles. Context: that exception. */
void Default_Handler(void);

#define WEAK_HANDLER(name) void name(void) __attribute__((weak, alias("Default_Handler")))

#define CORTEX_M_SYSTEM_HANDLERS                                                                   \
    WEAK_HANDLER(NMI_Handler);                                                                     \
    WEAK_HANDLER(MemManage_Handler);                                                               \
    WEAK_HANDLER(BusFault_Handler);                                                                \
    WEAK_HANDLER(UsageFault_Handler);                                                              \
    WEAK_HANDLER(SVC_Handler);                                                                     \
    WEAK_HANDLER(DebugMon_Handler);                                                                \
    WEAK_HANDLER(PendSV_Handler);                                                                  \
    WEAK_HANDLER(SysTick_Handler)

#define CORTEX_M_SYSTEM_VECTORS                                                                    \
    [0] = (vector)(uintptr_t)&_estack, [1] = Reset_Handler, [2] = NMI_Handler,                     \
    [3] = HardFault_Handler, [4] = MemManage_Handler, [5] = BusFault_Handler,                      \
    [6] = UsageFault_Handler, [11] = SVC_Handler, [12] = DebugMon_Handler,                         \
    [14] = PendSV_Handler, [15] = SysTick_Handler

#endif
