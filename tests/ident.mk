# Tests of the identification numerics and of residual tracing.

TESTS += test_linalg
test_linalg_SRCS := tests/test_linalg.c host-sim/ident/linalg.c tests/harness.c

TESTS += test_smooth
test_smooth_SRCS := tests/test_smooth.c host-sim/ident/smooth.c host-sim/ident/linalg.c tests/harness.c
