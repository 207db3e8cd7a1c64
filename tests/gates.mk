# Quality gates run by make test, once each (not per variant):
#   gate_cppcheck  cppcheck over every source, findings are failures
#   gate_valgrind  the firmware logic tests (test_fw_*, test_faults_fw_*) under valgrind
#   gate_stack     worst-case stack depth of the board image vs _stack_size,
#                  no recursion, no dynamic frames (tests/stack_depth.awk)
# The firmware gates print a notice and check nothing of the firmware while
# the tree has no firmware tests or image.

FW_LOGIC_TEST_BINS = $(addprefix build/host/tests/,$(filter test_fw_% test_faults_fw_%,$(TESTS)))
TEST_EXTRA_DEPS += $(FW_LOGIC_TEST_BINS)
TEST_EXTRA_RUNS += tests/gate_cppcheck.sh "tests/gate_valgrind.sh $(FW_LOGIC_TEST_BINS)"

ifdef FW_CFLAGS
# The board image is built (warnings are errors there) and its stack checked.
TEST_EXTRA_DEPS += build/fw/roll.elf
TEST_EXTRA_RUNS += "tests/gate_stack.sh build/fw/roll.elf build/fw/obj"
else
TEST_EXTRA_RUNS += tests/gate_stack.sh
endif

include tests/fuzz/fuzz.mk
