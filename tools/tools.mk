# Host helpers of qemu-test (tests/qemu-test.sh): the replay log writer, the
# host build of the firmware on a replay log, and the telemetry comparison.
HOST_PROGRAMS += replaylog fw_host_replay tlm_compare
replaylog_SRCS += tools/replaylog.c tools/replay_file.c tools/tool_output.c $(MODEL_SRCS)
fw_host_replay_SRCS += tools/fw_host_replay.c tools/replay_file.c tools/tool_output.c $(FW_APP_SRCS) $(MODEL_SRCS) \
    $(HAL_HOST_SRCS)
tlm_compare_SRCS += tools/tlm_compare.c $(FW_CODEC_SRCS)

# The stack-depth check of the firmware images (firmware/firmware.mk).
TEST_SCRIPTS += tests/stack-depth.sh
