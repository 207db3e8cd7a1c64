# The accuracy budget of the fast float32 model against its float64 build.
TESTS += test_accuracy_budget
test_accuracy_budget_SRCS := tests/test_accuracy_budget.c bench/release_run.c $(MODEL_SRCS) \
    $(HARNESS)
# The float64 model as one object (bench/bench.mk, f64_model_rules).
$(foreach v,$(VARIANTS),$(eval build/$(v)/tests/test_accuracy_budget: \
    build/$(v)/f64model/release_run.o))
