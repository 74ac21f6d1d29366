/* file_output.c: writing files so that a failure never destroys what was
 * there: the bytes go to a temporary file beside the target, which is
 * renamed over it only once everything was written. */
#if defined(__unix__) || defined(__APPLE__)
#define _XOPEN_SOURCE 700 /* realpath, fileno, fsync, fchmod, getpid */
#define SCM__POSIX_FILES 1
#endif

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "internal.h"

#ifdef SCM__POSIX_FILES
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

/* Writes into out: body's status, and SCM_ERR_IO when the stream failed. */
static scm_status write_body(FILE *out, scm__write_body body, void *closure, const char *fn,
                             const char *path, scm_error *err)
{
    char eb[SCM__ERRNO_BUF];
    scm_status st = body(closure, out, err);
    if (st == SCM_OK && (fflush(out) != 0 || ferror(out)))
        st = scm__fail(err, SCM_ERR_IO, "%s: writing '%s' failed: %s", fn, path,
                       scm__errno_text(errno, eb));
    else if (st == SCM_ERR_IO && err != NULL) { /* the stream failed: name the file */
        char inner[sizeof err->message];
        memcpy(inner, err->message, sizeof inner);
        scm__fail(err, st, "%s: writing '%s' failed (%s)", fn, path, inner);
    }
    return st;
}

#ifdef SCM__POSIX_FILES

/* This thread's count of temporary names; its address tells the threads
 * apart. Per thread, so that threads saving at once share nothing. */
static SCM__THREAD_LOCAL unsigned long temp_count;

/* A temporary name's suffix: the thread, its count and the clock, mixed
 * (splitmix64's finaliser) so that the names look random. O_EXCL makes a
 * clash harmless (the next attempt takes another name); the mix only makes
 * one rare, between threads and between processes of the same id (a
 * container's). */
static unsigned long temp_suffix(unsigned long attempt)
{
    unsigned long long x = (unsigned long long)(size_t)&temp_count;
    x ^= 0x9e3779b97f4a7c15ull * (unsigned long long)++temp_count;
    x ^= (unsigned long long)time(NULL) << 20 ^ (unsigned long long)clock() ^ attempt;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return (unsigned long)((x ^ (x >> 31)) & 0xffffffffu);
}

/* Not a regular file (a device, a FIFO, /dev/stdout): written in place, as
 * a stream; nothing is removed on failure. */
static scm_status write_in_place(const char *path, scm__write_body body, void *closure,
                                 const char *fn, scm_error *err)
{
    char eb[SCM__ERRNO_BUF];
    FILE *out = fopen(path, "wb");
    scm_status st;
    if (out == NULL)
        return scm__fail(err, SCM_ERR_IO, "%s: cannot open '%s' for writing: %s", fn, path,
                         scm__errno_text(errno, eb));
    st = write_body(out, body, closure, fn, path, err);
    if (fclose(out) != 0 && st == SCM_OK)
        st = scm__fail(err, SCM_ERR_IO, "%s: writing '%s' failed: %s", fn, path,
                       scm__errno_text(errno, eb));
    return st;
}

scm_status scm__write_file(const scm_allocator *a, const char *path, scm__write_body body,
                           void *closure, const char *fn, scm_error *err)
{
    char eb[SCM__ERRNO_BUF];
    struct stat info;
    int exists = stat(path, &info) == 0, fd = -1, attempt;
    char *target, *temp = NULL;
    FILE *out;
    scm_status st;
    size_t len;
    if (exists && !S_ISREG(info.st_mode))
        return write_in_place(path, body, closure, fn, err);
    /* Through a symbolic link: replace the file it points to, not the link. */
    target = exists ? realpath(path, NULL) : NULL;
    len = strlen(target ? target : path);
    temp = scm__calloc(a, len + 64, 1);
    if (temp == NULL) {
        free(target);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    for (attempt = 0; attempt < 100 && fd < 0; attempt++) {
        snprintf(temp, len + 64, "%s.tmp-%ld-%08lx", target ? target : path, (long)getpid(),
                 temp_suffix((unsigned long)attempt));
        fd = open(temp, O_WRONLY | O_CREAT | O_EXCL, 0666); /* the umask applies */
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0) {
        st = scm__fail(err, SCM_ERR_IO, "%s: cannot open '%s' for writing (a temporary "
                       "file beside it): %s", fn, path, scm__errno_text(errno, eb));
        free(target);
        scm__free(a, temp);
        return st;
    }
    if (exists)
        (void)fchmod(fd, info.st_mode & 07777); /* keep the file's permissions */
    out = fdopen(fd, "wb");
    if (out == NULL) {
        close(fd);
        st = scm__fail(err, SCM_ERR_IO, "%s: cannot write '%s': %s", fn, temp,
                       scm__errno_text(errno, eb));
    } else {
        st = write_body(out, body, closure, fn, path, err);
        if (st == SCM_OK && fsync(fileno(out)) != 0 && errno != EINVAL)
            st = scm__fail(err, SCM_ERR_IO, "%s: writing '%s' failed: %s", fn, path,
                           scm__errno_text(errno, eb));
        if (fclose(out) != 0 && st == SCM_OK)
            st = scm__fail(err, SCM_ERR_IO, "%s: writing '%s' failed: %s", fn, path,
                           scm__errno_text(errno, eb));
    }
    if (st == SCM_OK && rename(temp, target ? target : path) != 0)
        st = scm__fail(err, SCM_ERR_IO, "%s: cannot replace '%s': %s", fn, path,
                       scm__errno_text(errno, eb));
    if (st != SCM_OK)
        remove(temp); /* ours; whatever was at path is untouched */
    free(target);
    scm__free(a, temp);
    return st == SCM_OK ? scm__ok(err) : st;
}

#else /* other systems: a temporary beside the target, then a rename */

scm_status scm__write_file(const scm_allocator *a, const char *path, scm__write_body body,
                           void *closure, const char *fn, scm_error *err)
{
    size_t len = strlen(path);
    char *temp = scm__calloc(a, len + 16, 1);
    FILE *out;
    scm_status st;
    if (temp == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    snprintf(temp, len + 16, "%s.scm-tmp", path);
    out = fopen(temp, "wb");
    if (out == NULL) {
        st = scm__fail(err, SCM_ERR_IO, "%s: cannot open '%s' for writing (a temporary "
                       "file beside it)", fn, path);
        scm__free(a, temp);
        return st;
    }
    st = write_body(out, body, closure, fn, path, err);
    if (fclose(out) != 0 && st == SCM_OK)
        st = scm__fail(err, SCM_ERR_IO, "%s: writing '%s' failed", fn, path);
    /* rename does not replace an existing file everywhere (Windows): the old
     * one goes only once the new one is complete. */
    if (st == SCM_OK && rename(temp, path) != 0 && (remove(path) != 0 || rename(temp, path) != 0))
        st = scm__fail(err, SCM_ERR_IO, "%s: cannot replace '%s'", fn, path);
    if (st != SCM_OK)
        remove(temp);
    scm__free(a, temp);
    return st == SCM_OK ? scm__ok(err) : st;
}

#endif
