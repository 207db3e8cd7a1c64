# Fault-injection tests (README, "Faults"): hostile inputs and failing
# outputs on the host tools, injected faults on the firmware logic.

TESTS += test_faults_output
test_faults_output_SRCS := tests/test_faults_output.c host-sim/riglog.c host-sim/paramfile.c \
    host-sim/svgplot.c host-sim/numtext.c host-sim/textlines.c host-sim/atomic_file.c \
    $(MODEL_SRCS) tests/harness.c
