# Roll-rig controller: model library, host tools, firmware, tests.
#
#   make            host tools (build/host/rollsim)
#   make demo       the paper's cases into out/
#   make test       every test, once plain and once under ASan+UBSan
#   make help       every target
#   make clean
#
# Objects go under build/<variant>/obj/ mirroring the source tree; each
# folder's rules live in its own *.mk fragment, included below.

.DEFAULT_GOAL := all
.SUFFIXES:
.DELETE_ON_ERROR:

CC := gcc
WARN := -Wall -Wextra -Werror -Wdouble-promotion -Wshadow
# -ffp-contract=off and -fno-math-errno: the host build gives the same bits
# as the board for + - * / and sqrt (docs/performance.md).
HOST_CFLAGS := -std=c11 $(WARN) -O2 -g -fno-math-errno -ffp-contract=off -MMD -MP
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
LDLIBS := -lm

# Host variants: plain, sanitized, and the float64 model for reference.
VARIANTS := host asan
build/host/%: VARIANT_FLAGS :=
build/asan/%: VARIANT_FLAGS := $(SAN_FLAGS)

MODEL_SRCS := $(wildcard model/*.c)

# $(call objs,VARIANT,SOURCES)
objs = $(patsubst %.c,build/$(1)/obj/%.o,$(2))

# The layers and the include paths each may use: a source sees the headers
# of its own layer and of those below it, no others, so that an include
# across the layers does not compile (tests/layers.sh proves it). A
# folder's own headers need no path (#include "x.h" looks beside the
# source first); the deepest folder listed decides.
INCLUDES_model := -Imodel
INCLUDES_firmware/codec := -Ifirmware/codec
INCLUDES_hal := -Ihal
INCLUDES_firmware := -Imodel -Ihal -Ifirmware -Ifirmware/codec
INCLUDES_host-sim := -Imodel -Ifirmware/codec -Ihost-sim
INCLUDES_tools := -Imodel -Ihal -Ifirmware -Ifirmware/codec -Ihost-sim
INCLUDES_bench := -Imodel
INCLUDES_tests := -Imodel -Ihal -Ifirmware -Ifirmware/codec -Ihost-sim -Itests
# The independent truth (docs/trace-suite.md): nothing of the code it checks.
INCLUDES_tests/truth := -Itests
LAYERS := model firmware/codec hal firmware host-sim tools bench tests tests/truth

# $(call includes_of,SOURCE): the include paths of SOURCE's layer.
empty :=
space := $(empty) $(empty)
path2 = $(subst $(space),/,$(wordlist 1,2,$(subst /, ,$(1))))
layer_of = $(firstword $(filter $(LAYERS),$(call path2,$(1)) $(firstword $(subst /, ,$(1)))))
includes_of = $(if $(call layer_of,$(1)),$(INCLUDES_$(call layer_of,$(1))),\
    $(error $(1): in no layer of the Makefile's LAYERS))

# Compile rules, one set per variant: the object tree, and the same sources
# built as the float64 model.
define compile_rules
build/$(1)/obj/%.o: %.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_CFLAGS) $$(VARIANT_FLAGS) $$(call includes_of,$$<) -c $$< -o $$@

build/$(1)/f64/%.o: %.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_CFLAGS) $$(VARIANT_FLAGS) $$(call includes_of,$$<) -DMODEL_REAL_DOUBLE -c $$< -o $$@
endef
$(foreach v,$(VARIANTS),$(eval $(call compile_rules,$(v))))

# $(call f64objs,VARIANT,SOURCES)
f64objs = $(patsubst %.c,build/$(1)/f64/%.o,$(2))

# Every host layer's paths: what the tests' bench images give their own
# sources (tests/fixed.mk).
INCLUDES := $(INCLUDES_tests)

# Fragments add programs and tests:
#   HOST_PROGRAMS += name   with name_SRCS (linked into build/VARIANT/name)
#   TESTS += name           with name_SRCS and optionally name_F64_SRCS
#   TEST_SCRIPTS += path    shell tests run after the programs are built
#   BOARDS += name          with boards/name/board.mk's name_* (firmware/firmware.mk)
HOST_PROGRAMS :=
TESTS :=
TEST_SCRIPTS :=
BOARDS :=

# Cross compilation for every Cortex-M image (boards, benches): one set of
# flags, one compile rule per object folder, one link command.
# -ffp-contract=off and -fno-math-errno as on the host: the same bits.
CROSS_CC := arm-none-eabi-gcc
CROSS_OBJCOPY := arm-none-eabi-objcopy
CROSS_SIZE := arm-none-eabi-size
CROSS_CFLAGS := -std=c11 $(WARN) -O2 -g -ffp-contract=off -fno-math-errno \
    -ffunction-sections -fdata-sections -fstack-usage -MMD -MP

# $(call cross_compile,OBJDIR,FLAGS,CHIP_INCLUDES): OBJDIR/X.o from X.c
# with the shared flags, FLAGS (the core's -mcpu..., the image's defines)
# and the include paths of X's layer; CHIP_INCLUDES (the core's, the
# chip's and the board's headers, an emulator's) only in the layers that
# may see a chip.
CHIP_LAYERS := hal bench tests
cross_includes_of = $(call includes_of,$(1)) $(if $(filter $(CHIP_LAYERS),$(call layer_of,$(1))),$(2))
define cross_compile
$(1)/%.o: %.c
	@mkdir -p $$(@D)
	$$(CROSS_CC) $$(CROSS_CFLAGS) $(2) $$(call cross_includes_of,$$<,$(3)) -c $$< -o $$@
endef

# $(call cross_link,CPU,LDSCRIPT,LIBS): the command linking $@ from the
# objects among its prerequisites, with its map beside it.
cross_link = $(CROSS_CC) $(1) -nostartfiles -T $(2) -Wl,--gc-sections -Wl,-Map=$(@:.elf=.map) \
    -o $@ $(filter %.o,$^) $(3)

# The fragments, in this order: a fragment uses only what an earlier one
# (or this file) defined.
include host-sim/host-sim.mk        # HOST_IO_SRCS, HOST_SIM_SRCS, rollsim
include host-sim/ident.mk           # rollsim identify, trace, synth
include hal/hal.mk                  # CORTEX_M_SRCS, STM32F4_DRIVER_SRCS, HAL_HOST_SRCS
# Every board folder is a board (BOARDS += NAME, its facts); the boards
# read nothing of each other, so their order does not matter.
include $(wildcard boards/*/board.mk)
include firmware/fwapp.mk           # the float application: FW_APP_SRCS, FW_CODEC_SRCS
include firmware/firmware_m3.mk     # the fixed-point application: FW_M3_APP_SRCS
include tools/tools.mk              # fw_replay, replaylog, tlm_compare
include firmware/firmware.mk        # the one image rule (fw_image) per board; flash, debug, size
include bench/bench.mk
include tests/model.mk
include tests/hostsim.mk
include tests/ident.mk
include tests/truth.mk
include tests/fwapp.mk
include tests/console.mk
include tests/faults.mk
include tests/fixed.mk
include tests/perf.mk
include tests/gates.mk

# $(call host_link,VARIANT,OUTPUT,NAME): link build/VARIANT/OUTPUT from
# NAME_SRCS and, when NAME_F64_SRCS is set, one relocatable object made of
# those sources built as the float64 model, every global symbol it defines
# suffixed _f64 so that one program can hold both precisions
# (tests/support/trajectory.h).
define host_link
build/$(1)/$(2): $(call objs,$(1),$($(3)_SRCS)) $(if $($(3)_F64_SRCS),build/$(1)/$(2).f64.o)
	@mkdir -p $$(@D)
	$$(CC) $$(VARIANT_FLAGS) -o $$@ $$^ $$(LDLIBS)

build/$(1)/$(2).f64.o: $(call f64objs,$(1),$($(3)_F64_SRCS))
	@mkdir -p $$(@D)
	ld -r -o $$@.tmp.o $$^
	nm --defined-only -g $$@.tmp.o | awk 'NF == 3 { print $$$$3 " " $$$$3 "_f64" }' > $$@.syms
	objcopy --redefine-syms=$$@.syms $$@.tmp.o $$@
	@rm -f $$@.tmp.o $$@.syms
endef
$(foreach v,$(VARIANTS),$(foreach p,$(HOST_PROGRAMS),$(eval $(call host_link,$(v),$(p),$(p)))))
$(foreach v,$(VARIANTS),$(foreach t,$(TESTS),$(eval $(call host_link,$(v),tests/$(t),$(t)))))

.PHONY: all host demo test test-host test-asan clean
all: host
host: $(addprefix build/host/,$(HOST_PROGRAMS))

test_bins = $(addprefix build/$(1)/tests/,$(TESTS))
# Shell tests run once against each variant's programs (BUILD=build/VARIANT).
test_scripts = $(foreach s,$(TEST_SCRIPTS),"env BUILD=build/$(1) $(s)")

# Every test program and shell test of both variants in one tally.
test: $(foreach v,$(VARIANTS),$(call test_bins,$(v)) $(addprefix build/$(v)/,$(HOST_PROGRAMS))) \
      $(TEST_EXTRA_DEPS)
	@tests/run-tests.sh $(foreach v,$(VARIANTS),$(call test_bins,$(v)) $(call test_scripts,$(v))) \
	    $(TEST_EXTRA_RUNS)

clean:
	rm -rf build out

# make print-includes SRC="PATH..." [BOARD=NAME]: "PATH: FLAGS", the
# include paths each PATH compiles with on the host, or in BOARD's image
# (tests/layers.sh).
.PHONY: print-includes
print-includes:
	@$(foreach f,$(SRC),echo "$(f): $(if $(BOARD),$(call cross_includes_of,$(f),$(call chip_flags,$(BOARD))),$(call includes_of,$(f)))";)

# make help: every target a user runs, one line each.
.PHONY: help
help:
	@printf '  %-22s %s\n' \
	    all "the host tools (build/host/rollsim, fw_replay, replaylog, tlm_compare)" \
	    demo "the paper's cases into out/: CSVs, SVG plots, report.md" \
	    test "every test, plain and under ASan+UBSan; ends \"N passed, M failed\"" \
	    firmware "build/fw/roll.elf, roll.bin, roll.map and the replay image" \
	    size "flash and RAM of the board images" \
	    hex "build/fw/roll.hex, the image as Intel HEX" \
	    flash "program the board with st-flash (FLASH_TOOL=openocd: OpenOCD)" \
	    debug "roll.elf under QEMU, halted, gdb server on DEBUG_PORT (1234)" \
	    qemu-test "the replay image under QEMU, bit for bit against the host build" \
	    firmware-m3 "the FPU-less image for the STM32F205 (Cortex-M3)" \
	    size-m3 "flash and RAM of the M3 image" \
	    bench "benchmarks: board instructions, host steps/s, memory (about 40 s)" \
	    bench-fixed "fixed-point model and tick, instructions on the emulated M3" \
	    check-fixed-softfloat "soft-float functions reachable from the fixed-point tick" \
	    fuzz "libFuzzer on every target (clang; FUZZ_SECONDS=600)" \
	    fuzz-merge "add the fuzzers' findings to tests/fuzz/corpus" \
	    clean "remove build/ and out/"

-include $(shell find build -name '*.d' 2>/dev/null)
