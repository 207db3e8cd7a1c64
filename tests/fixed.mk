# The fixed-point model (model/fixed/) and the FPU-less image's application
# (firmware/fixed/, built by firmware/firmware_m3.mk) for cores without an
# FPU: host tests, the Cortex-M3 bench images, make bench-fixed.
FIXED_QMATH_SRCS := model/fixed/qmath.c model/fixed/qtables.c

TESTS += test_fixed_qmath
test_fixed_qmath_SRCS := tests/test_fixed_qmath.c $(FIXED_QMATH_SRCS) tests/harness.c

# The fixed-point model and the float code it shares (validation, presets,
# and rmath for model_rig_default); the float64 model is the reference.
FIXED_MODEL_SRCS := $(FW_M3_MODEL_SRCS)

TESTS += test_fixed_model
test_fixed_model_SRCS := tests/test_fixed_model.c $(FIXED_MODEL_SRCS) tests/harness.c
test_fixed_model_F64_SRCS := $(MODEL_SRCS) tests/test_fixed_reference.c

# The FPU-less image's control application (firmware/fixed/): its integer
# Q -> binary32 conversion, and the tick and commands through the fake HAL
# against the float64 model.
TESTS += test_q_to_f32
test_q_to_f32_SRCS := tests/test_q_to_f32.c firmware/fixed/q_to_f32.c tests/harness.c

TESTS += test_fixed_tick_q
test_fixed_tick_q_SRCS := tests/test_fixed_tick_q.c $(FW_M3_APP_SRCS) $(FIXED_MODEL_SRCS) \
    hal/host/hal_fake.c hal/host/flash_fake.c tests/harness.c
test_fixed_tick_q_F64_SRCS := $(MODEL_SRCS) tests/test_fixed_reference.c

# The release hash on the host, to compare with the Cortex-M3 image.
FIXED_HASH_HOST := build/host/fixed/hash_host
FIXED_HASH_SRCS := bench/fixed/hash_host.c bench/fixed/release_hash.c $(FIXED_MODEL_SRCS)
$(FIXED_HASH_HOST): $(call objs,host,$(FIXED_HASH_SRCS))
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LDLIBS)

# A Cortex-M3 without FPU (soft-float ABI): the fixed-point model, and the
# float32 model for comparison, in a bare-metal bench image for QEMU
# netduino2 (bench/fixed/). The control path must call no soft-float
# function: make check-fixed-softfloat, and tests/test_fixed_m3.sh. Its
# console is the replay backend's semihosting (hal/replay/semihost.c).
M3_CPU := $($(FW_M3_BOARD)_CPU)
M3_CFLAGS := $(M3_CPU) -DMODEL_Q_DELAY_CAPACITY=512u -DMODEL_DELAY_CAPACITY=512u
M3_DIR := build/m3
M3_ELF := $(M3_DIR)/bench_fixed.elf
M3_SRCS := bench/fixed/startup.c hal/replay/semihost.c bench/fixed/bench_fixed.c \
    bench/fixed/release_hash.c $(sort $(FIXED_MODEL_SRCS) $(MODEL_SRCS))
M3_OBJS := $(patsubst %.c,$(M3_DIR)/obj/%.o,$(M3_SRCS))

$(eval $(call cross_compile,$(M3_DIR)/obj,$(M3_CFLAGS),$(INCLUDES) -Ihal/replay \
    $(call chip_flags,$(FW_M3_BOARD)) -Ibench/board))

$(M3_ELF): $(M3_OBJS) bench/fixed/link.ld
	$(call cross_link,$(M3_CPU),bench/fixed/link.ld,$(BENCH_LIBS))

# The FPU-less image's control tick (firmware/fixed/app_q.c) on the same
# emulated M3, counted over a release as bench/board/bench_fw.c counts the
# M4F's float tick (its HAL and counter reused, the board's UART driver).
M3_TICK_ELF := $(M3_DIR)/bench_tick_m3.elf
M3_TICK_SRCS := bench/fixed/startup.c hal/replay/semihost.c bench/fixed/bench_tick_m3.c \
    bench/board/counter.c bench/board/fw_hal_bench.c hal/stm32f4/uart.c hal/cortex-m/critical.c \
    hal/host/flash_fake.c $(FW_M3_APP_SRCS) $(FIXED_MODEL_SRCS)
M3_TICK_OBJS := $(patsubst %.c,$(M3_DIR)/obj/%.o,$(M3_TICK_SRCS))

$(M3_TICK_ELF): $(M3_TICK_OBJS) bench/fixed/link.ld
	$(call cross_link,$(M3_CPU),bench/fixed/link.ld,$(BENCH_LIBS))


# The fixed-point model alone on a Cortex-M0 (no divide, no long multiply),
# for QEMU microbit (nRF51822): its release hashes against the host's
# (tests/test_fixed_m3.sh), its instructions counted exactly from QEMU's
# instruction log (bench/fixed/count-m0.sh, make bench-fixed).
M0_CPU := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
M0_CFLAGS := $(M0_CPU) -DMODEL_Q_DELAY_CAPACITY=512u
M0_DIR := build/m0
M0_ELF := $(M0_DIR)/bench_m0.elf
M0_SRCS := bench/fixed/startup.c hal/replay/semihost.c bench/fixed/bench_m0.c \
    bench/fixed/release_hash.c $(FIXED_MODEL_SRCS)
M0_OBJS := $(patsubst %.c,$(M0_DIR)/obj/%.o,$(M0_SRCS))

$(eval $(call cross_compile,$(M0_DIR)/obj,$(M0_CFLAGS),$(INCLUDES) -Ihal/replay -Ibench/fixed))

$(M0_ELF): $(M0_OBJS) bench/fixed/link_m0.ld
	$(call cross_link,$(M0_CPU),bench/fixed/link_m0.ld,$(BENCH_LIBS))

.PHONY: m3-fixed m0-fixed check-fixed-softfloat bench-fixed
m0-fixed: $(M0_ELF)
m3-fixed: $(M3_ELF) $(M3_TICK_ELF)

check-fixed-softfloat: $(M3_ELF) $(FW_M3_ELF)
	bench/fixed/softfloat-calls.sh $(M3_ELF) model_q_step
	bench/fixed/softfloat-calls.sh -i $(call fw_indirect,$(FW_M3_BOARD)) $(FW_M3_ELF) \
	    $($(FW_M3_BOARD)_TICK_IRQ) $($(FW_M3_BOARD)_UART_IRQ)

# Instructions per fixed-point step on the M3 (and float32 soft-float),
# then the M3's fixed-point control tick beside the M4F's float32 one.
bench-fixed: $(M3_ELF) $(M3_TICK_ELF) $(BENCH_FW_ELF) $(FW_M3_ELF) $(M0_ELF)
	@out=$$(bench/fixed/run-qemu.sh $(M3_ELF)); status=$$?; \
	    printf '%s\n' "$$out" | grep -v '^hash '; [ $$status -eq 0 ] || exit $$status
	@echo "fixed point on the Cortex-M0 (QEMU microbit, counted from the instruction log):"
	@bench/fixed/count-m0.sh $(M0_ELF)
	@bench/fixed/compare-ticks.sh $(M3_TICK_ELF) $(BENCH_FW_ELF)
	@echo "memory: FPU-less board image (make size-m3):"
	@$(MAKE) --no-print-directory size-m3 | tail -n 1

TEST_EXTRA_DEPS += $(M3_ELF) $(FIXED_HASH_HOST) $(FW_M3_ELF) $(M3_TICK_ELF) $(M0_ELF)
TEST_EXTRA_RUNS += "env M3_ELF=$(M3_ELF) HASH_HOST=$(FIXED_HASH_HOST) FW_M3_ELF=$(FW_M3_ELF) \
    M3_TICK_ELF=$(M3_TICK_ELF) M0_ELF=$(M0_ELF) TICK_IRQ=$($(FW_M3_BOARD)_TICK_IRQ) \
    UART_IRQ=$($(FW_M3_BOARD)_UART_IRQ) QEMU_MACHINE=$($(FW_M3_BOARD)_QEMU_MACHINE) \
    tests/test_fixed_m3.sh"
