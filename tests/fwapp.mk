# Host tests of the control application, through the fake HAL.
TESTS += test_fw_encoder
test_fw_encoder_SRCS := tests/test_fw_encoder.c firmware/encoder.c tests/harness.c

TESTS += test_fw_telemetry
test_fw_telemetry_SRCS := tests/test_fw_telemetry.c $(FW_CODEC_SRCS) tests/harness.c
