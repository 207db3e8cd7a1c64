/*
 * Corpus replay without libFuzzer: every regular file of the corpus folder
 * (argument 1, default tests/fuzz/corpus/<target>) is fed to the target in
 * a heap buffer of exactly its size, so that under ASan a read one byte
 * past the input is caught as it would be by libFuzzer. The whole corpus
 * is one test; a broken property names the file.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz.h"
#include "harness.h"

#define MAX_INPUTS 4096
#define MAX_INPUT_BYTES (16u << 20)

static char *inputs[MAX_INPUTS];
static size_t n_inputs;
static const char *current_path;

void fuzz_require(int ok, const char *file, int line, const char *expr)
{
    if (!harness_check(ok != 0, file, line, expr)) {
        fprintf(stderr, "    on %s\n", current_path);
    }
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void replay_one(void)
{
    FILE *f = fopen(current_path, "rb");
    if (f == NULL) {
        CHECK(!"the corpus file opens");
        return;
    }
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || st.st_size < 0 ||
        (unsigned long long)st.st_size > MAX_INPUT_BYTES) {
        fclose(f);
        CHECK(!"the corpus file has a size within MAX_INPUT_BYTES");
        return;
    }
    const size_t size = (size_t)st.st_size;
    /* malloc(0) may return NULL: keep one byte of room, never read. */
    uint8_t *data = malloc(size > 0 ? size : 1);
    if (data == NULL) {
        fclose(f);
        CHECK(!"memory for the input");
        return;
    }
    const size_t got = fread(data, 1, size, f);
    fclose(f);
    if (got == size) {
        (void)LLVMFuzzerTestOneInput(data, size);
    } else {
        CHECK(!"the whole corpus file reads");
    }
    free(data);
}

static void replay_corpus(void)
{
    CHECK(n_inputs > 0);
    for (size_t i = 0; i < n_inputs; ++i) {
        current_path = inputs[i];
        replay_one();
    }
}

int main(int argc, char **argv)
{
    char dir[512];
    if (argc > 1) {
        snprintf(dir, sizeof dir, "%s", argv[1]);
    } else {
        snprintf(dir, sizeof dir, "tests/fuzz/corpus/%s", fuzz_target_name);
    }
    DIR *d = opendir(dir);
    if (d == NULL) {
        fprintf(stderr, "%s: cannot open the corpus\n", dir);
        return 1;
    }
    size_t n = 0;
    const struct dirent *e;
    while ((e = readdir(d)) != NULL && n < MAX_INPUTS) {
        char path[1024];
        struct stat st;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) {
            inputs[n] = strdup(path);
            if (inputs[n] != NULL) {
                n++;
            }
        }
    }
    closedir(d);
    qsort(inputs, n, sizeof inputs[0], by_name);
    n_inputs = n;
    harness_run(dir, replay_corpus);
    printf("  %zu inputs of %s replayed\n", n, dir);
    for (size_t i = 0; i < n; ++i) {
        free(inputs[i]);
    }
    char suite[64];
    snprintf(suite, sizeof suite, "fuzz_replay_%s", fuzz_target_name);
    return harness_finish(suite);
}
