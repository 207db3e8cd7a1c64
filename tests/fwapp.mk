# Host tests of the control application, through the fake HAL.
TESTS += test_fw_encoder
test_fw_encoder_SRCS := tests/test_fw_encoder.c firmware/encoder.c tests/harness.c
