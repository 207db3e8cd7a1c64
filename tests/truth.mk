# The independent truth for residual tracing (docs/trace-suite.md): a rig
# simulator of its own (tests/truth/, no code from model/, host-sim/ or
# firmware/), its check against MODEL.md's reference values, the scored
# suite (make trace-suite) and its gate in make test.
TRUTH_SIM_SRCS := tests/truth/truth_aero.c tests/truth/truth_sim.c
TRUTHGEN_SRCS := tests/truth/truthgen.c tests/truth/truth_rng.c $(TRUTH_SIM_SRCS)
TRUTHSCORE_SRCS := tests/truth/truthscore.c tests/truth/truth_json.c

# The transcription against MODEL.md (X_s, the Euler checkpoints), the
# integrator's convergence, the NIRISS identity, the bearing's events.
TESTS += test_truth_sim
test_truth_sim_SRCS := tests/truth/test_truth_sim.c $(TRUTH_SIM_SRCS) tests/harness.c

define truth_tool
build/$(1)/truth/$(2): $$(call objs,$(1),$(3))
	@mkdir -p $$(@D)
	$$(CC) $$(VARIANT_FLAGS) -o $$@ $$^ $$(LDLIBS)
endef
$(foreach v,$(VARIANTS),$(eval $(call truth_tool,$(v),truthgen,$(TRUTHGEN_SRCS))))
$(foreach v,$(VARIANTS),$(eval $(call truth_tool,$(v),truthscore,$(TRUTHSCORE_SRCS))))
TRUTH_TOOLS = build/$(1)/truth/truthgen build/$(1)/truth/truthscore

# The gate runs once, on the plain build (trace under ASan is covered by
# tests/ident.sh; the suite would not fit in the time): the cases marked gate
# in tests/truth/cases.txt must pass and no no-effect set may name an
# effect. Cases expected to pass once trace's selection rule is fixed are
# marked later there (all the single library effects on free releases and
# under servo excitation, the pairs, the out-of-library cases); promote one
# by writing gate in its line.
TEST_EXTRA_DEPS += $(call TRUTH_TOOLS,host) build/host/rollsim
TEST_EXTRA_RUNS += "env BUILD=build/host tests/truth/suite.sh --gate"

.PHONY: trace-suite
trace-suite: $(call TRUTH_TOOLS,host) build/host/rollsim
	@BUILD=build/host tests/truth/suite.sh
