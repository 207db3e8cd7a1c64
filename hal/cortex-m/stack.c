/* Stack high-water mark: the stack grows down from _estack towards
 * _sstack; reset painted it (hal/stm32f4/startup.c), so the lowest word that
 * lost the paint is the deepest the stack has been. */
#include "stack_paint.h"

extern uint32_t _sstack, _estack;

uint32_t board_stack_used_I(void)
{
    const uint32_t *p = &_sstack;
    /* _sstack and _estack bound the one stack region (linker script). */
    /* cppcheck-suppress comparePointers */
    while (p < &_estack && *p == BOARD_STACK_PAINT) {
        ++p;
    }
    return (uint32_t)((uintptr_t)&_estack - (uintptr_t)p);
}

uint32_t board_stack_size_I(void)
{
    return (uint32_t)((uintptr_t)&_estack - (uintptr_t)&_sstack);
}
