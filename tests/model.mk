# Tests of the model library; each links only the code under test.
HARNESS := tests/harness.c

TESTS += test_rmath
test_rmath_SRCS := tests/test_rmath.c model/rmath.c $(HARNESS)

TESTS += test_model_reference
test_model_reference_SRCS := tests/test_model_reference.c tests/support/reference_model.c \
    $(MODEL_SRCS) $(HARNESS)

TESTS += test_validation
test_validation_SRCS := tests/test_validation.c $(MODEL_SRCS) $(HARNESS)

TESTS += test_delay_line
test_delay_line_SRCS := tests/test_delay_line.c $(MODEL_SRCS) $(HARNESS)

TRAJECTORY := tests/support/trajectory.c tests/support/trajectory_alloc.c

TESTS += test_integrators
test_integrators_SRCS := tests/test_integrators.c $(TRAJECTORY) $(MODEL_SRCS) $(HARNESS)
test_integrators_F64_SRCS := tests/support/trajectory.c $(MODEL_SRCS)

TESTS += test_niriss
test_niriss_SRCS := tests/test_niriss.c tests/support/trajectory_alloc.c $(HARNESS)
test_niriss_F64_SRCS := tests/support/trajectory.c $(MODEL_SRCS)

TEST_SCRIPTS += tests/model_purity.sh

# End to end through rollsim (host-sim/host-sim.mk builds it).
TESTS += test_simulate_reference
test_simulate_reference_SRCS := tests/test_simulate_reference.c tests/support/reference_model.c \
    $(HARNESS)

# Every row of model/effects.def through every place that must know it.
TESTS += test_effect_table
test_effect_table_SRCS := tests/test_effect_table.c $(sort $(MODEL_SRCS) $(FW_M3_MODEL_SRCS)) \
    host-sim/paramfile.c $(HOST_IO_SRCS) firmware/param_block.c firmware/codec/crc32.c \
    firmware/commands.c firmware/command_staging.c $(HARNESS)

TESTS += test_stick_slip
test_stick_slip_SRCS := tests/test_stick_slip.c tests/support/reference_model.c \
    $(sort $(MODEL_SRCS) $(FW_M3_MODEL_SRCS)) $(HARNESS)
