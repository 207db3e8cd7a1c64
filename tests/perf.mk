# The accuracy budget of the fast float32 model against its float64 build.
TESTS += test_accuracy_budget
test_accuracy_budget_SRCS := tests/test_accuracy_budget.c bench/release_run.c $(MODEL_SRCS) \
    $(HARNESS)
test_accuracy_budget_F64_SRCS := bench/release_run.c $(MODEL_SRCS)
