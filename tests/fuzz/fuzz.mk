# Fuzz targets (tests/fuzz/fuzz.h): each is replayed over its corpus by
# make test (gcc, plain and ASan+UBSan, tests/fuzz/replay_main.c), and run
# under libFuzzer by
#
#   make fuzz [FUZZ_SECONDS=600] [FUZZ_TARGETS="riglog ..."]   (make -j2 fuzz: two at a time)
#   make fuzz-merge     add what the runs found interesting to the corpora, minimised
#
# The libFuzzer build needs clang and libclang-rt-14-dev (Debian); the
# replay needs only gcc. Findings land in build/fuzz/findings/.

FUZZ_CC := clang
FUZZ_SECONDS := 60
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_CFLAGS := -std=c11 -Wall -Wextra -Wno-unused-parameter -O1 -g -fno-math-errno -ffp-contract=off -MMD -MP \
    $(FUZZ_SAN) -fsanitize=fuzzer-no-link

FUZZ_HOST_IO := host-sim/numtext.c host-sim/textlines.c host-sim/atomic_file.c

ALL_FUZZ_TARGETS := riglog paramfile telemetry decode commands console_reply
fuzz_riglog_SRCS := tests/fuzz/fuzz_riglog.c host-sim/riglog.c $(FUZZ_HOST_IO)
fuzz_paramfile_SRCS := tests/fuzz/fuzz_paramfile.c host-sim/paramfile.c $(FUZZ_HOST_IO) $(MODEL_SRCS)
fuzz_telemetry_SRCS := tests/fuzz/fuzz_telemetry.c $(FW_CODEC_SRCS)
fuzz_decode_SRCS := tests/fuzz/fuzz_decode.c host-sim/decode.c host-sim/riglog.c $(FUZZ_HOST_IO) \
    $(FW_CODEC_SRCS)
fuzz_commands_SRCS := tests/fuzz/fuzz_commands.c $(FW_APP_SRCS) $(HAL_HOST_SRCS) $(MODEL_SRCS) \
    tests/fw_plant.c
fuzz_console_reply_SRCS := tests/fuzz/fuzz_console_reply.c host-sim/console_reply.c
FUZZ_TARGETS := $(ALL_FUZZ_TARGETS)
# The app-level command target counts hits per edge into thousands of
# features; its corpus keeps one input per new edge instead.
FUZZ_MERGE_FLAGS_commands := -use_counters=0

# The corpus replays, as ordinary tests of both host variants.
define fuzz_replay
TESTS += fuzz_replay_$(1)
fuzz_replay_$(1)_SRCS := $$(fuzz_$(1)_SRCS) tests/fuzz/replay_main.c tests/harness.c
endef
$(foreach t,$(ALL_FUZZ_TARGETS),$(eval $(call fuzz_replay,$(t))))

build/fuzz/obj/%.o: %.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(call includes_of,$<) -c $< -o $@

define fuzz_target
build/fuzz/fuzz_$(1): $$(patsubst %.c,build/fuzz/obj/%.o,$$(fuzz_$(1)_SRCS) tests/fuzz/fuzz_abort.c)
	$$(FUZZ_CC) $$(FUZZ_SAN) -fsanitize=fuzzer -o $$@ $$^ -lm

.PHONY: fuzz-run-$(1) fuzz-merge-$(1)
fuzz-run-$(1): build/fuzz/fuzz_$(1)
	@mkdir -p build/fuzz/new/$(1) build/fuzz/findings
	build/fuzz/fuzz_$(1) -max_total_time=$$(FUZZ_SECONDS) -print_final_stats=1 \
	    -artifact_prefix=build/fuzz/findings/$(1)- \
	    $$(if $$(wildcard tests/fuzz/$(1).dict),-dict=tests/fuzz/$(1).dict) \
	    build/fuzz/new/$(1) tests/fuzz/corpus/$(1) 2>&1 | tee build/fuzz/$(1).log | \
	    grep -E '^(#[0-9]+.*(DONE|NEW)|stat::|==[0-9]+==|SUMMARY|.*property broken)' | tail -n 12

fuzz-merge-$(1): build/fuzz/fuzz_$(1)
	@mkdir -p build/fuzz/new/$(1)
	build/fuzz/fuzz_$(1) -merge=1 $$(FUZZ_MERGE_FLAGS_$(1)) tests/fuzz/corpus/$(1) build/fuzz/new/$(1)
endef
$(foreach t,$(ALL_FUZZ_TARGETS),$(eval $(call fuzz_target,$(t))))

.PHONY: fuzz fuzz-merge
fuzz: $(addprefix fuzz-run-,$(FUZZ_TARGETS))
fuzz-merge: $(addprefix fuzz-merge-,$(FUZZ_TARGETS))
