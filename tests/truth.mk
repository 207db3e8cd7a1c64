# The independent truth for residual tracing (docs/trace-suite.md): a rig
# simulator of its own (tests/truth/, no code from model/, host-sim/ or
# firmware/), its check against MODEL.md's reference values, the scored
# suite (make trace-suite) and its gate in make test.
TRUTH_SIM_SRCS := tests/truth/truth_aero.c tests/truth/truth_sim.c
TRUTHGEN_SRCS := tests/truth/truthgen.c tests/truth/truth_rng.c $(TRUTH_SIM_SRCS)
TRUTHSCORE_SRCS := tests/truth/truthscore.c tests/truth/truth_json.c

# The transcription against MODEL.md (X_s, Q, b, l_ref, the Euler
# checkpoints), the integrator's convergence, the bearing and the encoder.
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

# The generator's command line and the scorer on hand-written summaries
# (both builds).
TEST_SCRIPTS += tests/truth/gen_test.sh tests/truth/score_test.sh
TEST_EXTRA_DEPS += $(foreach v,$(VARIANTS),$(call TRUTH_TOOLS,$(v)))

# The gate runs once, on the plain build (trace under ASan is covered by
# tests/ident.sh; the suite would not fit in the time): the cases marked
# gate in tests/truth/cases.txt must pass (13 with effects, the 20
# no-effect sets) and no no-effect set marked gate or fdr may name an
# effect. docs/trace-suite.md says why each case marked later does not pass
# yet; promote a case by writing gate in its line of cases.txt.
TEST_EXTRA_DEPS += $(call TRUTH_TOOLS,host) build/host/rollsim
TEST_EXTRA_RUNS += "env BUILD=build/host tests/truth/suite.sh --gate"

.PHONY: trace-suite
trace-suite: $(call TRUTH_TOOLS,host) build/host/rollsim
	@BUILD=build/host tests/truth/suite.sh
