# make bench: host throughput, board instruction counts, accuracy per cost,
# memory (docs/performance.md). Not part of make test.

# The board's core and the firmware's delay-line capacity (docs/firmware.md).
BENCH_CPU := $($(FW_DEFAULT_BOARD)_CPU)
BENCH_CFLAGS := $(BENCH_CPU) -DMODEL_DELAY_CAPACITY=512u
BENCH_LIBS := -lm -lc -lgcc
BENCH_ARM := build/bench-arm
# The console is the replay backend's semihosting (hal/replay/semihost.c).
BENCH_SEMIHOST_SRCS := hal/replay/semihost.c
BENCH_BOARD_SRCS := bench/board/startup.c $(BENCH_SEMIHOST_SRCS) bench/board/counter.c \
    bench/board/bench_board.c \
    $(MODEL_SRCS)

$(eval $(call cross_compile,$(BENCH_ARM)/obj,$(BENCH_CFLAGS),-Ihal -Ibench/board -Ihal/replay))

$(BENCH_ARM)/bench_board.elf: $(patsubst %.c,$(BENCH_ARM)/obj/%.o,$(BENCH_BOARD_SRCS)) bench/board/link.ld
	$(call cross_link,$(BENCH_CPU),bench/board/link.ld,$(BENCH_LIBS))

# The firmware's control tick: its application (FW_APP_SRCS of
# firmware/fwapp.mk) on the bench's HAL (bench/board/fw_hal_bench.c) and the
# board's own UART driver and critical sections.
BENCH_FW_SRCS := bench/board/startup.c $(BENCH_SEMIHOST_SRCS) bench/board/counter.c \
    bench/board/bench_fw.c bench/board/fw_hal_bench.c hal/stm32f4/uart.c hal/cortex-m/critical.c \
    hal/host/flash_fake.c $(FW_APP_SRCS) $(MODEL_SRCS)
BENCH_FW_ELF := $(BENCH_ARM)/bench_fw.elf

$(eval $(call cross_compile,$(BENCH_ARM)/fw-obj,$(BENCH_CFLAGS),-Ihal -Ifirmware -Ifirmware/codec \
    $(call chip_flags,$(FW_DEFAULT_BOARD)) -Ibench/board -Ihal/replay))

$(BENCH_FW_ELF): $(patsubst %.c,$(BENCH_ARM)/fw-obj/%.o,$(BENCH_FW_SRCS)) bench/board/link.ld
	$(call cross_link,$(BENCH_CPU),bench/board/link.ld,$(BENCH_LIBS))

BENCH_HOST := build/host/bench/bench_host
bench_host_SRCS := bench/bench_host.c bench/convolution.c bench/release_run.c $(MODEL_SRCS)
# The float64 model: the object the root Makefile links into
# test_accuracy_budget (tests/perf.mk), the same sources.
$(BENCH_HOST): $(call objs,host,$(bench_host_SRCS)) build/host/tests/test_accuracy_budget.f64.o
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LDLIBS)

.PHONY: bench
bench: $(BENCH_HOST) $(BENCH_ARM)/bench_board.elf $(BENCH_FW_ELF) host $(FW_ELF)
	@bench/run-bench.sh $(BENCH_HOST) $(BENCH_ARM)
	@echo "fixed point on the Cortex-M3 without FPU (tests/fixed.mk, make bench-fixed):"
	@$(MAKE) --no-print-directory bench-fixed
