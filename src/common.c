/* common.c: status strings, errors, memory hooks, names, reference counts,
 * numbers in text. */
#if defined(__unix__) || defined(__APPLE__)
#define _XOPEN_SOURCE 700 /* newlocale, uselocale */
#define SCM__HAS_USELOCALE 1
#endif

#include <errno.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef __APPLE__
#include <xlocale.h>
#endif

#include "internal.h"
#if defined(_MSC_VER)
#include <intrin.h>
#endif

static const char *const status_names[] = {
#define SCM__NAME(name, text) "SCM_" #name,
    SCM_STATUS_LIST(SCM__NAME)
#undef SCM__NAME
};

static const char *const status_strings[] = {
#define SCM__TEXT(name, text) text,
    SCM_STATUS_LIST(SCM__TEXT)
#undef SCM__TEXT
};

static int status_known(scm_status status)
{
    return (int)status >= 0 && (int)status < (int)SCM__STATUS_END;
}

const char *scm_status_name(scm_status status)
{
    return status_known(status) ? status_names[status] : "SCM_UNKNOWN_STATUS";
}

const char *scm_status_string(scm_status status)
{
    return status_known(status) ? status_strings[status] : "unknown status";
}

int scm_version(void) { return SCM_VERSION; }

const char *scm_version_string(void) { return SCM_VERSION_STRING; }

/* Messages are the same text whatever locale the host set (a GUI toolkit's
 * setlocale(LC_ALL, "") would write 0,25): the calling thread formats in the
 * C locale meanwhile, and no other thread sees it. POSIX has per-thread
 * locales (uselocale); Windows has setlocale on a thread made to have its
 * own locale (_configthreadlocale). Elsewhere the host's locale applies. */
typedef struct c_locale_scope {
#if defined(SCM__HAS_USELOCALE)
    locale_t c, previous;
#elif defined(_WIN32)
    int previous_mode;
    char previous_name[256];
#else
    int unused;
#endif
} c_locale_scope;

static void c_locale_enter(c_locale_scope *s)
{
#if defined(SCM__HAS_USELOCALE)
    s->c = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    s->previous = s->c ? uselocale(s->c) : (locale_t)0;
#elif defined(_WIN32)
    const char *name;
    s->previous_mode = _configthreadlocale(_ENABLE_PER_THREAD_LOCALE);
    name = setlocale(LC_NUMERIC, NULL);
    s->previous_name[0] = '\0';
    if (name != NULL && strlen(name) < sizeof s->previous_name) {
        strcpy(s->previous_name, name);
        setlocale(LC_NUMERIC, "C");
    }
#else
    (void)s;
#endif
}

static void c_locale_leave(c_locale_scope *s)
{
#if defined(SCM__HAS_USELOCALE)
    if (s->c) {
        uselocale(s->previous);
        freelocale(s->c);
    }
#elif defined(_WIN32)
    if (s->previous_name[0] != '\0')
        setlocale(LC_NUMERIC, s->previous_name);
    _configthreadlocale(s->previous_mode);
#else
    (void)s;
#endif
}

scm_status scm__fail(scm_error *err, scm_status status, const char *fmt, ...)
{
    if (err != NULL) {
        va_list ap;
        c_locale_scope scope;
        c_locale_enter(&scope);
        err->status = status;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        c_locale_leave(&scope);
    }
    return status;
}

scm_status scm__within(scm_error *err, scm_status status, const char *fn)
{
    size_t len;
    char copy[sizeof err->message];
    if (err == NULL || status == SCM_OK)
        return status;
    len = strlen(fn);
    if (strncmp(err->message, fn, len) == 0 && err->message[len] == ':')
        return status;
    memcpy(copy, err->message, sizeof copy);
    return scm__fail(err, status, "%s: %s", fn, copy);
}

/* ---- the system's reasons ------------------------------------------- */

typedef struct errno_name {
    int value;
    const char *text;
} errno_name;

const char *scm__errno_text(int e, char buf[SCM__ERRNO_BUF])
{
    /* The values files and streams fail with; the ones outside C99 and
     * POSIX's common core only where the system has them. */
    static const errno_name names[] = {
#define SCM__E(sym, text) {sym, #sym ": " text}
        SCM__E(ENOENT, "no such file or directory"),
        SCM__E(EACCES, "permission denied"),
        SCM__E(EPERM, "operation not permitted"),
        SCM__E(EISDIR, "is a directory"),
        SCM__E(ENOTDIR, "a part of the path is not a directory"),
        SCM__E(EEXIST, "file exists"),
        SCM__E(ENOSPC, "no space left on device"),
        SCM__E(EROFS, "read-only file system"),
        SCM__E(EMFILE, "too many open files in this process"),
        SCM__E(ENFILE, "too many open files in the system"),
        SCM__E(ENAMETOOLONG, "file name too long"),
        SCM__E(EIO, "input/output error"),
        SCM__E(EBUSY, "device or resource busy"),
        SCM__E(EFBIG, "file too large"),
        SCM__E(EINVAL, "invalid argument"),
        SCM__E(ENOMEM, "out of memory"),
        SCM__E(EXDEV, "on another file system"),
        SCM__E(EAGAIN, "resource temporarily unavailable"),
        SCM__E(EINTR, "interrupted"),
        SCM__E(EBADF, "bad file descriptor"),
        SCM__E(ENXIO, "no such device or address"),
        SCM__E(ENODEV, "no such device"),
        SCM__E(EPIPE, "broken pipe"),
        SCM__E(ERANGE, "result out of range"),
#ifdef ELOOP
        SCM__E(ELOOP, "too many levels of symbolic links"),
#endif
#ifdef EDQUOT
        SCM__E(EDQUOT, "disk quota exceeded"),
#endif
#ifdef ETXTBSY
        SCM__E(ETXTBSY, "text file busy"),
#endif
#ifdef EOVERFLOW
        SCM__E(EOVERFLOW, "value too large"),
#endif
#undef SCM__E
    };
    size_t i;
    for (i = 0; i < sizeof names / sizeof names[0]; i++)
        if (names[i].value == e)
            return names[i].text;
    snprintf(buf, SCM__ERRNO_BUF, "errno %d", e);
    return buf;
}

/* ---- numbers in text, whatever the locale ------------------------------ */

/* The locale's decimal point, when it is not "." (else NULL). */
static const char *decimal_point(void)
{
    const char *point = localeconv()->decimal_point;
    return point != NULL && strcmp(point, ".") != 0 && point[0] != '\0' ? point : NULL;
}

int scm__format_double(char *buf, size_t cap, double value)
{
    char text[64], *at;
    const char *point = decimal_point();
    snprintf(text, sizeof text, "%.17g", value);
    if (point != NULL && (at = strstr(text, point)) != NULL) {
        size_t n = strlen(point);
        *at = '.';
        memmove(at + 1, at + n, strlen(at + n) + 1);
    }
    return snprintf(buf, cap, "%s", text);
}

double scm__parse_double(const char *text, const char **end)
{
    char local[96], *stop;
    const char *point = decimal_point();
    size_t n = 0, k = 0, i, width = point != NULL ? strlen(point) : 1;
    double value;
    if (width > 4)
        width = 4;
    /* The longest prefix a number can have (sign, digits, '.', exponent,
     * inf or nan), with '.' spelled as the locale spells it for strtod. */
    while (text[n] != '\0' && n < 64 && strchr("+-0123456789.eEinfatyINFATY", text[n]))
        n++;
    for (i = 0; i < n; i++) {
        if (text[i] == '.' && point != NULL) {
            memcpy(local + k, point, width);
            k += width;
        } else {
            local[k++] = text[i];
        }
    }
    local[k] = '\0';
    value = strtod(local, &stop);
    /* Where it stopped, in text's characters. */
    for (i = 0, k = 0; i < n && local + k < stop; i++)
        k += text[i] == '.' && point != NULL ? width : 1;
    *end = text + i;
    return value;
}

scm_status scm__ok(scm_error *err)
{
    if (err != NULL) {
        err->status = SCM_OK;
        err->message[0] = '\0';
    }
    return SCM_OK;
}

void scm__append(char *buf, size_t cap, size_t *len, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (*len + 1 >= cap)
        return;
    va_start(ap, fmt);
    n = vsnprintf(buf + *len, cap - *len, fmt, ap);
    va_end(ap);
    if (n > 0)
        *len = (*len + (size_t)n < cap) ? *len + (size_t)n : cap - 1;
}

/* ---- memory ------------------------------------------------------------ */

static void *default_alloc(size_t size, void *user_data)
{
    (void)user_data;
    return malloc(size);
}

static void default_free(void *ptr, void *user_data)
{
    (void)user_data;
    free(ptr);
}

scm_status scm__allocator_init(scm_allocator *dst, const scm_allocator *src,
                               const char *fn, scm_error *err)
{
    if (src == NULL || (src->alloc == NULL && src->free == NULL)) {
        dst->alloc = default_alloc;
        dst->free = default_free;
        dst->user_data = NULL;
        return SCM_OK;
    }
    if (src->alloc == NULL || src->free == NULL)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT,
                         "%s: allocator has %s but not %s", fn,
                         src->alloc ? "alloc" : "free",
                         src->alloc ? "free" : "alloc");
    *dst = *src;
    return SCM_OK;
}

int scm__mul(size_t a, size_t b, size_t *out)
{
    if (a != 0 && b > (size_t)-1 / a)
        return 0;
    *out = a * b;
    return 1;
}

void *scm__calloc(const scm_allocator *a, size_t count, size_t size)
{
    size_t bytes;
    void *p;
    if (!scm__mul(count, size, &bytes))
        return NULL;
    if (bytes == 0)
        bytes = 1; /* a valid, freeable pointer even for empty arrays */
    p = a->alloc(bytes, a->user_data);
    if (p != NULL)
        memset(p, 0, bytes);
    return p;
}

void scm__free(const scm_allocator *a, void *ptr)
{
    if (ptr != NULL)
        a->free(ptr, a->user_data);
}

int scm__grow(const scm_allocator *a, void **array, size_t *capacity, size_t count,
              size_t elem_size)
{
    size_t cap = *capacity ? 2 * *capacity : 8;
    void *grown;
    if (count < *capacity)
        return 1;
    if (cap < count + 1)
        cap = count + 1;
    grown = scm__calloc(a, cap, elem_size);
    if (grown == NULL)
        return 0;
    if (count > 0)
        memcpy(grown, *array, count * elem_size);
    scm__free(a, *array);
    *array = grown;
    *capacity = cap;
    return 1;
}

char *scm__strdup(const scm_allocator *a, const char *s)
{
    size_t n = strlen(s) + 1;
    char *copy = scm__calloc(a, n, 1);
    if (copy != NULL)
        memcpy(copy, s, n);
    return copy;
}

void *scm__memdup(const scm_allocator *a, const void *src, size_t count, size_t size)
{
    void *copy = count ? scm__calloc(a, count, size) : NULL;
    if (copy != NULL)
        memcpy(copy, src, count * size);
    return copy;
}

/* ---- creation options -------------------------------------------------- */

scm_status scm__check_def(size_t struct_size, size_t min_size, size_t known_size,
                          const char *fn, scm_error *err)
{
    return scm__check_struct(struct_size, min_size, known_size, fn, "def",
                             "the *_default_def() function", err);
}

scm_status scm__check_struct(size_t struct_size, size_t min_size, size_t known_size,
                             const char *fn, const char *what, const char *init,
                             scm_error *err)
{
    if (struct_size < min_size || struct_size > known_size)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT,
                         "%s: %s.struct_size is %zu, expected %zu to %zu "
                         "(initialise it with %s)",
                         fn, what, struct_size, min_size, known_size, init);
    return SCM_OK;
}

scm_status scm__def_read(void *out, const void *in, size_t known_size, const char *fn,
                         scm_error *err)
{
    size_t size;
    scm_status st;
    if (in == NULL)
        return SCM_OK;
    memcpy(&size, in, sizeof size);
    st = scm__check_def(size, sizeof(size_t), known_size, fn, err);
    if (st != SCM_OK)
        return st;
    memcpy(out, in, size);
    memcpy(out, &known_size, sizeof known_size);
    return SCM_OK;
}

scm_status scm__def_write(void *out, const void *full, size_t known_size, const char *fn,
                          scm_error *err)
{
    size_t size;
    scm_status st;
    memcpy(&size, out, sizeof size);
    st = scm__check_def(size, sizeof(size_t), known_size, fn, err);
    if (st != SCM_OK)
        return st;
    memcpy((char *)out + sizeof(size_t), (const char *)full + sizeof(size_t),
           size - sizeof(size_t));
    return SCM_OK;
}

scm_status scm__def_allocator(size_t struct_size, const scm_allocator *const *allocator,
                              size_t known_size, const scm_allocator *fallback,
                              scm_allocator *alloc, const char *fn, scm_error *err)
{
    const scm_allocator *chosen = fallback;
    if (allocator != NULL) {
        scm_status st = scm__check_def(struct_size, sizeof(size_t), known_size, fn, err);
        if (st != SCM_OK)
            return st;
        /* allocator follows struct_size in every def; an older, shorter
         * def may end before it. */
        if (struct_size >= sizeof(size_t) + sizeof *allocator && *allocator != NULL)
            chosen = *allocator;
    }
    return scm__allocator_init(alloc, chosen, fn, err);
}

/* ---- names ------------------------------------------------------------- */

scm_status scm__check_name(const char *name, const char *what, size_t index,
                           const char *fn, scm_error *err)
{
    size_t i, n;
    if (name == NULL)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: %s %zu has no name (NULL)",
                         fn, what, index);
    n = strlen(name);
    if (n == 0)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: %s %zu has an empty name",
                         fn, what, index);
    if (n > SCM_NAME_MAX)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT,
                         "%s: %s %zu: name '%.20s...' is %zu bytes, more than %d",
                         fn, what, index, name, n, SCM_NAME_MAX);
    for (i = 0; i < n; i++) {
        unsigned char c = (unsigned char)name[i];
        if (c <= ' ' || c == 0x7f || strchr(",;:={}[]", c) != NULL)
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT,
                             "%s: %s %zu: name '%s' has a forbidden character at "
                             "byte %zu (no whitespace, control characters or "
                             ", ; : = { } [ ])",
                             fn, what, index, name, i);
    }
    return SCM_OK;
}

static int named_order(const void *a, const void *b)
{
    const scm__named *x = a, *y = b;
    int c = strcmp(x->name, y->name);
    return c != 0 ? c : (x->index > y->index) - (x->index < y->index);
}

void scm__names_sort(scm__named *v, size_t n)
{
    if (n > 1)
        qsort(v, n, sizeof *v, named_order);
}

const scm__named *scm__names_find(const scm__named *v, size_t n, const char *name)
{
    size_t lo = 0, hi = n;
    while (lo < hi) { /* the first entry not before name */
        size_t mid = lo + (hi - lo) / 2;
        if (strcmp(v[mid].name, name) < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < n && strcmp(v[lo].name, name) == 0 ? &v[lo] : NULL;
}

const scm__named *scm__names_duplicate(const scm__named *v, size_t n)
{
    size_t i;
    for (i = 1; i < n; i++)
        if (strcmp(v[i - 1].name, v[i].name) == 0)
            return &v[i - 1];
    return NULL;
}

/* ---- reference counts -------------------------------------------------- */

/* Shared immutable objects are referenced from many threads, so the count is
 * atomic: GCC's and clang's builtins, MSVC's Interlocked functions; with any
 * other compiler callers must serialise reference and destroy calls on one
 * object themselves (scm_common.h says so), and model creations. */
void scm__ref_init(scm__refcount *r) { r->count = 1; }

uint64_t scm__unique_id(void)
{
    static volatile uint64_t last;
#if defined(__GNUC__) || defined(__clang__)
    return __atomic_add_fetch(&last, 1, __ATOMIC_RELAXED);
#elif defined(_MSC_VER)
    return (uint64_t)_InterlockedIncrement64((volatile __int64 *)&last);
#else
    return ++last;
#endif
}

void scm__ref_inc(scm__refcount *r)
{
#if defined(__GNUC__) || defined(__clang__)
    __atomic_add_fetch(&r->count, 1, __ATOMIC_RELAXED);
#elif defined(_MSC_VER)
    _InterlockedIncrement(&r->count);
#else
    r->count++;
#endif
}

int scm__ref_dec(scm__refcount *r)
{
#if defined(__GNUC__) || defined(__clang__)
    return __atomic_sub_fetch(&r->count, 1, __ATOMIC_ACQ_REL) == 0;
#elif defined(_MSC_VER)
    return _InterlockedDecrement(&r->count) == 0;
#else
    return --r->count == 0;
#endif
}
