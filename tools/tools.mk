# Host helpers of qemu-test (tests/qemu-test.sh): the replay log writer and
# the telemetry comparison. The host build of the firmware on the same log
# is fwapp's fw_replay (firmware/fwapp.mk).
HOST_PROGRAMS += replaylog tlm_compare
replaylog_SRCS += tools/replaylog.c host-sim/riglog.c $(HOST_IO_SRCS) $(MODEL_SRCS)
tlm_compare_SRCS += tools/tlm_compare.c $(FW_CODEC_SRCS)

# The stack-depth check of the firmware images (firmware/firmware.mk).
TEST_SCRIPTS += tests/stack-depth.sh
