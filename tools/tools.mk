# Host helpers of qemu-test (tests/qemu-test.sh): the replay log writer,
# the telemetry comparison, and fw_replay, the float application on a rig
# log through the fake HAL (docs/control-app.md), the host build of the
# firmware on the same log.
HOST_PROGRAMS += replaylog tlm_compare fw_replay
fw_replay_SRCS += tools/fw_replay.c $(FW_APP_SRCS) $(HAL_HOST_SRCS) $(MODEL_SRCS) \
    host-sim/riglog.c $(HOST_IO_SRCS)
# fw_replay_q: the same tool on the fixed-point application (FW_REPLAY_Q),
# the host twin of the M3 replay image (firmware/firmware.mk).
define fw_replay_q_rules
build/$(1)/obj-q/tools/fw_replay.o: tools/fw_replay.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_CFLAGS) $$(VARIANT_FLAGS) $$(INCLUDES_tools) -DFW_REPLAY_Q -c $$< -o $$@
build/$(1)/fw_replay_q: build/$(1)/obj-q/tools/fw_replay.o \
    $(call objs,$(1),$(FW_M3_APP_SRCS) $(FW_M3_MODEL_SRCS) $(HAL_HOST_SRCS) host-sim/riglog.c \
    $(HOST_IO_SRCS))
	@mkdir -p $$(@D)
	$$(CC) $$(VARIANT_FLAGS) -o $$@ $$^ $$(LDLIBS)
endef
$(foreach v,$(VARIANTS),$(eval $(call fw_replay_q_rules,$(v))))
replaylog_SRCS += tools/replaylog.c host-sim/riglog.c $(HOST_IO_SRCS) $(MODEL_SRCS)
tlm_compare_SRCS += tools/tlm_compare.c $(FW_CODEC_SRCS)

# The stack-depth check of the firmware images (firmware/firmware.mk).
TEST_SCRIPTS += tests/stack-depth.sh
