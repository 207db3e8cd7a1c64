/* Critical sections by PRIMASK: masks every interrupt of configurable
 * priority (all of them here; HardFault and NMI stay live). */
#include "hal_critical.h"

uint32_t hal_critical_enter_I(void)
{
    uint32_t primask;
    __asm volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
    return primask;
}

void hal_critical_exit_I(uint32_t saved)
{
    __asm volatile("msr primask, %0" ::"r"(saved) : "memory");
}
