# Tests of the identification numerics and of residual tracing.

TESTS += test_linalg
test_linalg_SRCS := tests/test_linalg.c host-sim/ident/linalg.c tests/harness.c

TESTS += test_smooth
test_smooth_SRCS := tests/test_smooth.c host-sim/ident/smooth.c host-sim/ident/linalg.c tests/harness.c

TESTS += test_ident
test_ident_SRCS := tests/test_ident.c $(addprefix host-sim/ident/,linalg.c smooth.c eqerr.c sim.c \
    outerr.c candidates.c residual.c) $(MODEL_SRCS) tests/harness.c

TEST_SCRIPTS += tests/ident.sh

# Forward sensitivities against differences of the simulation, float32 and float64.
TESTS += test_sens
test_sens_SRCS := tests/test_sens.c tests/support/sens_check.c host-sim/ident/sim.c $(MODEL_SRCS) \
    tests/harness.c
test_sens_F64_SRCS := tests/support/sens_check.c host-sim/ident/sim.c $(MODEL_SRCS)

# T of the output-error fit on logs from the independent reference transcription.
TESTS += test_oe_T
test_oe_T_SRCS := tests/test_oe_T.c tests/support/reference_model.c $(addprefix host-sim/ident/,\
    linalg.c smooth.c eqerr.c sim.c outerr.c candidates.c fit.c) $(MODEL_SRCS) tests/harness.c

# The selection rule's false-discovery and detection rates on the
# independent truth (docs/trace.md quotes them; minutes, not in make test).
.PHONY: trace-rates
trace-rates: build/host/truth/truthgen build/host/rollsim
	@BUILD=build/host tests/trace_rates.sh
