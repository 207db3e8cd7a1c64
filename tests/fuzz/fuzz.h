/*
 * Fuzz targets: one LLVMFuzzerTestOneInput per file, built two ways.
 *   make fuzz         clang, libFuzzer + ASan + UBSan (tests/fuzz/fuzz.mk)
 *   make test         gcc, replay_main.c feeding every file of the target's
 *                     corpus (tests/fuzz/corpus/NAME/), plain and ASan+UBSan
 * A target checks the properties every input must keep with FUZZ_REQUIRE:
 * under libFuzzer a broken property aborts (a finding, like a crash); in
 * the replay it is a failed check that names the corpus file.
 */
#ifndef TESTS_FUZZ_FUZZ_H
#define TESTS_FUZZ_FUZZ_H

#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The target's name: its corpus is tests/fuzz/corpus/<fuzz_target_name>. */
extern const char fuzz_target_name[];

void fuzz_require(int ok, const char *file, int line, const char *expr);

#define FUZZ_REQUIRE(cond) fuzz_require((cond) ? 1 : 0, __FILE__, __LINE__, #cond)

#endif
