# The chip boundary's implementations (hal/*.h is the contract):
#   CORTEX_M_SRCS        the core: critical sections, halt, stack paint, C run time
#   STM32F4_DRIVER_SRCS  the STM32F4 drivers (the STM32F2 shares their registers);
#                        a chip's vector table and clock plan come with its board
#   HAL_HOST_SRCS        the fakes for host tests and fw_replay
#   HAL_REPLAY_SRCS      the emulated board fed from a rig log (QEMU)
CORTEX_M_SRCS := $(addprefix hal/cortex-m/,c_runtime.c critical.c halt.c stack.c)
STM32F4_DRIVER_SRCS := $(addprefix hal/stm32f4/,board_pins.c clock.c encoder.c flash.c rcc.c reset.c \
    reset_count.c servo.c tick.c uart.c watchdog.c)
HAL_HOST_SRCS := hal/host/hal_fake.c hal/host/flash_fake.c
HAL_REPLAY_SRCS := $(wildcard hal/replay/*.c)

# $(call chip_flags,BOARD): what the core's, the chip's and the board's
# sources compile with (cross_compile's CHIP_INCLUDES): their headers, and
# the interrupt handlers' names for the drivers (board.h), from BOARD's
# board.mk (NAME_CHIP, _TICK_IRQ, _UART_IRQ).
chip_flags = -Ihal/cortex-m -Ihal/$($(1)_CHIP) -Iboards/$(1) -DBOARD_TICK_HANDLER=$($(1)_TICK_IRQ) \
    -DBOARD_UART_HANDLER=$($(1)_UART_IRQ)
