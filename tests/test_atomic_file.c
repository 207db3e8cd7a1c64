/* Atomic output files: commit replaces the target whole, abort leaves no
 * trace, and nothing but the target remains in the directory; links,
 * devices and FIFOs are written through, not replaced; an output that is an
 * input is refused; a set of files moves into place only when complete. */
#define _XOPEN_SOURCE 700
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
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

static int file_is(const char *path, const char *want)
{
    char buf[64] = "";
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return 0;
    }
    const size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return strcmp(buf, want) == 0;
}

static int contents_are(const char *want)
{
    return file_is(target, want);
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
    /* a directory is refused at once, and nothing is created */
    char sub[160];
    snprintf(sub, sizeof sub, "%s/sub", dir);
    CHECK(mkdir(sub, 0755) == 0);
    errno = 0;
    CHECK(atomic_open(&af, sub) == NULL);
    CHECK_EQ_INT(errno, EISDIR);
    CHECK_EQ_INT(entries(), 2);
    rmdir(sub);
}

static int write_through(const char *path, const char *text)
{
    atomic_file af;
    FILE *f = atomic_open(&af, path);
    if (f == NULL) {
        return -1;
    }
    fputs(text, f);
    return atomic_commit(&af);
}

static void test_existing_mode_kept(void)
{
    CHECK(chmod(target, 0600) == 0);
    CHECK_EQ_INT(write_through(target, "private\n"), 0);
    struct stat st;
    CHECK(stat(target, &st) == 0 && (st.st_mode & 07777) == 0600);
    CHECK(chmod(target, 0644) == 0);
}

/* The link stays a link; its target, in another directory, gets the data,
 * atomically (the old target stays whole until the rename). */
static void test_symlink_target_replaced(void)
{
    char sub[160], real[200], link[200];
    snprintf(sub, sizeof sub, "%s/elsewhere", dir);
    snprintf(real, sizeof real, "%s/real.txt", sub);
    snprintf(link, sizeof link, "%s/link.txt", dir);
    CHECK(mkdir(sub, 0755) == 0);
    CHECK_EQ_INT(write_through(real, "old\n"), 0);
    CHECK(symlink("elsewhere/real.txt", link) == 0);
    CHECK_EQ_INT(write_through(link, "new\n"), 0);
    struct stat st;
    CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
    CHECK(file_is(real, "new\n"));
    /* a dangling link: its target is created */
    unlink(real);
    CHECK_EQ_INT(write_through(link, "created\n"), 0);
    CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
    CHECK(file_is(real, "created\n"));
    unlink(link);
    unlink(real);
    rmdir(sub);
}

/* A character device (a private copy of /dev/null where mknod is allowed)
 * stays a device. */
static void test_device_written_directly(void)
{
    char node[200];
    snprintf(node, sizeof node, "%s/null", dir);
    const char *path = mknod(node, S_IFCHR | 0666, makedev(1, 3)) == 0 ? node : "/dev/null";
    CHECK_EQ_INT(write_through(path, "into the void\n"), 0);
    struct stat st;
    CHECK(lstat(path, &st) == 0 && S_ISCHR(st.st_mode));
    if (path == node) {
        unlink(node);
    }
    CHECK_EQ_INT(entries(), 1);
}

static void test_fifo_written_directly(void)
{
    char fifo[200];
    snprintf(fifo, sizeof fifo, "%s/fifo", dir);
    CHECK(mkfifo(fifo, 0644) == 0);
    const int rd = open(fifo, O_RDONLY | O_NONBLOCK);
    CHECK(rd >= 0);
    CHECK_EQ_INT(write_through(fifo, "through the pipe\n"), 0);
    char buf[64] = "";
    const ssize_t n = read(rd, buf, sizeof buf - 1);
    CHECK(n == (ssize_t)strlen("through the pipe\n") && memcmp(buf, "through the pipe\n", (size_t)n) == 0);
    close(rd);
    struct stat st;
    CHECK(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
    unlink(fifo);
}

static void test_outputs_distinct(void)
{
    char link[200], fresh[200], fresh_too[220];
    snprintf(link, sizeof link, "%s/alias.txt", dir);
    snprintf(fresh, sizeof fresh, "%s/new.svg", dir);
    snprintf(fresh_too, sizeof fresh_too, "%s/../%s/new.svg", dir, strrchr(dir, '/') + 1);
    CHECK(symlink("out.txt", link) == 0);
    const char *in[] = {target};
    const char *same[] = {link};
    CHECK_EQ_INT(atomic_check_distinct("test", in, 1, same, 1), -1);
    const char *hard[] = {target};
    CHECK_EQ_INT(atomic_check_distinct("test", in, 1, hard, 1), -1);
    /* two outputs to one path that does not exist yet */
    const char *two[] = {fresh, fresh_too};
    CHECK_EQ_INT(atomic_check_distinct("test", NULL, 0, two, 2), -1);
    const char *fine[] = {fresh, "-", "/dev/null", "/dev/null"};
    CHECK_EQ_INT(atomic_check_distinct("test", in, 1, fine, 4), 0);
    unlink(link);
}

static void test_set_new_directory(void)
{
    char set_dir[160], a[200];
    snprintf(set_dir, sizeof set_dir, "%s/report", dir);
    atomic_set s;
    const char *tmp = atomic_set_begin(&s, set_dir);
    CHECK(tmp != NULL);
    snprintf(a, sizeof a, "%s/a.txt", tmp);
    CHECK_EQ_INT(write_through(a, "A\n"), 0);
    CHECK(access(set_dir, F_OK) != 0); /* nothing there until commit */
    CHECK_EQ_INT(atomic_set_commit(&s), 0);
    snprintf(a, sizeof a, "%s/a.txt", set_dir);
    CHECK(file_is(a, "A\n"));
    CHECK_EQ_INT(entries(), 2);
}

/* Into an existing directory: a failure keeps the old set, a commit
 * replaces it file by file and leaves other files alone. */
static void test_set_existing_directory(void)
{
    char set_dir[160], p[240], keep[240];
    snprintf(set_dir, sizeof set_dir, "%s/report", dir);
    snprintf(keep, sizeof keep, "%s/mine.txt", set_dir);
    CHECK_EQ_INT(write_through(keep, "user's\n"), 0);
    atomic_set s;
    const char *tmp = atomic_set_begin(&s, set_dir);
    CHECK(tmp != NULL);
    snprintf(p, sizeof p, "%s/a.txt", tmp);
    CHECK_EQ_INT(write_through(p, "half\n"), 0);
    atomic_set_abort(&s);
    snprintf(p, sizeof p, "%s/a.txt", set_dir);
    CHECK(file_is(p, "A\n"));
    tmp = atomic_set_begin(&s, set_dir);
    char q[240];
    snprintf(q, sizeof q, "%s/a.txt", tmp);
    CHECK_EQ_INT(write_through(q, "A2\n"), 0);
    snprintf(q, sizeof q, "%s/b.txt", tmp);
    CHECK_EQ_INT(write_through(q, "B2\n"), 0);
    CHECK(file_is(p, "A\n"));
    CHECK_EQ_INT(atomic_set_commit(&s), 0);
    CHECK(file_is(p, "A2\n"));
    snprintf(q, sizeof q, "%s/b.txt", set_dir);
    CHECK(file_is(q, "B2\n"));
    CHECK(file_is(keep, "user's\n"));
    int n = 0;
    DIR *d = opendir(set_dir);
    for (struct dirent *e; d != NULL && (e = readdir(d)) != NULL;) {
        n += e->d_name[0] != '.';
        CHECK(strncmp(e->d_name, ".rollsim", 8) != 0);
    }
    if (d != NULL) {
        closedir(d);
    }
    CHECK_EQ_INT(n, 3);
    unlink(p);
    unlink(q);
    unlink(keep);
    rmdir(set_dir);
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
    RUN_TEST(test_existing_mode_kept);
    RUN_TEST(test_symlink_target_replaced);
    RUN_TEST(test_device_written_directly);
    RUN_TEST(test_fifo_written_directly);
    RUN_TEST(test_outputs_distinct);
    RUN_TEST(test_set_new_directory);
    RUN_TEST(test_set_existing_directory);
    unlink(target);
    rmdir(dir);
    return harness_finish("test_atomic_file");
}
