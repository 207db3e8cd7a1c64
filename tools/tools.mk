# Host helpers of qemu-test (tests/qemu-test.sh): the replay log writer,
# the telemetry comparison, and fw_replay, the float application on a rig
# log through the fake HAL (docs/control-app.md), the host build of the
# firmware on the same log.
HOST_PROGRAMS += replaylog tlm_compare fw_replay
fw_replay_SRCS += tools/fw_replay.c $(FW_APP_SRCS) $(HAL_HOST_SRCS) $(MODEL_SRCS) \
    host-sim/riglog.c $(HOST_IO_SRCS)
replaylog_SRCS += tools/replaylog.c host-sim/riglog.c $(HOST_IO_SRCS) $(MODEL_SRCS)
tlm_compare_SRCS += tools/tlm_compare.c $(FW_CODEC_SRCS)

# The stack-depth check of the firmware images (firmware/firmware.mk).
TEST_SCRIPTS += tests/stack-depth.sh
