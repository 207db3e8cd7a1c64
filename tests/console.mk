# rollsim console end to end against the host build of the application
# behind a pty (tests/fw_pty_board.c); the QEMU half is in tests/qemu-test.sh.
HOST_PROGRAMS += fw_pty_board
fw_pty_board_SRCS := tests/fw_pty_board.c $(FW_APP_SRCS) $(HAL_HOST_SRCS) $(MODEL_SRCS) \
    tests/fw_plant.c host-sim/paramfile.c $(HOST_IO_SRCS)
TEST_SCRIPTS += tests/console_pty.sh

# The README's daily loop under QEMU (tests/daily_loop.sh): once, not per
# variant, with what qemu-test needs (firmware/firmware.mk).
TEST_EXTRA_RUNS += tests/daily_loop.sh

TESTS += test_console_reply
test_console_reply_SRCS := tests/test_console_reply.c host-sim/console_reply.c tests/harness.c
