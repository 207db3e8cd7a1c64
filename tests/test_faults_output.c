/*
 * Output files under faults: a full disk, a missing or wrong directory, a
 * process killed in the middle of a long write. Each writer (rig log,
 * parameter file, SVG plot) must fail with a message naming the file,
 * leave the previous file byte for byte as it was, and leave no temporary
 * file behind when it returns; a killed writer leaves the target intact.
 *
 * A full disk is RLIMIT_FSIZE in a child process: writes past the limit
 * fail with EFBIG, which reaches the writer exactly as ENOSPC would (and
 * works as root, which a read-only directory would not).
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "harness.h"
#include "model.h"
#include "paramfile.h"
#include "riglog.h"
#include "svgplot.h"

static char dir[64];

static const char previous[] = "previous content, complete\n";

static void path_in_dir(char *out, size_t cap, const char *name)
{
    snprintf(out, cap, "%s/%s", dir, name);
}

static void put_previous(const char *path)
{
    FILE *f = fopen(path, "w");
    if (f != NULL) {
        fputs(previous, f);
        fclose(f);
    }
}

static int file_is_previous(const char *path)
{
    char buf[sizeof previous + 8];
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return 0;
    }
    const size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    return n == strlen(previous) && memcmp(buf, previous, n) == 0;
}

/* Files in the test directory other than the named ones. */
static int stray_files(const char *keep1, const char *keep2)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        return -1;
    }
    int n = 0;
    const struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        if ((keep1 && strcmp(e->d_name, keep1) == 0) || (keep2 && strcmp(e->d_name, keep2) == 0)) {
            continue;
        }
        fprintf(stderr, "    stray file: %s\n", e->d_name);
        n++;
    }
    closedir(d);
    return n;
}

static void remove_all(void)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        return;
    }
    const struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
            char p[512];
            path_in_dir(p, sizeof p, e->d_name);
            unlink(p);
        }
    }
    closedir(d);
}

/* A log of n samples at 1 kHz with phi_rad (full-precision text: ~40 bytes
 * per row). */
static int make_log(riglog *log, size_t n)
{
    if (riglog_alloc(log, n) != 0) {
        return -1;
    }
    log->sample_hz = 1000.0;
    log->encoder_cpr = 0;
    log->sigma0_rad = NAN;
    log->u_inf_mps = NAN;
    for (size_t i = 0; i < n; ++i) {
        log->t_s[i] = (double)i * 1e-3;
        log->phi_rad[i] = -1.12 * cos(0.37 * (double)i) / (1.0 + 1e-3 * (double)i);
        log->u_Nm[i] = 1e-3 * sin(0.11 * (double)i);
    }
    return 0;
}

/*
 * Run one writer in a child with the file-size limit set; the child's exit
 * status is 0 when the writer returned 0, 1 when it returned -1 with a
 * message that names the path, 2 when it returned -1 without one.
 */
enum writer { WRITE_RIGLOG, WRITE_PARAMS, WRITE_SVG };

static int write_in_child(enum writer w, const char *path, rlim_t fsize_limit, const riglog *log)
{
    fflush(NULL);
    const pid_t pid = fork();
    if (pid < 0) {
        return -1;
    }
    if (pid == 0) {
        signal(SIGXFSZ, SIG_IGN);
        const struct rlimit lim = {fsize_limit, fsize_limit};
        if (fsize_limit != RLIM_INFINITY && setrlimit(RLIMIT_FSIZE, &lim) != 0) {
            _exit(3);
        }
        char err[512] = "";
        int rc = -1;
        if (w == WRITE_RIGLOG) {
            rc = riglog_write(path, log, err);
        } else if (w == WRITE_PARAMS) {
            model_params p;
            model_preset("poly5_ic1", &p);
            rc = paramfile_write(path, &p, "test", err);
        } else {
            const svg_series s = {log->t_s, log->phi_rad, log->n, "phi", NULL, 0};
            const svg_panel panel = {"roll angle (rad)", &s, 1, 0};
            const svg_figure fig = {"test", "time (s)", &panel, 1};
            rc = svg_write(path, &fig);
            snprintf(err, sizeof err, "%s: %s", path, strerror(errno));
        }
        if (rc == 0) {
            _exit(0);
        }
        _exit(strstr(err, path) != NULL ? 1 : 2);
    }
    int status;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) {
        return -1;
    }
    return WEXITSTATUS(status);
}

static void check_full_disk(enum writer w, const char *name, rlim_t limit, size_t n)
{
    riglog log;
    if (!CHECK(make_log(&log, n) == 0)) {
        return;
    }
    char path[256];
    path_in_dir(path, sizeof path, name);
    put_previous(path);
    CHECK_EQ_INT(write_in_child(w, path, limit, &log), 1);
    CHECK(file_is_previous(path));
    CHECK_EQ_INT(stray_files(name, NULL), 0);
    /* The same write without the limit succeeds and replaces the file: the
     * failure above was the disk, not the data. */
    CHECK_EQ_INT(write_in_child(w, path, RLIM_INFINITY, &log), 0);
    CHECK(!file_is_previous(path));
    CHECK_EQ_INT(stray_files(name, NULL), 0);
    riglog_free(&log);
    remove_all();
}

static void test_full_disk_riglog(void)
{
    check_full_disk(WRITE_RIGLOG, "run.csv", 64 * 1024, 20000);
}

static void test_full_disk_paramfile(void)
{
    check_full_disk(WRITE_PARAMS, "fit.params", 200, 10);
}

static void test_full_disk_svg(void)
{
    check_full_disk(WRITE_SVG, "plot.svg", 4096, 5000);
}

/* The target's directory does not exist, or is a regular file. */
static void test_bad_directory(void)
{
    riglog log;
    if (!CHECK(make_log(&log, 10) == 0)) {
        return;
    }
    char path[256];
    path_in_dir(path, sizeof path, "missing/run.csv");
    CHECK_EQ_INT(write_in_child(WRITE_RIGLOG, path, RLIM_INFINITY, &log), 1);
    CHECK_EQ_INT(write_in_child(WRITE_PARAMS, path, RLIM_INFINITY, &log), 1);
    char file[256];
    path_in_dir(file, sizeof file, "plain");
    put_previous(file);
    path_in_dir(path, sizeof path, "plain/run.csv");
    CHECK_EQ_INT(write_in_child(WRITE_RIGLOG, path, RLIM_INFINITY, &log), 1);
    CHECK(file_is_previous(file));
    CHECK_EQ_INT(stray_files("plain", NULL), 0);
    riglog_free(&log);
    remove_all();
}

/* The target is a directory: the rename fails after the whole write; the
 * temporary file must go and the directory stay. */
static void test_target_is_directory(void)
{
    riglog log;
    if (!CHECK(make_log(&log, 100) == 0)) {
        return;
    }
    char path[256];
    path_in_dir(path, sizeof path, "out.csv");
    CHECK(mkdir(path, 0755) == 0);
    char inner[300];
    snprintf(inner, sizeof inner, "%s/keep", path);
    put_previous(inner);
    CHECK_EQ_INT(write_in_child(WRITE_RIGLOG, path, RLIM_INFINITY, &log), 1);
    CHECK_EQ_INT(write_in_child(WRITE_PARAMS, path, RLIM_INFINITY, &log), 1);
    CHECK(file_is_previous(inner));
    CHECK_EQ_INT(stray_files("out.csv", NULL), 0);
    unlink(inner);
    rmdir(path);
    riglog_free(&log);
    remove_all();
}

static long size_of_temp(const char *name)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        return -1;
    }
    long size = -1;
    const struct dirent *e;
    const size_t len = strlen(name);
    while ((e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, name, len) == 0 && strncmp(e->d_name + len, ".tmp-", 5) == 0) {
            char p[512];
            struct stat st;
            path_in_dir(p, sizeof p, e->d_name);
            if (stat(p, &st) == 0) {
                size = (long)st.st_size;
            }
        }
    }
    closedir(d);
    return size;
}

/*
 * Signal the writer of a long log once it has written a megabyte: the
 * target keeps its previous content. SIGKILL leaves only a file whose name
 * says it is temporary ("NAME.tmp-XXXXXX"), never a truncated NAME;
 * SIGTERM and SIGINT leave nothing at all.
 */
static void killed_mid_write(int sig)
{
    char path[256];
    path_in_dir(path, sizeof path, "long.csv");
    put_previous(path);
    riglog log;
    if (!CHECK(make_log(&log, 2000000) == 0)) {
        return;
    }
    fflush(NULL);
    const pid_t pid = fork();
    if (pid == 0) {
        char err[RIGLOG_ERR_LEN];
        _exit(riglog_write(path, &log, err) == 0 ? 0 : 1);
    }
    int killed = 0;
    for (int i = 0; i < 20000 && pid > 0; ++i) { /* at most 20 s */
        if (size_of_temp("long.csv") > (1L << 20)) {
            kill(pid, sig);
            killed = 1;
            break;
        }
        const struct timespec ms = {0, 1000000};
        nanosleep(&ms, NULL);
    }
    int status = 0;
    if (pid > 0) {
        if (!killed) {
            kill(pid, SIGKILL);
        }
        waitpid(pid, &status, 0);
    }
    CHECK(killed);
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == sig);
    CHECK(file_is_previous(path));
    if (sig != SIGKILL) {
        CHECK_EQ_INT(stray_files("long.csv", NULL), 0);
    }
    riglog_free(&log);
    remove_all();
}

static void test_killed_mid_write(void)
{
    killed_mid_write(SIGKILL);
}

static void test_terminated_mid_write(void)
{
    killed_mid_write(SIGTERM);
    killed_mid_write(SIGINT);
}

int main(void)
{
    snprintf(dir, sizeof dir, "%s/faults_output.XXXXXX",
             getenv("TMPDIR") != NULL && strlen(getenv("TMPDIR")) < 40 ? getenv("TMPDIR") : "/tmp");
    if (mkdtemp(dir) == NULL) {
        perror("mkdtemp");
        return 1;
    }
    RUN_TEST(test_full_disk_riglog);
    RUN_TEST(test_full_disk_paramfile);
    RUN_TEST(test_full_disk_svg);
    RUN_TEST(test_bad_directory);
    RUN_TEST(test_target_is_directory);
    RUN_TEST(test_killed_mid_write);
    RUN_TEST(test_terminated_mid_write);
    remove_all();
    rmdir(dir);
    return harness_finish("test_faults_output");
}
