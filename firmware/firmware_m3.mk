# The FPU-less board image, beside the M4F's (firmware/firmware.mk): an
# STM32F205 (Cortex-M3, no FPU), the fixed-point application
# (firmware/fixed/app_q.h) on the F4 drivers whose registers the F2 shares
# (TIM, USART, GPIO, IWDG, NVIC, RCC: hal/stm32f4/clock.c) with the F2's
# own clock plan and vector table (hal/stm32f2/) and memory map
# (linker/stm32f205.ld).
#
#   make firmware-m3   build/fw-m3/roll-m3.elf, .bin, .map: no heap, the
#                      stack bound, and no soft-float routine reachable
#                      from the control tick's interrupt (or the UART's)
#   make size-m3       its flash and RAM
#
# Soft float (-mfloat-abi=soft) is linked for the main loop only: command
# parsing and the parameter conversion at load.

FW_M3_ARCH := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
FW_M3_CFLAGS := $(FW_BASE_CFLAGS) $(FW_M3_ARCH) -DMODEL_Q_DELAY_CAPACITY=512u
FW_M3_LDSCRIPT := linker/stm32f205.ld
FW_M3_LDFLAGS := $(FW_M3_ARCH) -T $(FW_M3_LDSCRIPT) -nostartfiles --specs=nano.specs -Wl,--gc-sections
FW_M3_DIR := build/fw-m3
FW_M3_ELF := $(FW_M3_DIR)/roll-m3.elf

# The fixed-point model and the float code it shares (validation, presets);
# the application; the chip.
FW_M3_MODEL_SRCS := $(wildcard model/fixed/*.c) model/params.c model/effect_table.c model/rmath.c
FW_M3_APP_SRCS := $(wildcard firmware/fixed/app_q*.c) firmware/fixed/tracker_q.c \
    firmware/fixed/estimator_q.c firmware/fixed/rk4_q.c firmware/fixed/shadow_q.c \
    firmware/fixed/predictor_q.c firmware/tick_ring.c \
    firmware/fixed/servo_q.c firmware/fixed/q_to_f32.c firmware/encoder.c \
    firmware/release.c \
    firmware/commands.c model/param_keys.c firmware/text_out.c firmware/reply.c \
    firmware/command_input.c firmware/command_loop.c firmware/command_staging.c \
    firmware/tick_watch.c \
    firmware/telemetry.c firmware/cobs.c firmware/crc32.c firmware/param_block.c \
    firmware/param_store.c firmware/param_store_text.c
FW_M3_BOARD_SRCS := hal/stm32f2/startup.c hal/stm32f2/clock.c firmware/fixed/main_m3.c \
    $(addprefix hal/stm32f4/,board_pins.c c_runtime.c clock.c critical.c encoder.c flash.c halt.c servo.c \
    tick.c uart.c watchdog.c)
FW_M3_SRCS := $(FW_M3_BOARD_SRCS) $(FW_M3_APP_SRCS) $(FW_M3_MODEL_SRCS)
FW_M3_OBJS := $(patsubst %.c,$(FW_M3_DIR)/obj/%.o,$(FW_M3_SRCS))

# The tick reaches the application through hal_tick's handler pointer:
# FW_INDIRECT (firmware.mk) declares it, for the stack bound and the
# soft-float walk alike (the other indirect branch of TIM5_IRQHandler, to
# the weak board_tick_begin_I, is not taken on the board: undefined, 0).

$(FW_M3_DIR)/obj/%.o: %.c firmware/firmware_m3.mk
	@mkdir -p $(@D)
	$(FW_CC) $(FW_M3_CFLAGS) $(FW_INCLUDES) -c $< -o $@

$(FW_M3_ELF): $(FW_M3_OBJS) $(FW_M3_LDSCRIPT) $(STACK_DEPTH) bench/fixed/softfloat-calls.sh
	$(FW_CC) $(FW_M3_LDFLAGS) -Wl,-Map=$(@:.elf=.map) -o $@ $(FW_M3_OBJS) -lm
	@$(call fw_refuse_heap,$@)
	@tools/stack-depth.sh -f 36 -i '$(FW_INDIRECT)' -s hal_servo_off_I $@ $(FW_M3_OBJS:.o=.su) \
	    >$(@:.elf=.stack) || { cat $(@:.elf=.stack); rm -f $@; exit 1; }; \
	echo "$@: stack $$(tail -n 1 $(@:.elf=.stack))"
	@bench/fixed/softfloat-calls.sh -i $(FW_INDIRECT) $@ TIM5_IRQHandler USART1_IRQHandler \
	    >$(@:.elf=.softfloat) 2>&1 || { echo "$@: the interrupts reach soft float:"; \
	    cat $(@:.elf=.softfloat); rm -f $@; exit 1; }; \
	echo "$@: no soft-float routine reachable from TIM5_IRQHandler (the tick) or USART1_IRQHandler"

$(FW_M3_DIR)/roll-m3.bin: $(FW_M3_ELF)
	$(FW_OBJCOPY) -O binary --gap-fill 0xFF $< $@

.PHONY: firmware-m3 size-m3
firmware-m3: $(FW_M3_ELF) $(FW_M3_DIR)/roll-m3.bin

# Flash and RAM as make size counts them (firmware.mk's fw_size_line).
size-m3: $(FW_M3_ELF)
	$(FW_SIZE) $<
	@$(call fw_size_line,$<)

# The emulated twin of the M3 board (the M4F's roll-replay.elf, firmware.mk):
# the same application and F2 drivers, the encoder and the halt replaced by
# hal/replay/ (a rig log and recorded commands through semihosting), for
# QEMU's netduino2, whose timers count at 1 GHz whatever the RCC says.
# tests/qemu-test.sh compares its telemetry with build/host/fw_replay_q.
FW_M3_REPLAY_ELF := $(FW_M3_DIR)/roll-m3-replay.elf
FW_M3_REPLAY_SRCS := $(filter-out hal/stm32f4/encoder.c hal/stm32f4/halt.c,$(FW_M3_BOARD_SRCS)) \
    hal/stm32f4/stack.c $(wildcard hal/replay/*.c) $(FW_M3_APP_SRCS) $(FW_M3_MODEL_SRCS)
FW_M3_REPLAY_OBJS := $(patsubst %.c,$(FW_M3_DIR)/replay-obj/%.o,$(FW_M3_REPLAY_SRCS))

$(FW_M3_DIR)/replay-obj/%.o: %.c firmware/firmware_m3.mk
	@mkdir -p $(@D)
	$(FW_CC) $(FW_M3_CFLAGS) $(FW_INCLUDES) -Ihal/replay -DSTM32_EMULATED_TIMER_HZ=1000000000u \
	    -c $< -o $@

$(FW_M3_REPLAY_ELF): $(FW_M3_REPLAY_OBJS) $(FW_M3_LDSCRIPT)
	$(FW_CC) $(FW_M3_LDFLAGS) -Wl,-Map=$(@:.elf=.map) -o $@ $(FW_M3_REPLAY_OBJS) -lm
	@$(call fw_refuse_heap,$@)

# The host twin: hal/host/fw_replay.c on the fixed-point application
# (HAL_HOST_SRCS and HOST_IO_SRCS come from fragments read later: the
# objects are expanded a second time).
FW_REPLAY_Q_SRCS = $(FW_M3_APP_SRCS) $(FW_M3_MODEL_SRCS) $(HAL_HOST_SRCS) host-sim/riglog.c \
    $(HOST_IO_SRCS)
define fw_replay_q_rules
build/$(1)/obj-q/hal/host/fw_replay.o: hal/host/fw_replay.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_CFLAGS) $$(VARIANT_FLAGS) $$(INCLUDES) -DFW_REPLAY_Q -c $$< -o $$@
build/$(1)/fw_replay_q: build/$(1)/obj-q/hal/host/fw_replay.o \
    $$$$(call objs,$(1),$$$$(FW_REPLAY_Q_SRCS))
	@mkdir -p $$(@D)
	$$(CC) $$(VARIANT_FLAGS) -o $$@ $$^ $$(LDLIBS)
endef
$(foreach v,$(VARIANTS),$(eval $(call fw_replay_q_rules,$(v))))

# qemu-test runs the M3 twin too (tests/qemu-test.sh).
qemu-test: $(FW_M3_REPLAY_ELF) build/host/fw_replay_q
ifneq ($(and $(shell command -v $(FW_CC) 2>/dev/null),$(shell command -v qemu-system-arm 2>/dev/null)),)
TEST_EXTRA_DEPS += $(FW_M3_REPLAY_ELF) build/host/fw_replay_q
endif
