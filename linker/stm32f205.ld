/*
 * STM32F205xG memory map (RM0033 section 2.3): 1 MB flash at 0x08000000,
 * 128 KB SRAM at 0x20000000 (SRAM1 112 KB and SRAM2 16 KB, contiguous),
 * no CCM RAM - the difference from linker/stm32f405.ld, whose layout this
 * follows: the stack at the bottom of SRAM (an overflow faults at once
 * instead of overwriting variables), its size one symbol, _stack_size,
 * for the stack-depth check; no heap (firmware/firmware_m3.mk checks the
 * map file).
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
    SRAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

_stack_size = DEFINED(_stack_size) ? _stack_size : 8K;

ENTRY(Reset_Handler)

SECTIONS
{
    .isr_vector ORIGIN(FLASH) :
    {
        KEEP(*(.isr_vector))
    } > FLASH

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

ASSERT(_ebss <= ORIGIN(SRAM) + LENGTH(SRAM), ".data + .bss + stack exceed SRAM")
