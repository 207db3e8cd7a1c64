# Quality gates run by make test, once each (not per variant):
#   gate_cppcheck  cppcheck over every source, findings are failures
#   gate_valgrind  the firmware logic tests (test_fw_*, test_faults_fw_*) under valgrind
#   gate_stack     the stack check of every firmware link (tools/stack-depth.sh)
#                  on a rule-breaking image, which it must refuse, then on the
#                  firmware images against _stack_size, figures printed
#   gate_tick_calls  the control tick reaches no validation and no double
#                  arithmetic (tests/gate_tick_calls.sh)
#   layers         no include crosses a layer (tests/layers.sh)
# The firmware gates print a notice and check nothing of the firmware while
# the tree has no firmware tests or image.

FW_LOGIC_TEST_BINS = $(addprefix build/host/tests/,$(filter test_fw_% test_faults_fw_%,$(TESTS)))
TEST_EXTRA_DEPS += $(FW_LOGIC_TEST_BINS)
TEST_EXTRA_RUNS += "env CHIP_FLAGS='$(call chip_flags,$(FW_DEFAULT_BOARD))' tests/gate_cppcheck.sh" \
    "tests/gate_valgrind.sh $(FW_LOGIC_TEST_BINS)" tests/layers.sh

ifdef FW_ELF
# The firmware images are built (warnings are errors there) and their stack
# checked with the firmware's one list of indirect calls.
FW_STACK_IMAGES := build/fw/roll.elf build/fw/roll-replay.elf build/fw/fault-probe.elf
TEST_EXTRA_DEPS += $(FW_STACK_IMAGES)
TEST_EXTRA_RUNS += "env FW_INDIRECT='$(FW_INDIRECT)' tests/gate_stack.sh $(FW_STACK_IMAGES)"
TEST_EXTRA_RUNS += "env FW_INDIRECT='$(FW_INDIRECT)' TICK_IRQ=$($(FW_DEFAULT_BOARD)_TICK_IRQ) \
    tests/gate_tick_calls.sh $(FW_ELF)"
else
TEST_EXTRA_RUNS += tests/gate_stack.sh
endif

include tests/fuzz/fuzz.mk
