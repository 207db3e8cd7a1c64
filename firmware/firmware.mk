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

FW_CC := arm-none-eabi-gcc
FW_OBJCOPY := arm-none-eabi-objcopy
FW_SIZE := arm-none-eabi-size
FW_ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
# What every board image compiles with (the M3's too, firmware_m3.mk),
# before its architecture and delay-line capacity.
FW_BASE_CFLAGS := -std=c11 $(WARN) -O2 -g -ffp-contract=off -fno-math-errno \
    -ffunction-sections -fdata-sections -fstack-usage -MMD -MP
FW_CFLAGS := $(FW_BASE_CFLAGS) $(FW_ARCH) -DMODEL_DELAY_CAPACITY=512u
FW_INCLUDES := -Imodel -Ihal -Ifirmware -Ihal/stm32f4
FW_LDSCRIPT := linker/stm32f405.ld
FW_LDFLAGS := $(FW_ARCH) -T $(FW_LDSCRIPT) -nostartfiles --specs=nano.specs -Wl,--gc-sections

# The application's sources are FW_APP_SRCS of firmware/fwapp.mk, which is
# included after this fragment: the image rules expand it a second time.
FW_COMMON_SRCS = firmware/startup.c firmware/main.c $(FW_APP_SRCS) $(MODEL_SRCS)
FW_BOARD_SRCS := $(wildcard hal/stm32f4/*.c)
# The emulator keeps every board driver QEMU models (clock fallback, UART,
# tick timer, NVIC) and replaces the encoder and the halt.
FW_REPLAY_SRCS := $(filter-out hal/stm32f4/encoder.c hal/stm32f4/halt.c,$(FW_BOARD_SRCS)) \
    $(wildcard hal/replay/*.c)

build/fw/obj/%.o: %.c firmware/firmware.mk
	@mkdir -p $(@D)
	$(FW_CC) $(FW_CFLAGS) $(FW_INCLUDES) -c $< -o $@

# QEMU's netduinoplus2 clocks TIM2..5 at 1 GHz whatever the RCC says.
build/fw/replay-obj/%.o: %.c firmware/firmware.mk
	@mkdir -p $(@D)
	$(FW_CC) $(FW_CFLAGS) $(FW_INCLUDES) -Ihal/replay -DSTM32_EMULATED_TIMER_HZ=1000000000u \
	    -c $< -o $@

# The stack check (tools/stack-depth.sh) takes the handlers from the image's
# vector table. FW_INDIRECT is the one list of the firmware's indirect calls,
# CALLER:TARGET (the stack gate, tests/gates.mk, reads it too): the tick
# interrupt calls the handler given to hal_tick_start, main.c's control_tick.
FW_INDIRECT := TIM5_IRQHandler:control_tick
STACK_DEPTH := tools/stack-depth.sh tools/stack-depth.awk
FW_HEAP_SYMBOLS := (^|[^A-Za-z0-9_])(_sbrk|_sbrk_r|malloc|_malloc_r|free|_free_r)([^A-Za-z0-9_]|$$)

# $(call fw_refuse_heap,ELF): the shell command that removes an image whose
# map links a heap (every board image: this one's and firmware_m3.mk's).
fw_refuse_heap = if grep -Eq '$(FW_HEAP_SYMBOLS)' $(1:.elf=.map); then \
    echo "$(1:.elf=.map): the image links a heap (malloc/_sbrk):"; \
    grep -En '$(FW_HEAP_SYMBOLS)' $(1:.elf=.map) | head; \
    rm -f $(1); exit 1; fi

# $(call fw_link,ELF,OBJECTS): link, write the map, refuse a heap, and
# bound the worst-case stack by the stack region (_stack_size): the report
# is ELF with .stack for .elf.
define fw_link
	@mkdir -p $(@D)
	$(FW_CC) $(FW_LDFLAGS) -Wl,-Map=$(1:.elf=.map) -o $(1) $(2) -lm
	@$(call fw_refuse_heap,$(1))
	@tools/stack-depth.sh -i '$(FW_INDIRECT)' -s hal_servo_off_I $(1) $(2:.o=.su) >$(1:.elf=.stack) || \
	    { cat $(1:.elf=.stack); rm -f $(1); exit 1; }; \
	echo "$(1): stack $$(tail -n 1 $(1:.elf=.stack))"
endef

.SECONDEXPANSION:
build/fw/roll.elf: $$(call objs,fw,$$(FW_COMMON_SRCS) $$(FW_BOARD_SRCS)) $(FW_LDSCRIPT) \
    $(STACK_DEPTH)
	$(call fw_link,$@,$(filter %.o,$^))

build/fw/roll-replay.elf: $$(patsubst %.c,build/fw/replay-obj/%.o,$$(FW_COMMON_SRCS) $$(FW_REPLAY_SRCS)) \
    $(FW_LDSCRIPT) $(STACK_DEPTH)
	$(call fw_link,$@,$(filter %.o,$^))

# A replay-backend image that fails on purpose (tests/fw_fault_probe.c):
# qemu-test checks the fault handlers' exit status.
FW_PROBE_SRCS := firmware/startup.c hal/stm32f4/c_runtime.c tests/fw_fault_probe.c hal/stm32f4/servo.c \
    hal/stm32f4/board_pins.c hal/stm32f4/clock.c hal/stm32f4/clock_f405.c hal/replay/halt.c \
    hal/replay/semihost.c
build/fw/fault-probe.elf: $(patsubst %.c,build/fw/replay-obj/%.o,$(FW_PROBE_SRCS)) $(FW_LDSCRIPT) \
    $(STACK_DEPTH)
	$(call fw_link,$@,$(filter %.o,$^))

build/fw/%.bin: build/fw/%.elf
	$(FW_OBJCOPY) -O binary --gap-fill 0xFF $< $@

build/fw/%.hex: build/fw/%.elf
	$(FW_OBJCOPY) -O ihex $< $@

.PHONY: firmware size hex flash debug qemu-test
hex: build/fw/roll.hex
firmware: build/fw/roll.elf build/fw/roll.bin build/fw/roll-replay.elf

# $(call fw_size_line,ELF): flash (the vectors, code, constants and the
# .data image) and RAM (.data, .bss and the stack region) of a board image,
# against the 1 MB and 128 KB the F405 and the F205xG both have.
fw_size_line = $(FW_SIZE) -A $(1) | awk -v elf=$(1) ' \
    $$1 ~ /^\.(isr_vector|text|ARM\.exidx)$$/ { flash += $$2 } \
    $$1 == ".data" { flash += $$2; ram += $$2 } \
    $$1 == ".bss" || $$1 == ".noinit" { ram += $$2 } $$1 == ".stack" { stack = $$2; ram += $$2 } \
    END { printf "%s: flash %d of 1048576 bytes, RAM %d of 131072 bytes (stack %d)\n", \
        elf, flash, ram, stack }'

size: build/fw/roll.elf build/fw/roll-replay.elf
	$(FW_SIZE) $^
	@for elf in $^; do $(call fw_size_line,$$elf); done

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
flash_image := build/fw/roll.bin
flash_args := --reset write build/fw/roll.bin 0x08000000
else ifeq ($(FLASH_TOOL),openocd)
flash_program := $(OPENOCD)
flash_package := openocd
flash_image := build/fw/roll.elf
flash_args := -f interface/stlink.cfg -f target/stm32f4x.cfg \
    -c "program build/fw/roll.elf verify reset exit"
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

# make debug: roll.elf on QEMU's STM32F405 board, halted at the reset
# vector, its gdb server on DEBUG_PORT; USART1 to DEBUG_SERIAL (a pty that
# `rollsim console` or a terminal can open; `null` drops it). QEMU does not
# model the encoder inputs, so the image latches its encoder fault and keeps
# the servo off: a debugging session, not a flight (docs/firmware.md).
DEBUG_PORT ?= 1234
DEBUG_SERIAL ?= pty
debug: build/fw/roll.elf
	@echo "gdb server on localhost:$(DEBUG_PORT), the core halted at reset. In another terminal:"
	@echo "  gdb-multiarch build/fw/roll.elf -ex 'target remote localhost:$(DEBUG_PORT)'"
	@command -v gdb-multiarch >/dev/null 2>&1 || \
	    echo "  (gdb-multiarch is not installed: apt-get install gdb-multiarch)"
	@echo "Quit QEMU with gdb's 'kill', or Ctrl-C here."
	qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial $(DEBUG_SERIAL) \
	    -S -gdb tcp:localhost:$(DEBUG_PORT) -kernel build/fw/roll.elf

# qemu-test (tests/qemu-test.sh) and its part in `make test`: with both the
# cross compiler and QEMU installed it builds the images and runs; without
# them the script prints a notice and a 0/0 tally.
QEMU_TEST_DEPS := build/fw/roll.elf build/fw/roll-replay.elf build/fw/fault-probe.elf build/host/replaylog \
    build/host/fw_replay build/host/tlm_compare build/host/rollsim
qemu-test: $(QEMU_TEST_DEPS)
	@tests/qemu-test.sh

ifneq ($(and $(shell command -v $(FW_CC) 2>/dev/null),$(shell command -v qemu-system-arm 2>/dev/null)),)
TEST_EXTRA_DEPS += $(QEMU_TEST_DEPS)
endif
TEST_EXTRA_RUNS += tests/qemu-test.sh
TEST_EXTRA_RUNS += tests/fw_tools.sh
