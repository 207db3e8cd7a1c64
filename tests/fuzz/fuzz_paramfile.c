/*
 * The parameter-file reader on arbitrary bytes. Every input is either
 * rejected with "name:line: reason", or accepted; an accepted set goes
 * through model_params_validate (no UB, whatever the numbers), and writing
 * it and reading it back gives the same bits (the writer's round-trip
 * promise, paramfile.c).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzz.h"
#include "model.h"
#include "paramfile.h"

const char fuzz_target_name[] = "paramfile";

#define NAME "fuzz.params"
#define DT_S 1e-3

static char scratch_dir[64];
static char scratch_path[128];

static void remove_scratch(void)
{
    unlink(scratch_path);
    rmdir(scratch_dir);
}

/* A private folder for the round trip, made once, removed at exit. */
static const char *scratch_file(void)
{
    if (scratch_dir[0] == '\0') {
        const char *base = getenv("TMPDIR");
        snprintf(scratch_dir, sizeof scratch_dir, "%s/fuzz_paramfile.XXXXXX",
                 base != NULL && base[0] != '\0' && strlen(base) < 32 ? base : "/tmp");
        if (mkdtemp(scratch_dir) == NULL) {
            scratch_dir[0] = '\0';
            return NULL;
        }
        snprintf(scratch_path, sizeof scratch_path, "%s/p.params", scratch_dir);
        atexit(remove_scratch);
    }
    return scratch_path;
}

static int same_params(const model_params *a, const model_params *b)
{
    return memcmp(a, b, sizeof *a) == 0;
}

static void round_trip(const model_params *p)
{
    const char *path = scratch_file();
    FUZZ_REQUIRE(path != NULL);
    if (path == NULL) {
        return;
    }
    char err[PARAMFILE_ERR_LEN];
    if (paramfile_write(path, p, "fuzz round trip", err) != 0) {
        /* The writer refuses some sets; then it must say why. */
        FUZZ_REQUIRE(err[0] != '\0');
        return;
    }
    model_params back;
    memset(&back, 0, sizeof back);
    const int rc = paramfile_read(path, &back, err);
    FUZZ_REQUIRE(rc == 0);
    FUZZ_REQUIRE(rc != 0 || same_params(p, &back));
    unlink(path);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    model_params p;
    /* Padding bytes included, so that the round trip can compare with memcmp. */
    memset(&p, 0, sizeof p);
    char err[PARAMFILE_ERR_LEN];
    memset(err, 'x', sizeof err);
    const int rc = paramfile_parse(NAME, (const char *)data, size, &p, err);
    FUZZ_REQUIRE(rc == 0 || rc == -1);
    if (rc != 0) {
        FUZZ_REQUIRE(memchr(err, '\0', sizeof err) != NULL);
        FUZZ_REQUIRE(strncmp(err, NAME ":", strlen(NAME ":")) == 0);
        const char *reason = strstr(err, ": ");
        FUZZ_REQUIRE(reason != NULL && reason[2] != '\0');
        return 0;
    }
    const int valid = model_params_validate(&p, DT_S);
    FUZZ_REQUIRE(valid <= 0);
    round_trip(&p);
    return 0;
}
