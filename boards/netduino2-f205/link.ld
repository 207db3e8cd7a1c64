/*
 * STM32F205xG memory map (RM0033 section 2.3): 1 MB flash at 0x08000000,
 * 128 KB SRAM at 0x20000000 (SRAM1 112 KB and SRAM2 16 KB, contiguous),
 * no CCM RAM - the difference from the F405 board's link.ld, whose layout this
 * follows: the stack at the bottom of SRAM (an overflow faults at once
 * instead of overwriting variables), its size one symbol, _stack_size,
 * for the stack-depth check; no heap (firmware/firmware_m3.mk checks the
 * map file). Flash as on the F405: the vectors, the two parameter
 * sectors, the code. The sizes are the board's (board.mk, given to the
 * linker as __board_flash_bytes and __board_ram_bytes).
 */
MEMORY
{
    /* Sector 0 (16 KB) holds the vector table alone: the core fetches it
     * from 0x08000000. Sectors 1 and 2 (16 KB each) are the parameter
     * store (hal/stm32f4/flash.c erases them by number; the F2's flash
     * interface has the F4's registers and sector map, RM0033 2.3.3 and
     * 3.5; nothing is linked there). The code starts at sector 3. */
    VECTORS (rx) : ORIGIN = 0x08000000, LENGTH = 16K
    PARAMS (r)   : ORIGIN = 0x08004000, LENGTH = 32K
    FLASH (rx)   : ORIGIN = 0x0800C000, LENGTH = __board_flash_bytes - 48K
    SRAM  (rwx)  : ORIGIN = 0x20000000, LENGTH = __board_ram_bytes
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

    /DISCARD/ :
    {
        *(.init) *(.fini) *(.init_array*) *(.fini_array*) *(.preinit_array*)
    }
}

ASSERT(ORIGIN(PARAMS) == 0x08004000 && LENGTH(PARAMS) == 2 * 16K,
       "hal/stm32f4/flash.c erases sectors 1 and 2 as the parameter store")
ASSERT(_ebss <= ORIGIN(SRAM) + LENGTH(SRAM), ".data + .bss + stack exceed SRAM")
