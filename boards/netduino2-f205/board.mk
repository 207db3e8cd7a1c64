# An STM32F205RG board (Cortex-M3, no FPU; QEMU models one as netduino2):
# the F405 board's pins and peripherals (TIM, USART, GPIO, IWDG, NVIC, RCC:
# the stm32f4 drivers) with the F2's clock plan and vector table
# (hal/stm32f2/); 1 MB flash, 128 KB SRAM, no CCM. It runs the fixed-point
# application (firmware/firmware_m3.mk): build/fw-m3/roll-m3.elf.
b := netduino2-f205
BOARDS += $(b)
$(b)_APP := q
$(b)_ELF := build/fw-m3/roll-m3.elf
# The drivers (hal/NAME_CHIP/): the F2 has the F4's peripherals.
$(b)_CHIP := stm32f4
$(b)_CPU := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
# 8 words and the alignment word: no FPU context.
$(b)_EXCEPTION_FRAME := 36
$(b)_SRCS := hal/stm32f2/startup.c hal/stm32f2/clock.c \
    $(filter-out hal/cortex-m/stack.c,$(CORTEX_M_SRCS)) $(STM32F4_DRIVER_SRCS)
$(b)_LDSCRIPT := boards/$(b)/link.ld
$(b)_TICK_IRQ := TIM5_IRQHandler
$(b)_UART_IRQ := USART1_IRQHandler
# Flash and SRAM: link.ld lays them out (__board_flash_bytes, __board_ram_bytes).
$(b)_FLASH_BYTES := 1048576
$(b)_RAM_BYTES := 131072
$(b)_FLASH_ADDRESS := 0x08000000
$(b)_OPENOCD_TARGET := target/stm32f2x.cfg
$(b)_QEMU_MACHINE := netduino2
