# The board image and its emulated twin (docs/firmware.md).
#
#   make firmware    build/fw/roll.elf, .bin, .map (+ the replay image), no heap
#   make size        flash and RAM of both images
#   make hex         build/fw/roll.hex, the image as Intel HEX
#   make flash       program the board: st-flash, or FLASH_TOOL=openocd
#   make debug       the image under QEMU, halted at reset, with a gdb server
#   make qemu-test   the replay image on a rig log under QEMU, compared bit
#                    for bit with the host build of the same code
#
# -O2 rather than -Os: the tick's float work dominates and 1 MB of flash
# leaves room; the bits are the same either way (-ffp-contract=off).

# Each board (boards/NAME/board.mk: BOARDS, NAME_*) gets one image of its
# application (NAME_APP: fw_app_APP_SRCS and _CFLAGS, firmware/fwapp.mk and
# firmware_m3.mk) from the one rule below, fw_image; the emulator's images
# of the F405 board are two more calls of it.
FW_DEFAULT_BOARD := netduinoplus2-f405
FW_ELF := $($(FW_DEFAULT_BOARD)_ELF)

# $(call fw_indirect,BOARD): FW_INDIRECT of BOARD's images, the one list of
# the firmware's indirect calls, CALLER:TARGET, for the stack check
# (tools/stack-depth.sh takes the handlers from the image's vector table)
# and the soft-float walk: the tick interrupt calls the handler given to
# hal_tick_start, main's control_tick.
fw_indirect = $($(1)_TICK_IRQ):control_tick
FW_INDIRECT := $(call fw_indirect,$(FW_DEFAULT_BOARD))
STACK_DEPTH := tools/stack-depth.sh tools/stack-depth.awk
FW_HEAP_SYMBOLS := (^|[^A-Za-z0-9_])(_sbrk|_sbrk_r|malloc|_malloc_r|free|_free_r)([^A-Za-z0-9_]|$$)

# $(call fw_refuse_heap,ELF): the shell command that removes an image whose
# map links a heap.
fw_refuse_heap = if grep -Eq '$(FW_HEAP_SYMBOLS)' $(1:.elf=.map); then \
    echo "$(1:.elf=.map): the image links a heap (malloc/_sbrk):"; \
    grep -En '$(FW_HEAP_SYMBOLS)' $(1:.elf=.map) | head; \
    rm -f $(1); exit 1; fi

# $(call fw_memory,BOARD): the board's flash and SRAM sizes for its link.ld.
fw_memory = -Xlinker --defsym=__board_flash_bytes=$($(1)_FLASH_BYTES) \
    -Xlinker --defsym=__board_ram_bytes=$($(1)_RAM_BYTES)

# $(call fw_image,BOARD,ELF,OBJDIR,SOURCES,CFLAGS[,INCLUDES,CHECK,CHECK_DEPS]):
# compile SOURCES for BOARD's core into OBJDIR with CFLAGS (INCLUDES: more
# paths for the chip's layers, cross_compile), link ELF by
# BOARD's linker script, refuse a heap, and bound the worst-case stack by
# the stack region (_stack_size; the report is ELF with .stack for .elf);
# then $(call CHECK,BOARD), a shell command on $@. Images sharing an
# OBJDIR share CFLAGS and INCLUDES.
define fw_image
$(call cross_compile,$(3),$($(1)_CPU) $(5),$(call chip_flags,$(1)) $(6))

$(2): $(patsubst %.c,$(3)/%.o,$(4)) $($(1)_LDSCRIPT) $(STACK_DEPTH) $(8)
	@mkdir -p $$(@D)
	$$(call cross_link,$($(1)_CPU) $(call fw_memory,$(1)),$($(1)_LDSCRIPT),--specs=nano.specs -lm)
	@$$(call fw_refuse_heap,$$@)
	@tools/stack-depth.sh -f $($(1)_EXCEPTION_FRAME) -i '$(call fw_indirect,$(1))' -s hal_servo_off_I \
	    $$@ $$(patsubst %.o,%.su,$$(filter %.o,$$^)) >$$(@:.elf=.stack) || \
	    { cat $$(@:.elf=.stack); rm -f $$@; exit 1; }; \
	echo "$$@: stack $$$$(tail -n 1 $$(@:.elf=.stack))"
	$(if $(7),@$$(call $(7),$(1)))
endef
$(foreach b,$(BOARDS),$(eval $(call fw_image,$(b),$($(b)_ELF),$(dir $($(b)_ELF))obj,\
    $($(b)_SRCS) $(fw_app_$($(b)_APP)_SRCS),$(fw_app_$($(b)_APP)_CFLAGS),,\
    $(if $(value fw_app_$($(b)_APP)_CHECK),fw_app_$($(b)_APP)_CHECK),$(fw_app_$($(b)_APP)_CHECK_DEPS))))

# The emulator's images: the F405 board's with every driver QEMU models
# (clock fallback, UART, tick timer, NVIC) and the encoder and the halt
# replaced (hal/replay/). QEMU's netduinoplus2 clocks TIM2..5 at 1 GHz
# whatever the RCC says.
FW_REPLAY_CFLAGS := $(fw_app_float_CFLAGS) -DSTM32_EMULATED_TIMER_HZ=1000000000u
FW_REPLAY_SRCS := $(filter-out hal/stm32f4/encoder.c hal/cortex-m/halt.c,$($(FW_DEFAULT_BOARD)_SRCS)) \
    $(HAL_REPLAY_SRCS) $(fw_app_float_SRCS)
$(eval $(call fw_image,$(FW_DEFAULT_BOARD),build/fw/roll-replay.elf,build/fw/replay-obj,\
    $(FW_REPLAY_SRCS),$(FW_REPLAY_CFLAGS),-Ihal/replay))

# An image that fails on purpose (tests/fw_fault_probe.c): qemu-test checks
# the fault handlers' exit status.
FW_PROBE_SRCS := hal/stm32f4/startup.c hal/cortex-m/c_runtime.c tests/fw_fault_probe.c hal/stm32f4/servo.c \
    hal/stm32f4/board_pins.c hal/stm32f4/clock.c hal/stm32f4/clock_f405.c hal/stm32f4/rcc.c hal/replay/halt.c \
    hal/replay/semihost.c
$(eval $(call fw_image,$(FW_DEFAULT_BOARD),build/fw/fault-probe.elf,build/fw/replay-obj,\
    $(FW_PROBE_SRCS),$(FW_REPLAY_CFLAGS),-Ihal/replay))

build/%.bin: build/%.elf
	$(CROSS_OBJCOPY) -O binary --gap-fill 0xFF $< $@

build/%.hex: build/%.elf
	$(CROSS_OBJCOPY) -O ihex $< $@

.PHONY: firmware size hex flash debug qemu-test
hex: $(FW_ELF:.elf=.hex)
firmware: $(FW_ELF) $(FW_ELF:.elf=.bin) build/fw/roll-replay.elf

# $(call fw_size_line,ELF,BOARD): flash (the vectors, code, constants and
# the .data image) and RAM (.data, .bss and the stack region) of an image
# of BOARD, against the board's.
fw_size_line = $(CROSS_SIZE) -A $(1) | awk -v elf=$(1) -v flash_bytes=$($(2)_FLASH_BYTES) \
    -v ram_bytes=$($(2)_RAM_BYTES) ' \
    $$1 ~ /^\.(isr_vector|text|ARM\.exidx)$$/ { flash += $$2 } \
    $$1 == ".data" { flash += $$2; ram += $$2 } \
    $$1 == ".bss" || $$1 == ".noinit" { ram += $$2 } $$1 == ".stack" { stack = $$2; ram += $$2 } \
    END { printf "%s: flash %d of %d bytes, RAM %d of %d bytes (stack %d)\n", \
        elf, flash, flash_bytes, ram, ram_bytes, stack }'

size: $(FW_ELF) build/fw/roll-replay.elf
	$(CROSS_SIZE) $^
	@for elf in $^; do $(call fw_size_line,$$elf,$(FW_DEFAULT_BOARD)); done

# make flash: the tool is looked for before anything is built, so that a
# machine without it is told which Debian package has it and nothing is
# touched. ST_FLASH and OPENOCD name the programs (a path, for a tool
# outside PATH); FLASH_TOOL picks one.
FLASH_TOOL ?= st-flash
ST_FLASH ?= st-flash
OPENOCD ?= openocd
ifeq ($(FLASH_TOOL),st-flash)
flash_program := $(ST_FLASH)
flash_package := stlink-tools
flash_image := $(FW_ELF:.elf=.bin)
flash_args := --reset write $(flash_image) $($(FW_DEFAULT_BOARD)_FLASH_ADDRESS)
else ifeq ($(FLASH_TOOL),openocd)
flash_program := $(OPENOCD)
flash_package := openocd
flash_image := $(FW_ELF)
flash_args := -f interface/stlink.cfg -f $($(FW_DEFAULT_BOARD)_OPENOCD_TARGET) \
    -c "program $(flash_image) verify reset exit"
endif
flash:
	@$(if $(flash_program),,echo "make flash: FLASH_TOOL=$(FLASH_TOOL) is not one of" \
	    "st-flash, openocd" >&2; exit 2)
	@command -v '$(flash_program)' >/dev/null 2>&1 || { \
	    echo "make flash: $(flash_program) not found; it is in the Debian package" \
	        "$(flash_package) (apt-get install $(flash_package)). Nothing was done." >&2; \
	    exit 1; }
	@$(MAKE) --no-print-directory $(flash_image)
	'$(flash_program)' $(flash_args)

# make debug: roll.elf on QEMU's model of its board, halted at the reset
# vector, its gdb server on DEBUG_PORT; USART1 to DEBUG_SERIAL (a pty that
# `rollsim console` or a terminal can open; `null` drops it). QEMU does not
# model the encoder inputs, so the image latches its encoder fault and keeps
# the servo off: a debugging session, not a flight (docs/firmware.md).
DEBUG_PORT ?= 1234
DEBUG_SERIAL ?= pty
debug: $(FW_ELF)
	@echo "gdb server on localhost:$(DEBUG_PORT), the core halted at reset. In another terminal:"
	@echo "  gdb-multiarch $(FW_ELF) -ex 'target remote localhost:$(DEBUG_PORT)'"
	@command -v gdb-multiarch >/dev/null 2>&1 || \
	    echo "  (gdb-multiarch is not installed: apt-get install gdb-multiarch)"
	@echo "Quit QEMU with gdb's 'kill', or Ctrl-C here."
	qemu-system-arm -M $($(FW_DEFAULT_BOARD)_QEMU_MACHINE) -nographic -monitor none \
	    -serial $(DEBUG_SERIAL) -S -gdb tcp:localhost:$(DEBUG_PORT) -kernel $(FW_ELF)

# qemu-test (tests/qemu-test.sh) and its part in `make test`: with both the
# cross compiler and QEMU installed it builds the images and runs; without
# them the script prints a notice and a 0/0 tally.
QEMU_TEST_DEPS := build/fw/roll.elf build/fw/roll-replay.elf build/fw/fault-probe.elf build/host/replaylog \
    build/host/fw_replay build/host/tlm_compare build/host/rollsim
QEMU_TEST := env QEMU_MACHINE=$($(FW_DEFAULT_BOARD)_QEMU_MACHINE) tests/qemu-test.sh
qemu-test: $(QEMU_TEST_DEPS)
	@$(QEMU_TEST)

ifneq ($(and $(shell command -v $(CROSS_CC) 2>/dev/null),$(shell command -v qemu-system-arm 2>/dev/null)),)
TEST_EXTRA_DEPS += $(QEMU_TEST_DEPS)
endif
TEST_EXTRA_RUNS += "$(QEMU_TEST)"
TEST_EXTRA_RUNS += "env FLASH_ADDRESS=$($(FW_DEFAULT_BOARD)_FLASH_ADDRESS) \
    OPENOCD_TARGET=$($(FW_DEFAULT_BOARD)_OPENOCD_TARGET) tests/fw_tools.sh"
