# Tests of the identification numerics and of residual tracing.

TESTS += test_linalg
test_linalg_SRCS := tests/test_linalg.c host-sim/ident/linalg.c tests/harness.c

TESTS += test_smooth
test_smooth_SRCS := tests/test_smooth.c host-sim/ident/smooth.c host-sim/ident/linalg.c tests/harness.c

TESTS += test_ident
test_ident_SRCS := tests/test_ident.c $(addprefix host-sim/ident/,linalg.c smooth.c eqerr.c sim.c \
    outerr.c candidates.c residual.c) $(MODEL_SRCS) tests/harness.c

TEST_SCRIPTS += tests/ident.sh
