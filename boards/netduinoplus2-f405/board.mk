# Netduino Plus 2: STM32F405RG (Cortex-M4F), 1 MB flash, 128 KB SRAM (and
# 64 KB CCM), an 8 MHz crystal; QEMU models it as netduinoplus2. Pins and
# timers: board.h; memory map: link.ld. It runs the float application
# (firmware/fwapp.mk): build/fw/roll.elf (firmware/firmware.mk).
b := netduinoplus2-f405
BOARDS += $(b)
$(b)_APP := float
$(b)_ELF := build/fw/roll.elf
$(b)_CHIP := stm32f4
$(b)_CPU := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
# The exception frame of a nested handler (tools/stack-depth.sh -f): 26
# words with the FPU context and the alignment word.
$(b)_EXCEPTION_FRAME := 108
$(b)_SRCS := $(CORTEX_M_SRCS) hal/stm32f4/startup.c hal/stm32f4/clock_f405.c $(STM32F4_DRIVER_SRCS)
$(b)_LDSCRIPT := boards/$(b)/link.ld
# The control tick's interrupt (hal/stm32f4/tick.c on board.h's TIM5) and the UART's.
$(b)_TICK_IRQ := TIM5_IRQHandler
$(b)_UART_IRQ := USART1_IRQHandler
# Flash and SRAM: link.ld lays them out (__board_flash_bytes, __board_ram_bytes).
$(b)_FLASH_BYTES := 1048576
$(b)_RAM_BYTES := 131072
$(b)_FLASH_ADDRESS := 0x08000000
$(b)_OPENOCD_TARGET := target/stm32f4x.cfg
$(b)_QEMU_MACHINE := netduinoplus2
