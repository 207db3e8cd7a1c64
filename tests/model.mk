# Tests of the model library; each links only the code under test.
HARNESS := tests/harness.c

TESTS += test_rmath
test_rmath_SRCS := tests/test_rmath.c model/rmath.c $(HARNESS)
