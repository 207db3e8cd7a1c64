# Fault-injection tests (docs/faults.md): hostile inputs and failing
# outputs on the host tools, injected faults on the firmware logic.

TESTS += test_faults_output
test_faults_output_SRCS := tests/test_faults_output.c host-sim/riglog.c host-sim/paramfile.c \
    host-sim/svgplot.c host-sim/numtext.c host-sim/textlines.c host-sim/atomic_file.c \
    $(MODEL_SRCS) tests/harness.c

# rollsim decode on forged, damaged telemetry (runs build/VARIANT/rollsim).
TESTS += test_faults_decode
test_faults_decode_SRCS := tests/test_faults_decode.c $(FW_CODEC_SRCS) host-sim/riglog.c \
    host-sim/numtext.c host-sim/textlines.c host-sim/atomic_file.c tests/harness.c
build/host/tests/test_faults_decode: | build/host/rollsim
build/asan/tests/test_faults_decode: | build/asan/rollsim

# The torque's last guard (firmware/safety.c) on its own.
TESTS += test_faults_fw_safety
test_faults_fw_safety_SRCS := tests/test_faults_fw_safety.c firmware/safety.c model/rmath.c tests/harness.c

# Stored parameter blocks: version, CRC, every damage refused.
TESTS += test_faults_fw_params
test_faults_fw_params_SRCS := tests/test_faults_fw_params.c firmware/param_block.c firmware/codec/crc32.c \
    $(MODEL_SRCS) tests/harness.c

# Hostile rig logs through simulate --input, identify and trace.
TEST_SCRIPTS += tests/faults_hostile_logs.sh

# Faults injected into the whole application through the fake HAL.
TESTS += test_faults_fw_app
test_faults_fw_app_SRCS := tests/test_faults_fw_app.c $(FW_APP_SRCS) $(HAL_HOST_SRCS) $(MODEL_SRCS) \
    tests/fw_plant.c tests/harness.c
