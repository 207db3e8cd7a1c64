/* The stack's high-water mark: reset paints the free stack (the chip's
 * Reset_Handler, e.g. hal/stm32f4/startup.c) with BOARD_STACK_PAINT; the
 * deepest word no longer holding it marks how much stack the run has used
 * (hal/cortex-m/stack.c, the linker script's _sstack and _estack). */
#ifndef HAL_CORTEX_M_STACK_PAINT_H
#define HAL_CORTEX_M_STACK_PAINT_H

#include <stdint.h>

#define BOARD_STACK_PAINT 0x5AC4D3E1u

/* Bytes of the stack region (the board's link.ld, _stack_size) written
 * since reset, and the region's size. Context: any (I). */
uint32_t board_stack_used_I(void);
uint32_t board_stack_size_I(void);

#endif
