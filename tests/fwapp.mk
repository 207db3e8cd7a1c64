# Host tests of the control application, through the fake HAL.
TESTS += test_fw_encoder
test_fw_encoder_SRCS := tests/test_fw_encoder.c firmware/encoder.c tests/harness.c

TESTS += test_fw_telemetry
test_fw_telemetry_SRCS := tests/test_fw_telemetry.c $(FW_CODEC_SRCS) tests/harness.c

# The app through the fake HAL, with the model as the plant.
FW_HOST_TEST_SRCS := $(FW_APP_SRCS) $(HAL_HOST_SRCS) $(MODEL_SRCS) tests/fw_plant.c tests/harness.c

TESTS += test_fw_predictor
test_fw_predictor_SRCS := tests/test_fw_predictor.c $(FW_HOST_TEST_SRCS)

TESTS += test_fw_servo
test_fw_servo_SRCS := tests/test_fw_servo.c $(FW_HOST_TEST_SRCS)

TESTS += test_fw_commands
test_fw_commands_SRCS := tests/test_fw_commands.c $(FW_HOST_TEST_SRCS)

TESTS += test_fw_app
test_fw_app_SRCS := tests/test_fw_app.c $(FW_HOST_TEST_SRCS)

# The parameter store on the NOR fake: a save cut at every byte.
TESTS += test_fw_param_store
test_fw_param_store_SRCS := tests/test_fw_param_store.c $(FW_HOST_TEST_SRCS)

TEST_SCRIPTS += tests/fw_decode.sh

TESTS += test_fw_estimator
test_fw_estimator_SRCS := tests/test_fw_estimator.c $(FW_HOST_TEST_SRCS)

TESTS += test_fw_tick_ring
test_fw_tick_ring_SRCS := tests/test_fw_tick_ring.c firmware/tick_ring.c tests/harness.c

TESTS += test_fw_reset
test_fw_reset_SRCS := tests/test_fw_reset.c hal/stm32f4/reset_count.c $(FW_HOST_TEST_SRCS)
