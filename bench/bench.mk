# make bench: host throughput, board instruction counts, accuracy per cost,
# memory (docs/performance.md). Not part of make test.

ARM_CC := arm-none-eabi-gcc
# The board's flags (docs/firmware.md): hard-float M4F, no contraction, the
# firmware's delay-line capacity.
ARM_CFLAGS := -std=c11 $(WARN) -O2 -g -mcpu=cortex-m4 -mthumb -mfloat-abi=hard \
    -mfpu=fpv4-sp-d16 -ffp-contract=off -fno-math-errno -ffunction-sections -fdata-sections \
    -fstack-usage -DMODEL_DELAY_CAPACITY=512u
BENCH_ARM := build/bench-arm
# The console is the replay backend's semihosting (hal/replay/semihost.c).
BENCH_SEMIHOST_SRCS := hal/replay/semihost.c
BENCH_BOARD_SRCS := bench/board/startup.c $(BENCH_SEMIHOST_SRCS) bench/board/counter.c \
    bench/board/bench_board.c \
    $(MODEL_SRCS)
BENCH_BOARD_OBJS := $(patsubst %.c,$(BENCH_ARM)/obj/%.o,$(BENCH_BOARD_SRCS))

$(BENCH_ARM)/obj/%.o: %.c
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CFLAGS) -Imodel -Ibench/board -Ihal/replay -MMD -MP -c $< -o $@

$(BENCH_ARM)/bench_board.elf: $(BENCH_BOARD_OBJS) bench/board/link.ld
	$(ARM_CC) $(ARM_CFLAGS) -nostartfiles -T bench/board/link.ld -Wl,--gc-sections \
	    -Wl,-Map=$(BENCH_ARM)/bench_board.map -o $@ $(BENCH_BOARD_OBJS) -lm -lc -lgcc

# The firmware's control tick, when firmware/ has the application
# (FW_APP_SRCS of firmware/fwapp.mk, a later fragment: expanded twice).
BENCH_FW_SRCS = bench/board/startup.c $(BENCH_SEMIHOST_SRCS) bench/board/counter.c \
    bench/board/bench_fw.c bench/board/fw_hal_bench.c hal/stm32f4/uart.c hal/stm32f4/critical.c \
    $(FW_APP_SRCS) $(MODEL_SRCS)
BENCH_FW_ELF := $(if $(wildcard firmware/fwapp.mk),$(BENCH_ARM)/bench_fw.elf)

$(BENCH_ARM)/fw-obj/%.o: %.c
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CFLAGS) -Imodel -Ihal -Ifirmware -Ihal/stm32f4 -Ibench/board -Ihal/replay -MMD -MP \
	    -c $< -o $@

.SECONDEXPANSION:
$(BENCH_ARM)/bench_fw.elf: $$(patsubst %.c,$(BENCH_ARM)/fw-obj/%.o,$$(BENCH_FW_SRCS)) \
    bench/board/link.ld
	$(ARM_CC) $(ARM_CFLAGS) -nostartfiles -T bench/board/link.ld -Wl,--gc-sections \
	    -Wl,-Map=$(BENCH_ARM)/bench_fw.map -o $@ $(filter %.o,$^) -lm -lc -lgcc

BENCH_HOST := build/host/bench/bench_host
bench_host_SRCS := bench/bench_host.c bench/convolution.c bench/release_run.c $(MODEL_SRCS)
# The float64 model: the object the root Makefile links into
# test_accuracy_budget (tests/perf.mk), the same sources.
$(BENCH_HOST): $(call objs,host,$(bench_host_SRCS)) build/host/tests/test_accuracy_budget.f64.o
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LDLIBS)

.PHONY: bench
bench: $(BENCH_HOST) $(BENCH_ARM)/bench_board.elf $(BENCH_FW_ELF) host \
    $(if $(wildcard firmware/firmware.mk),build/fw/roll.elf)
	@bench/run-bench.sh $(BENCH_HOST) $(BENCH_ARM)
	@echo "fixed point on the Cortex-M3 without FPU (tests/fixed.mk, make bench-fixed):"
	@$(MAKE) --no-print-directory bench-fixed
