/*
 * What the vector tables of this family's chips share: the C run time's
 * start and the hard fault. The STM32F405's table (hal/stm32f4/startup.c) and
 * the STM32F205's (hal/stm32f2/startup.c) each have their own
 * Reset_Handler, which readies the core as that chip needs (the F405: the
 * FPU, the stack paint) and then runs c_runtime_start, and their own
 * Default_Handler, the target of their weak aliases.
 */
#ifndef HAL_CORTEX_M_C_RUNTIME_H
#define HAL_CORTEX_M_C_RUNTIME_H

#include <stdint.h>

#include "hal_halt.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss;

int main(void);

/* Copy .data from flash, zero .bss, run main; a main that returns halts
 * the board (HAL_HALT_RETURNED). Inlined into each Reset_Handler, so that
 * it runs in that handler's frame and under its target attributes (the
 * F405's is integer-only until the FPU is on). Context: reset. */
__attribute__((always_inline, noreturn)) static inline void c_runtime_start(void)
{
    const uint32_t *src = &_sidata;
    /* The linker symbols bound one region each: comparing them is the point. */
    /* cppcheck-suppress comparePointers */
    for (uint32_t *dst = &_sdata; dst < &_edata;) {
        *dst++ = *src++;
    }
    /* cppcheck-suppress comparePointers */
    for (uint32_t *dst = &_sbss; dst < &_ebss;) {
        *dst++ = 0;
    }
    (void)main();
    hal_halt_I(HAL_HALT_RETURNED);
}

/* Servo off, then halt (HAL_HALT_FAULT). Context: the hard fault. */
void HardFault_Handler(void);

#endif
