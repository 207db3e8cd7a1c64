/* Atomic output files: commit replaces the target whole, abort leaves no
 * trace, and nothing but the target remains in the directory. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "harness.h"

static char dir[64], target[128];

static int entries(void)
{
    DIR *d = opendir(dir);
    int n = 0;
    for (struct dirent *e; d != NULL && (e = readdir(d)) != NULL;) {
        n += e->d_name[0] != '.';
    }
    if (d != NULL) {
        closedir(d);
    }
    return n;
}

static int contents_are(const char *want)
{
    char buf[64] = "";
    FILE *f = fopen(target, "r");
    if (f == NULL) {
        return 0;
    }
    const size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return strcmp(buf, want) == 0;
}

static void test_commit_replaces(void)
{
    atomic_file af;
    FILE *f = atomic_open(&af, target);
    CHECK(f != NULL);
    fputs("first\n", f);
    CHECK(access(target, F_OK) != 0); /* invisible until committed */
    CHECK_EQ_INT(atomic_commit(&af), 0);
    CHECK(contents_are("first\n"));
    struct stat st;
    CHECK(stat(target, &st) == 0 && (st.st_mode & 0777) == 0644); /* umask 022 */

    f = atomic_open(&af, target);
    fputs("second\n", f);
    CHECK(contents_are("first\n")); /* the old file stays whole until the rename */
    CHECK_EQ_INT(atomic_commit(&af), 0);
    CHECK(contents_are("second\n"));
    CHECK_EQ_INT(entries(), 1);
}

static void test_abort_leaves_nothing(void)
{
    atomic_file af;
    FILE *f = atomic_open(&af, target);
    fputs("never\n", f);
    atomic_abort(&af);
    CHECK(contents_are("second\n"));
    CHECK_EQ_INT(entries(), 1);
}

static void test_open_errors(void)
{
    atomic_file af;
    errno = 0;
    CHECK(atomic_open(&af, "/nonexistent-dir/x") == NULL);
    CHECK_EQ_INT(errno, ENOENT);
    static char long_path[5000];
    memset(long_path, 'a', sizeof long_path - 1);
    errno = 0;
    CHECK(atomic_open(&af, long_path) == NULL);
    CHECK_EQ_INT(errno, ENAMETOOLONG);
    /* a failed commit (the target is a directory) removes the temporary */
    char sub[160];
    snprintf(sub, sizeof sub, "%s/sub", dir);
    CHECK(mkdir(sub, 0755) == 0);
    CHECK(atomic_open(&af, sub) != NULL);
    fputs("x", af.f);
    CHECK_EQ_INT(atomic_commit(&af), -1);
    CHECK_EQ_INT(entries(), 2);
    rmdir(sub);
}

int main(void)
{
    umask(022);
    strcpy(dir, "/tmp/test_atomic_file.XXXXXX");
    if (mkdtemp(dir) == NULL) {
        return 1;
    }
    snprintf(target, sizeof target, "%s/out.txt", dir);
    RUN_TEST(test_commit_replaces);
    RUN_TEST(test_abort_leaves_nothing);
    RUN_TEST(test_open_errors);
    unlink(target);
    rmdir(dir);
    return harness_finish("test_atomic_file");
}
