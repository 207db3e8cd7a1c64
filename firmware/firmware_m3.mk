# The fixed-point application (firmware/fixed/app_q.h) for cores without an
# FPU, and what its board image (boards/netduino2-f205, built by the one
# image rule of firmware/firmware.mk: build/fw-m3/roll-m3.elf) adds:
#
#   make firmware-m3   build/fw-m3/roll-m3.elf, .bin, .map: no heap, the
#                      stack bound, and no soft-float routine reachable
#                      from the control tick's interrupt (or the UART's)
#   make size-m3       its flash and RAM
#
# Soft float (-mfloat-abi=soft) is linked for the main loop only: command
# parsing and the parameter conversion at load.

# The fixed-point model and the float code it shares (validation, presets);
# the application.
FW_M3_MODEL_SRCS := $(wildcard model/fixed/*.c) model/params.c model/effect_table.c model/rmath.c
FW_M3_APP_SRCS := $(wildcard firmware/fixed/app_q*.c) firmware/fixed/tracker_q.c \
    firmware/fixed/servo_q.c firmware/fixed/q_to_f32.c firmware/encoder.c firmware/release.c \
    firmware/commands.c model/param_keys.c firmware/text_out.c firmware/reply.c \
    firmware/command_input.c firmware/command_loop.c firmware/command_staging.c \
    firmware/tick_watch.c firmware/param_block.c firmware/param_store.c \
    firmware/param_store_text.c $(FW_CODEC_SRCS)

# What a board image of it links besides its board's sources, its flags,
# and the check its link adds (firmware/firmware.mk): no soft-float routine
# reachable from the tick's interrupt or the UART's, the tick reaching the
# application through hal_tick's handler pointer (FW_INDIRECT; the other
# indirect branch of the tick interrupt, to the weak board_tick_begin_T,
# is not taken on the board: undefined, 0).
fw_app_q_SRCS := firmware/fixed/main_m3.c $(FW_M3_APP_SRCS) $(FW_M3_MODEL_SRCS)
fw_app_q_CFLAGS := -DMODEL_Q_DELAY_CAPACITY=512u
fw_app_q_CHECK_DEPS := bench/fixed/softfloat-calls.sh
# $(call fw_app_q_CHECK,BOARD): the shell command, run on $@ after the link.
fw_app_q_CHECK = bench/fixed/softfloat-calls.sh -i $(call fw_indirect,$(1)) $@ $($(1)_TICK_IRQ) \
    $($(1)_UART_IRQ) >$(@:.elf=.softfloat) 2>&1 || { echo "$@: the interrupts reach soft float:"; \
    cat $(@:.elf=.softfloat); rm -f $@; exit 1; }; \
    echo "$@: no soft-float routine reachable from $($(1)_TICK_IRQ) (the tick) or $($(1)_UART_IRQ)"

FW_M3_BOARD := netduino2-f205
FW_M3_ELF := $($(FW_M3_BOARD)_ELF)
FW_M3_DIR := $(patsubst %/,%,$(dir $(FW_M3_ELF)))

.PHONY: firmware-m3 size-m3
firmware-m3: $(FW_M3_ELF) $(FW_M3_ELF:.elf=.bin)

size-m3: $(FW_M3_ELF)
	$(CROSS_SIZE) $<
	@$(call fw_size_line,$<,$(FW_M3_BOARD))
