/* internal.h: helpers shared by the modules; never installed. */
#ifndef SCM_INTERNAL_H
#define SCM_INTERNAL_H

#include <stdarg.h>
#include <stddef.h>

#include <stdio.h>

#include "scm_common.h"

#if defined(__MINGW32__) /* its printf is C99's (__USE_MINGW_ANSI_STDIO), %zu included */
#define SCM__PRINTF(fmt, args) __attribute__((format(gnu_printf, fmt, args)))
#elif defined(__GNUC__) || defined(__clang__)
#define SCM__PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define SCM__PRINTF(fmt, args)
#endif

/* A loop kernel compiled twice, for AVX2 and for the x86-64 baseline (SSE2),
 * the one the processor runs chosen when the library loads (an ifunc: GCC
 * 6+ and clang 14+ on GNU/Linux). The same additions and multiplications in
 * the same order either way (no FMA: -ffp-contract=off), only more lanes a
 * vector, so the results are the same bits on every machine. Elsewhere one
 * baseline build. */
#if defined(__has_feature) /* clang's: the sanitizers it builds with */
#if __has_feature(thread_sanitizer)
#define SCM__NO_IFUNC 1
#endif
#endif
#if defined(__SANITIZE_THREAD__) /* GCC's */
#define SCM__NO_IFUNC 1
#endif
/* Not under ThreadSanitizer: an ifunc's resolver runs while the library is
 * relocated, before the sanitizer's runtime is up, and crashes there. */
#if defined(__x86_64__) && defined(__gnu_linux__) && !defined(SCM_NO_VECTOR_CLONES) && \
    !defined(SCM__NO_IFUNC) &&                                                        \
    ((defined(__clang__) && __clang_major__ >= 14) ||                                 \
     (!defined(__clang__) && defined(__GNUC__) && __GNUC__ >= 6))
#define SCM__VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SCM__VECTOR_CLONES
#endif

/* A variable of each thread's own. */
#if defined(_MSC_VER)
#define SCM__THREAD_LOCAL __declspec(thread)
#else
#define SCM__THREAD_LOCAL __thread
#endif

/* "No such index": a size_t that names nothing (a search's miss). */
#define SCM__NONE ((size_t)-1)

/* ---- errors ------------------------------------------------------------ */

/* Records status and a formatted message in err (if any); returns status. */
scm_status scm__fail(scm_error *err, scm_status status, const char *fmt, ...)
    SCM__PRINTF(3, 4);
/* Resets err (if any) to success; returns SCM_OK. */
scm_status scm__ok(scm_error *err);

/* A failure a public function fn passes on from another one: the message
 * is prefixed with "fn: " unless it starts so. Returns status. */
scm_status scm__within(scm_error *err, scm_status status, const char *fn);

/* The system's reason for a failed call, from errno: its symbol and a
 * fixed English text ("ENOENT: no such file or directory"), the same in
 * every locale and on every thread (strerror's text is the locale's, and
 * its buffer may be shared); "errno N", written into buf, for a value the
 * table lacks. */
#define SCM__ERRNO_BUF 32
const char *scm__errno_text(int e, char buf[SCM__ERRNO_BUF]);

/* Fails with SCM_ERR_INVALID_ARGUMENT naming the NULL argument. */
#define SCM__CHECK_ARG(err, fn, arg) SCM__CHECK_PARAM(err, fn, arg, #arg)
/* The same for a parameter the source names differently from the header:
 * the message names it as the header does. */
#define SCM__CHECK_PARAM(err, fn, arg, name)                                  \
    do {                                                                      \
        if ((arg) == NULL)                                                    \
            return scm__fail((err), SCM_ERR_INVALID_ARGUMENT,                 \
                             "%s: argument '%s' is NULL", (fn), (name));      \
    } while (0)

/* ---- memory ------------------------------------------------------------ */

/* Copies the allocator (or installs malloc/free for NULL) after checking that
 * both hooks are set or both unset. */
scm_status scm__allocator_init(scm_allocator *dst, const scm_allocator *src,
                               const char *fn, scm_error *err);
/* Zero-filled allocation of count * size bytes; NULL on failure or overflow. */
void *scm__calloc(const scm_allocator *a, size_t count, size_t size);
void scm__free(const scm_allocator *a, void *ptr);
/* Copy of a NUL-terminated string, or NULL. */
char *scm__strdup(const scm_allocator *a, const char *s);
/* A copy of count elements of size bytes (NULL when out of memory or when
 * count is 0). */
void *scm__memdup(const scm_allocator *a, const void *src, size_t count, size_t size);

/* Makes room for one more element in a growable array (doubling it), so
 * that (*array)[count] may be written; the array is unchanged on failure.
 * Returns 0 when memory runs out. */
int scm__grow(const scm_allocator *a, void **array, size_t *capacity, size_t count,
              size_t elem_size);

/* a * b into *out; returns 0 on size_t overflow. */
int scm__mul(size_t a, size_t b, size_t *out);

/* ---- creation options -------------------------------------------------- */

/* Checks a *_def struct's size against the size this library knows. A
 * smaller struct_size comes from an older header: fields past it take their
 * defaults. A larger one comes from a newer header and is refused. */
scm_status scm__check_def(size_t struct_size, size_t min_size, size_t known_size,
                          const char *fn, scm_error *err);
/* The same for any struct that starts with struct_size: the message names
 * it (`what`: "report") and the function that initialises it. */
scm_status scm__check_struct(size_t struct_size, size_t min_size, size_t known_size,
                             const char *fn, const char *what, const char *init,
                             scm_error *err);
/* A caller's def or options struct `in` (NULL: none), whose first field is
 * its struct_size, into `out` (known_size bytes, holding the defaults
 * already): the fields an older caller's struct does not reach keep their
 * defaults, and out's struct_size becomes known_size. */
scm_status scm__def_read(void *out, const void *in, size_t known_size, const char *fn,
                         scm_error *err);
/* The other way: `full` (known_size bytes) into a caller's struct `out`, as
 * much of it as out's struct_size says. */
scm_status scm__def_write(void *out, const void *full, size_t known_size, const char *fn,
                          scm_error *err);
/* True when def (of struct type `type`) is long enough to hold `member`. */
#define SCM__DEF_HAS(def, type, member)                                       \
    ((def)->struct_size >= offsetof(type, member) + sizeof((def)->member))

/* Every object's def starts with struct_size and allocator. Checks an
 * optional def (NULL: all defaults) and initialises *alloc from its
 * allocator, or from fallback when it gives none (fallback NULL: malloc
 * and free). */
scm_status scm__def_allocator(size_t struct_size, const scm_allocator *const *allocator,
                              size_t known_size, const scm_allocator *fallback,
                              scm_allocator *alloc, const char *fn, scm_error *err);
#define SCM__DEF_ALLOCATOR(def, fallback, alloc, fn, err)                     \
    scm__def_allocator((def) ? (def)->struct_size : 0,                        \
                       (def) ? &(def)->allocator : NULL, sizeof *(def),       \
                       (fallback), (alloc), (fn), (err))

/* ---- names ------------------------------------------------------------- */

/* Checks a name against the rules of SCM_NAME_MAX; `what` and `index` say
 * which name it is in the message ("fn: symbol 3 ..."). */
scm_status scm__check_name(const char *name, const char *what, size_t index,
                           const char *fn, scm_error *err);

/* Names looked up by binary search: a model's parameters, a file's
 * bindings (10^5 and more; a linear search made building them quadratic). */
typedef struct scm__named {
    const char *name;
    size_t index;
} scm__named;
/* Sorts by name, equal names by index. */
void scm__names_sort(scm__named *v, size_t n);
/* The entry of sorted v named name, or NULL. */
const scm__named *scm__names_find(const scm__named *v, size_t n, const char *name);
/* The first of two adjacent entries of sorted v with one name (the lower
 * index first), or NULL when every name differs. */
const scm__named *scm__names_duplicate(const scm__named *v, size_t n);

/* ---- reference counts -------------------------------------------------- */

typedef struct scm__refcount {
    volatile long count;
} scm__refcount;

/* A number no earlier call returned in this process (atomic as the counts
 * are). */
uint64_t scm__unique_id(void);

void scm__ref_init(scm__refcount *r);
void scm__ref_inc(scm__refcount *r);
/* Returns 1 when the count reached zero and the object must be freed. */
int scm__ref_dec(scm__refcount *r);

/* ---- file output (file_output.c) --------------------------------------- */

/* Writes the file's bytes into out; returns a status (SCM_OK). */
typedef scm_status (*scm__write_body)(void *closure, FILE *out, scm_error *err);

/* Writes path through body so that a failure never touches what is there:
 * into a temporary file beside it (beside a symbolic link's target), then
 * renamed over it; the temporary is removed on failure. A path that exists
 * and is not a regular file (a device, a FIFO) is written in place. */
scm_status scm__write_file(const scm_allocator *a, const char *path, scm__write_body body,
                           void *closure, const char *fn, scm_error *err);

/* ---- numbers in text, whatever the locale (common.c) -------------------- */

/* value as "%.17g" would print it in the C locale ('.' as the decimal
 * point), into buf; returns snprintf's length. */
int scm__format_double(char *buf, size_t cap, double value);
/* strtod in the C locale: *end is where the number ended (text when none). */
double scm__parse_double(const char *text, const char **end);

/* ---- formatting -------------------------------------------------------- */

/* Appends formatted text to buf (capacity cap, length *len), cutting at cap. */
void scm__append(char *buf, size_t cap, size_t *len, const char *fmt, ...)
    SCM__PRINTF(4, 5);

#endif
