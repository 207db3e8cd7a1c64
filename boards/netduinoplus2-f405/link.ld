/*
 * STM32F405xG memory map (RM0090 section 2.3, datasheet DS8626 "Memory map").
 *
 * The stack sits at the bottom of SRAM, below .data and .bss: an overflow
 * runs into the reserved space under 0x20000000 and bus-faults at once
 * instead of silently overwriting variables. Its size is one symbol,
 * _stack_size, which the stack-depth check compares against the -fstack-usage
 * report. CCM RAM is declared but nothing is placed there by default: the
 * emulator, DMA and the debugger's view of SRAM must see every variable, and
 * CCM is invisible to DMA. No heap: there is no .heap section and the image
 * must link neither malloc nor _sbrk (firmware.mk checks the map file).
 * Flash: the vectors, the two parameter sectors, the code (MEMORY below).
 * The sizes are the board's (board.mk, given to the linker as
 * __board_flash_bytes and __board_ram_bytes).
 */
MEMORY
{
    /* Sector 0 (16 KB) holds the vector table alone: the core fetches it
     * from 0x08000000. Sectors 1 and 2 (16 KB each) are the parameter
     * store (hal/stm32f4/flash.c erases them by number; nothing is linked
     * there). The code starts at sector 3. RM0090 table 5. */
    VECTORS (rx) : ORIGIN = 0x08000000, LENGTH = 16K
    PARAMS (r)   : ORIGIN = 0x08004000, LENGTH = 32K
    FLASH (rx)   : ORIGIN = 0x0800C000, LENGTH = __board_flash_bytes - 48K
    SRAM  (rwx) : ORIGIN = 0x20000000, LENGTH = __board_ram_bytes
    CCM   (rw)  : ORIGIN = 0x10000000, LENGTH = 64K
}

_stack_size = DEFINED(_stack_size) ? _stack_size : 8K;

ENTRY(Reset_Handler)

SECTIONS
{
    .isr_vector ORIGIN(VECTORS) :
    {
        KEEP(*(.isr_vector))
    } > VECTORS

    /* PARAMS gets no output section: a loader (QEMU's, a debugger's)
     * would zero-fill one, and programming the image must leave the saved
     * set alone. */

    .text :
    {
        . = ALIGN(4);
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx :
    {
        *(.ARM.exidx .ARM.exidx.* .gnu.linkonce.armexidx.*)
    } > FLASH

    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        _sstack = .;
        . = . + _stack_size;
        . = ALIGN(8);
        _estack = .;
    } > SRAM

    .data :
    {
        . = ALIGN(4);
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > SRAM AT > FLASH
    _sidata = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        _sbss = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > SRAM AT > SRAM

    /* Neither copied nor zeroed by startup: what a system reset keeps
     * (the restart count, hal/stm32f4/reset.c). */
    .noinit (NOLOAD) :
    {
        . = ALIGN(4);
        *(.noinit .noinit.*)
        . = ALIGN(4);
        _enoinit = .;
    } > SRAM

    /* Only code that opts in with __attribute__((section(".ccm"))) and
     * initialises its own data lands here; nothing does today. */
    .ccm (NOLOAD) :
    {
        *(.ccm .ccm.*)
    } > CCM

    /DISCARD/ :
    {
        *(.init) *(.fini) *(.init_array*) *(.fini_array*) *(.preinit_array*)
    }
}

ASSERT(ORIGIN(PARAMS) == 0x08004000 && LENGTH(PARAMS) == 2 * 16K,
       "hal/stm32f4/flash.c erases sectors 1 and 2 as the parameter store")
ASSERT(_estack <= ORIGIN(SRAM) + LENGTH(SRAM), "stack does not fit SRAM")
ASSERT(_enoinit <= ORIGIN(SRAM) + LENGTH(SRAM), ".data + .bss + .noinit + stack exceed SRAM")
