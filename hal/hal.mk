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
