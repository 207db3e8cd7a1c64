/*
 * Atomic output: write beside the target (same directory, so rename() is
 * atomic on POSIX file systems), fsync, rename, then fsync the directory so
 * that the rename itself survives a crash.
 *
 * The temporary files open at any moment are listed, and SIGINT, SIGTERM
 * and SIGHUP (where the program left them at their default) remove them
 * before the process ends: an interrupted run leaves neither a half-written
 * target nor a stray temporary. SIGKILL cannot be caught; then the
 * temporary stays, under its NAME.tmp-XXXXXX name, and the target is intact.
 */
#define _POSIX_C_SOURCE 200809L
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define ATOMIC_MAX_OPEN 16

static const char *volatile open_tmp[ATOMIC_MAX_OPEN];

static void remove_open_and_die(int sig)
{
    for (size_t i = 0; i < ATOMIC_MAX_OPEN; ++i) {
        const char *tmp = open_tmp[i];
        if (tmp != NULL) {
            unlink(tmp);
        }
    }
    signal(sig, SIG_DFL);
    raise(sig);
}

static void catch_interrupts_once(void)
{
    static int installed;
    if (installed) {
        return;
    }
    installed = 1;
    const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; ++i) {
        struct sigaction old;
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_DFL) {
            struct sigaction sa;
            memset(&sa, 0, sizeof sa);
            sa.sa_handler = remove_open_and_die;
            sigemptyset(&sa.sa_mask);
            sigaction(sigs[i], &sa, NULL);
        }
    }
}

static void list_open(const char *tmp)
{
    for (size_t i = 0; i < ATOMIC_MAX_OPEN; ++i) {
        if (open_tmp[i] == NULL) {
            open_tmp[i] = tmp;
            return;
        }
    }
}

static void unlist_open(const char *tmp)
{
    for (size_t i = 0; i < ATOMIC_MAX_OPEN; ++i) {
        if (open_tmp[i] == tmp) {
            open_tmp[i] = NULL;
        }
    }
}

FILE *atomic_open(atomic_file *af, const char *path)
{
    af->f = NULL;
    af->path[0] = '\0';
    af->tmp[0] = '\0';
    const size_t len = strlen(path);
    if (len == 0 || len >= sizeof af->path) {
        errno = len == 0 ? ENOENT : ENAMETOOLONG;
        return NULL;
    }
    memcpy(af->path, path, len + 1);
    snprintf(af->tmp, sizeof af->tmp, "%s.tmp-XXXXXX", path);
    catch_interrupts_once();
    const int fd = mkstemp(af->tmp);
    if (fd < 0) {
        af->tmp[0] = '\0';
        return NULL;
    }
    list_open(af->tmp);
    /* mkstemp creates 0600; the result should look like any other output. */
    const mode_t mask = umask(022);
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0) {
        const int saved = errno;
        close(fd);
        unlist_open(af->tmp);
        unlink(af->tmp);
        errno = saved;
        return NULL;
    }
    af->f = fdopen(fd, "w");
    if (af->f == NULL) {
        const int saved = errno;
        close(fd);
        unlist_open(af->tmp);
        unlink(af->tmp);
        errno = saved;
    }
    return af->f;
}

static void sync_directory_of(const char *path)
{
    char dir[4096];
    const char *slash = strrchr(path, '/');
    if (slash == NULL) {
        strcpy(dir, ".");
    } else if (slash == path) {
        strcpy(dir, "/");
    } else {
        const size_t n = (size_t)(slash - path);
        memcpy(dir, path, n);
        dir[n] = '\0';
    }
    const int fd = open(dir, O_RDONLY);
    if (fd >= 0) {
        /* Best effort: some file systems refuse fsync on a directory. */
        (void)fsync(fd);
        close(fd);
    }
}

int atomic_commit(atomic_file *af)
{
    if (af->f == NULL) {
        errno = EBADF;
        return -1;
    }
    int failed = ferror(af->f) || fflush(af->f) != 0 || fsync(fileno(af->f)) != 0;
    int saved = errno;
    if (fclose(af->f) != 0 && !failed) {
        failed = 1;
        saved = errno;
    }
    af->f = NULL;
    if (!failed && rename(af->tmp, af->path) != 0) {
        failed = 1;
        saved = errno;
    }
    unlist_open(af->tmp);
    if (failed) {
        unlink(af->tmp);
        af->tmp[0] = '\0';
        errno = saved != 0 ? saved : EIO;
        return -1;
    }
    af->tmp[0] = '\0';
    sync_directory_of(af->path);
    return 0;
}

void atomic_abort(atomic_file *af)
{
    if (af->f != NULL) {
        fclose(af->f);
        af->f = NULL;
    }
    if (af->tmp[0] != '\0') {
        unlist_open(af->tmp);
        unlink(af->tmp);
        af->tmp[0] = '\0';
    }
}
