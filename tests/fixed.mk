# The fixed-point model (model/fixed/) for cores without an FPU: host tests.
# (tests/harness.c spelled out: this fragment is read before model.mk.)
FIXED_QMATH_SRCS := model/fixed/qmath.c

TESTS += test_fixed_qmath
test_fixed_qmath_SRCS := tests/test_fixed_qmath.c $(FIXED_QMATH_SRCS) tests/harness.c
