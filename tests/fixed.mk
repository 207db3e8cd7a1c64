# The fixed-point model (model/fixed/) for cores without an FPU: host tests.
# (tests/harness.c spelled out: this fragment is read before model.mk.)
FIXED_QMATH_SRCS := model/fixed/qmath.c

TESTS += test_fixed_qmath
test_fixed_qmath_SRCS := tests/test_fixed_qmath.c $(FIXED_QMATH_SRCS) tests/harness.c

# The fixed-point model and the float code it shares (validation, presets,
# and rmath for model_rig_default); the float64 model is the reference.
FIXED_MODEL_SRCS := $(wildcard model/fixed/*.c) model/params.c model/rmath.c

TESTS += test_fixed_model
test_fixed_model_SRCS := tests/test_fixed_model.c $(FIXED_MODEL_SRCS) tests/harness.c
test_fixed_model_F64_SRCS := $(MODEL_SRCS) tests/test_fixed_reference.c
