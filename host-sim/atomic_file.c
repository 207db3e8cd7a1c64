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
#define _XOPEN_SOURCE 700
#include "atomic_file.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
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

/* dirname of path into out ("." when there is no slash). */
static int directory_of(const char *path, char out[ATOMIC_PATH_MAX])
{
    const char *slash = strrchr(path, '/');
    if (slash == NULL) {
        strcpy(out, ".");
        return 0;
    }
    const size_t n = slash == path ? 1u : (size_t)(slash - path);
    if (n >= ATOMIC_PATH_MAX) {
        errno = ENAMETOOLONG;
        return -1;
    }
    memcpy(out, path, n);
    out[n] = '\0';
    return 0;
}

static int copy_path(char out[ATOMIC_PATH_MAX], const char *path)
{
    const size_t len = strlen(path);
    if (len >= ATOMIC_PATH_MAX) {
        errno = ENAMETOOLONG;
        return -1;
    }
    memcpy(out, path, len + 1);
    return 0;
}

/* Follow symbolic links from path to a node that is not one (or does not
 * exist): the file a write through the link would reach. */
static int resolve_links(const char *path, char out[ATOMIC_PATH_MAX])
{
    if (copy_path(out, path) != 0) {
        return -1;
    }
    for (int hops = 0; hops < 40; ++hops) {
        struct stat st;
        if (lstat(out, &st) != 0) {
            return errno == ENOENT ? 0 : -1;
        }
        if (!S_ISLNK(st.st_mode)) {
            return 0;
        }
        char link[ATOMIC_PATH_MAX];
        const ssize_t n = readlink(out, link, sizeof link - 1);
        if (n < 0) {
            return -1;
        }
        link[n] = '\0';
        if (link[0] == '/') {
            memcpy(out, link, (size_t)n + 1);
            continue;
        }
        char dir[ATOMIC_PATH_MAX];
        if (directory_of(out, dir) != 0) {
            return -1;
        }
        if (snprintf(out, ATOMIC_PATH_MAX, "%s/%s", dir, link) >= ATOMIC_PATH_MAX) {
            errno = ENAMETOOLONG;
            return -1;
        }
    }
    errno = ELOOP;
    return -1;
}

FILE *atomic_open(atomic_file *af, const char *path)
{
    af->f = NULL;
    af->path[0] = '\0';
    af->tmp[0] = '\0';
    if (strcmp(path, "-") == 0) {
        snprintf(af->path, sizeof af->path, "%s", "standard output");
        af->f = stdout;
        return af->f;
    }
    if (path[0] == '\0') {
        errno = ENOENT;
        return NULL;
    }
    if (resolve_links(path, af->path) != 0) {
        return NULL;
    }
    struct stat st;
    const int exists = stat(af->path, &st) == 0;
    if (!exists && errno != ENOENT) {
        return NULL;
    }
    if (exists && S_ISDIR(st.st_mode)) {
        errno = EISDIR;
        return NULL;
    }
    if (exists && !S_ISREG(st.st_mode)) {
        /* A device or FIFO: there is nothing to replace, only to write to. */
        af->f = fopen(af->path, "w");
        return af->f;
    }
    if (snprintf(af->tmp, sizeof af->tmp, "%s.tmp-XXXXXX", af->path) >= (int)sizeof af->tmp) {
        af->tmp[0] = '\0';
        errno = ENAMETOOLONG;
        return NULL;
    }
    catch_interrupts_once();
    const int fd = mkstemp(af->tmp);
    if (fd < 0) {
        af->tmp[0] = '\0';
        return NULL;
    }
    list_open(af->tmp);
    /* mkstemp creates 0600: a new file gets what any other output gets, an
     * existing one keeps its permission bits. */
    mode_t mode;
    if (exists) {
        mode = st.st_mode & 07777;
    } else {
        const mode_t mask = umask(022);
        umask(mask);
        mode = 0666 & ~mask;
    }
    if (fchmod(fd, mode) != 0 || (af->f = fdopen(fd, "w")) == NULL) {
        const int saved = errno;
        close(fd);
        unlist_open(af->tmp);
        unlink(af->tmp);
        af->tmp[0] = '\0';
        errno = saved;
    }
    return af->f;
}

static void sync_directory(const char *dir)
{
    const int fd = open(dir, O_RDONLY);
    if (fd >= 0) {
        /* Best effort: some file systems refuse fsync on a directory. */
        (void)fsync(fd);
        close(fd);
    }
}

static void sync_directory_of(const char *path)
{
    char dir[ATOMIC_PATH_MAX];
    if (directory_of(path, dir) == 0) {
        sync_directory(dir);
    }
}

/* Flush and close a file written in place (stdout is flushed, not closed). */
static int finish_direct(atomic_file *af)
{
    int failed = ferror(af->f) || fflush(af->f) != 0;
    int saved = errno;
    if (af->f != stdout && fclose(af->f) != 0 && !failed) {
        failed = 1;
        saved = errno;
    }
    af->f = NULL;
    errno = saved != 0 ? saved : EIO;
    return failed ? -1 : 0;
}

int atomic_commit(atomic_file *af)
{
    if (af->f == NULL) {
        errno = EBADF;
        return -1;
    }
    if (af->tmp[0] == '\0') {
        return finish_direct(af);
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
    if (af->f != NULL && af->f != stdout) {
        fclose(af->f);
    }
    af->f = NULL;
    if (af->tmp[0] != '\0') {
        unlist_open(af->tmp);
        unlink(af->tmp);
        af->tmp[0] = '\0';
    }
}

/* ---- outputs distinct from inputs ------------------------------------- */

typedef struct {
    int compared;  /* 0: "-", a device, a FIFO, a directory */
    int exists;
    dev_t dev;
    ino_t ino;
    char resolved[ATOMIC_PATH_MAX]; /* for a path that does not exist yet */
} file_identity;

static void identify_file(const char *path, file_identity *id)
{
    memset(id, 0, sizeof *id);
    if (strcmp(path, "-") == 0) {
        return;
    }
    struct stat st;
    if (stat(path, &st) == 0) {
        id->compared = S_ISREG(st.st_mode);
        id->exists = 1;
        id->dev = st.st_dev;
        id->ino = st.st_ino;
        return;
    }
    char target[ATOMIC_PATH_MAX], dir[ATOMIC_PATH_MAX], real_dir[PATH_MAX];
    if (resolve_links(path, target) != 0 || directory_of(target, dir) != 0) {
        return;
    }
    id->compared = 1;
    const char *slash = strrchr(target, '/');
    const char *base = slash != NULL ? slash + 1 : target;
    if (realpath(dir, real_dir) == NULL ||
        snprintf(id->resolved, sizeof id->resolved, "%s/%s", real_dir, base) >=
            (int)sizeof id->resolved) {
        copy_path(id->resolved, target);
    }
}

static int same_file(const file_identity *a, const file_identity *b)
{
    if (!a->compared || !b->compared || a->exists != b->exists) {
        return 0;
    }
    return a->exists ? a->dev == b->dev && a->ino == b->ino
                     : strcmp(a->resolved, b->resolved) == 0;
}

int atomic_check_distinct(const char *cmd, const char *const *inputs, size_t n_inputs,
                          const char *const *outputs, size_t n_outputs)
{
    for (size_t o = 0; o < n_outputs; ++o) {
        if (outputs[o] == NULL) {
            continue;
        }
        file_identity out, other;
        identify_file(outputs[o], &out);
        for (size_t i = 0; i < n_inputs + o; ++i) {
            const int is_input = i < n_inputs;
            const char *p = is_input ? inputs[i] : outputs[i - n_inputs];
            if (p == NULL) {
                continue;
            }
            identify_file(p, &other);
            if (same_file(&out, &other)) {
                fprintf(stderr, "rollsim %s: %s: is the same file as the %s %s: nothing written\n",
                        cmd, outputs[o], is_input ? "input" : "output", p);
                return -1;
            }
        }
    }
    return 0;
}

int atomic_check_inputs_distinct(const char *cmd, const char *const *inputs, size_t n_inputs)
{
    for (size_t i = 1; i < n_inputs; ++i) {
        file_identity a, b;
        identify_file(inputs[i], &a);
        for (size_t j = 0; j < i; ++j) {
            identify_file(inputs[j], &b);
            if (same_file(&a, &b)) {
                fprintf(stderr, "rollsim %s: %s: is the same file as %s: give each log once\n",
                        cmd, inputs[i], inputs[j]);
                return -1;
            }
        }
    }
    return 0;
}

/* ---- sets of files ---------------------------------------------------- */

/* Apply f to every entry of dir but . and ..; stops at the first failure. */
static int each_entry(const char *dir, int (*f)(const char *dir, const char *name, void *ctx),
                      void *ctx)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        return -1;
    }
    int rc = 0;
    const struct dirent *e;
    while (rc == 0 && (e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
            rc = f(dir, e->d_name, ctx);
        }
    }
    const int saved = errno;
    closedir(d);
    errno = saved;
    return rc;
}

static int join_path(char out[ATOMIC_PATH_MAX], const char *dir, const char *name)
{
    if (snprintf(out, ATOMIC_PATH_MAX, "%s/%s", dir, name) >= ATOMIC_PATH_MAX) {
        errno = ENAMETOOLONG;
        return -1;
    }
    return 0;
}

static int remove_entry(const char *dir, const char *name, void *ctx)
{
    (void)ctx;
    char p[ATOMIC_PATH_MAX];
    if (join_path(p, dir, name) == 0) {
        unlink(p);
    }
    return 0;
}

/* Before anything moves: each new file may replace what is in the target
 * (nothing, or a file, whose permission bits the new one takes). */
static int check_replaceable(const char *dir, const char *name, void *ctx)
{
    const atomic_set *s = ctx;
    char old[ATOMIC_PATH_MAX], fresh[ATOMIC_PATH_MAX];
    if (join_path(old, s->dir, name) != 0 || join_path(fresh, dir, name) != 0) {
        return -1;
    }
    struct stat st;
    if (stat(old, &st) != 0) {
        return 0;
    }
    if (S_ISDIR(st.st_mode)) {
        errno = EISDIR;
        return -1;
    }
    return S_ISREG(st.st_mode) ? chmod(fresh, st.st_mode & 07777) : 0;
}

static int move_entry(const char *dir, const char *name, void *ctx)
{
    const atomic_set *s = ctx;
    char old[ATOMIC_PATH_MAX], fresh[ATOMIC_PATH_MAX];
    if (join_path(old, s->dir, name) != 0 || join_path(fresh, dir, name) != 0) {
        return -1;
    }
    return rename(fresh, old);
}

const char *atomic_set_begin(atomic_set *s, const char *dir)
{
    s->tmp[0] = '\0';
    if (dir[0] == '\0' || copy_path(s->dir, dir) != 0) {
        errno = dir[0] == '\0' ? ENOENT : errno;
        return NULL;
    }
    size_t len = strlen(s->dir);
    while (len > 1u && s->dir[len - 1u] == '/') {
        s->dir[--len] = '\0';
    }
    struct stat st;
    s->dir_existed = stat(s->dir, &st) == 0;
    if (s->dir_existed && !S_ISDIR(st.st_mode)) {
        errno = ENOTDIR;
        return NULL;
    }
    const char *pattern = s->dir_existed ? "%s/.rollsim-set-XXXXXX" : "%s.tmp-XXXXXX";
    if (snprintf(s->tmp, sizeof s->tmp, pattern, s->dir) >= (int)ATOMIC_PATH_MAX) {
        s->tmp[0] = '\0';
        errno = ENAMETOOLONG;
        return NULL;
    }
    if (mkdtemp(s->tmp) == NULL) {
        s->tmp[0] = '\0';
        return NULL;
    }
    /* mkdtemp makes it 0700; a new directory should look like any other. */
    const mode_t mask = umask(022);
    umask(mask);
    if (!s->dir_existed) {
        (void)chmod(s->tmp, 0777 & ~mask);
    }
    return s->tmp;
}

int atomic_set_commit(atomic_set *s)
{
    int rc;
    if (!s->dir_existed) {
        rc = rename(s->tmp, s->dir);
    } else {
        rc = each_entry(s->tmp, check_replaceable, s);
        if (rc == 0) {
            rc = each_entry(s->tmp, move_entry, s);
        }
        if (rc == 0) {
            rc = rmdir(s->tmp);
        }
    }
    if (rc != 0) {
        const int saved = errno;
        atomic_set_abort(s);
        errno = saved;
        return -1;
    }
    s->tmp[0] = '\0';
    sync_directory(s->dir);
    sync_directory_of(s->dir);
    return 0;
}

void atomic_set_abort(atomic_set *s)
{
    if (s->tmp[0] != '\0') {
        (void)each_entry(s->tmp, remove_entry, NULL);
        rmdir(s->tmp);
        s->tmp[0] = '\0';
    }
}
