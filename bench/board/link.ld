/* Bench image for QEMU netduinoplus2 (STM32F405): 1 MiB flash, 128 KiB SRAM.
 * Only for counting instructions; the firmware has its own linker script. */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x08000000, LENGTH = 1024K
    RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 128K
}

ENTRY(bench_reset)

SECTIONS
{
    .text : {
        KEEP(*(.vectors))
        *(.text*)
        *(.rodata*)
        . = ALIGN(4);
    } > FLASH

    .data : {
        _data_start = .;
        *(.data*)
        . = ALIGN(4);
        _data_end = .;
    } > RAM AT > FLASH
    _data_load = LOADADDR(.data);

    .bss (NOLOAD) : {
        _bss_start = .;
        *(.bss*)
        *(COMMON)
        . = ALIGN(4);
        _bss_end = .;
    } > RAM

    /* The stack grows down from the top of SRAM; the bench paints it to
     * measure the high-water mark. */
    _stack_top = ORIGIN(RAM) + LENGTH(RAM);
    _stack_limit = _bss_end;
}
