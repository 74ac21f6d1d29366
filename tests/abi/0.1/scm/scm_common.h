/* scm_common.h: what every part of libscm shares.
 *
 * Conventions that hold for the whole library (the headers are the reference):
 *
 *  - Every fallible function returns an scm_status and, when the caller passes
 *    a non-NULL scm_error, fills it with the same status and a message that
 *    names the offending argument, symbol or index. On success the error is
 *    reset to SCM_OK and an empty message. Passing NULL for the error is
 *    always allowed.
 *  - A function that fails leaves every existing object exactly as it was.
 *  - Objects are handed back through out-parameters; on failure *out is left
 *    untouched.
 *  - Arrays cross the interface as (pointer, length) pairs in caller memory;
 *    lengths are checked, never assumed.
 *  - The library never prints, never aborts and never exits, and has no
 *    mutable global state.
 *  - Creation options come in *_def structs that start with struct_size; get
 *    one from the matching *_default_def() function and change what you
 *    need. Fields are only ever appended, so code compiled against an older
 *    header keeps working with a newer library.
 *  - Threads: immutable objects (complexes, spaces) may be used from any
 *    number of threads at once, including taking and dropping references.
 *    Mutable objects (states, tuggers, models while being edited) must be
 *    used by one thread at a time; concurrent read-only calls on a model
 *    that nobody is changing are safe. Reference counts are atomic with
 *    GCC, clang and MSVC; with another compiler, callers serialise taking
 *    and dropping references to one object themselves.
 *  - Platforms: C99 with IEEE-754 binary64 doubles, 8-bit bytes and a
 *    size_t of 32 or 64 bits; either byte order. Built as meson.build
 *    builds it (no contracted multiply-adds, SSE2 on 32-bit x86), the same
 *    calls give the same bytes on every target: x86-64, i686, aarch64,
 *    armhf, s390x (big-endian) and Windows are tested (scripts/cross).
 *    Text (messages, specs, files) is the same in any locale.
 */
#ifndef SCM_COMMON_H
#define SCM_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "scm_features.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(SCM_BUILDING_SHARED)
#define SCM_API __declspec(dllexport)
#elif defined(_WIN32) && !defined(SCM_STATIC)
#define SCM_API __declspec(dllimport)
#elif defined(__GNUC__) || defined(__clang__)
#define SCM_API __attribute__((visibility("default")))
#else
#define SCM_API
#endif

/* The status list. Append only: a value, once released, keeps its number,
 * name and meaning forever. Each entry: name, description. */
#define SCM_STATUS_LIST(X)                                                    \
    X(OK, "success")                                                          \
    X(ERR_INVALID_ARGUMENT, "invalid argument")                               \
    X(ERR_NO_MEMORY, "out of memory")                                         \
    X(ERR_SIZE, "array has the wrong size")                                   \
    X(ERR_NOT_FINITE, "value is NaN or infinite")                             \
    X(ERR_UNKNOWN_NAME, "unknown name")                                       \
    X(ERR_OUT_OF_RANGE, "index out of range")                                 \
    X(ERR_INVALID_COMPLEX, "not a valid simplicial complex")                  \
    X(ERR_NOT_IN_COMPLEX, "point is not in the complex")                      \
    X(ERR_MISMATCH, "objects belong to different state spaces")               \
    X(ERR_LIMIT, "a size limit was exceeded")                                 \
    X(ERR_UNSUPPORTED, "not supported by this build")                         \
    X(ERR_NUMERIC, "a numerical method failed")                              \
    X(ERR_IO, "reading or writing failed")

typedef enum scm_status {
#define SCM__STATUS_ENUM(name, text) SCM_##name,
    SCM_STATUS_LIST(SCM__STATUS_ENUM)
#undef SCM__STATUS_ENUM
    SCM__STATUS_END /* not a status; only marks the end of the list */
} scm_status;

/* "SCM_ERR_NO_MEMORY" for SCM_ERR_NO_MEMORY; "SCM_UNKNOWN_STATUS" for a
 * value outside the enum. The string is static. */
SCM_API const char *scm_status_name(scm_status status);
/* A one-line description ("out of memory"); static; never NULL. */
SCM_API const char *scm_status_string(scm_status status);

/* Size of scm_error.message, terminating NUL included. */
#define SCM_ERROR_MESSAGE_SIZE 512

/* Filled by fallible functions. This struct is frozen: it will never change
 * size or layout, so callers may allocate it anywhere. A message longer than
 * the buffer is cut, never overrun. */
typedef struct scm_error {
    scm_status status;
    char message[SCM_ERROR_MESSAGE_SIZE];
} scm_error;

/* Memory hooks, passed in *_def structs. Either both function pointers are
 * set or both are NULL (the C library's malloc and free). alloc returns NULL
 * on failure, which the library reports as SCM_ERR_NO_MEMORY; free is never
 * called with NULL. user_data is handed to both, untouched. They cover
 * every allocation libscm makes, scene files' JSON included (libscm's
 * private jansson, see scm_file.h); cairo alone allocates with malloc, for
 * its surfaces while a picture is written (it has no hooks, scm_cairo.h). */
typedef struct scm_allocator {
    void *(*alloc)(size_t size, void *user_data);
    void (*free)(void *ptr, void *user_data);
    void *user_data;
} scm_allocator;

/* Names (symbols, factors, parameters) are 1 to SCM_NAME_MAX bytes of
 * UTF-8 or ASCII with no whitespace, no control characters and none of
 * , ; : = { } [ ] so that they can be written in state specs unquoted. */
#define SCM_NAME_MAX 64

/* The largest number of factors a state space may have. */
#define SCM_MAX_FACTORS 64
/* The largest number of symbols in one simplex (a 63-dimensional simplex):
 * the hot paths keep per-simplex scratch on the stack. */
#define SCM_MAX_SIMPLEX_SIZE 64

/* Tolerance used when a state is set from weights: each weight may stray
 * this far outside [0, 1] (it is then clamped) and their sum this far from 1. */
#define SCM_WEIGHT_TOLERANCE 1e-9

/* Receives bytes a function writes (an image, a file); returns 0 on
 * success, non-zero to stop (the writer then fails with SCM_ERR_IO). */
typedef int (*scm_write_fn)(void *closure, const unsigned char *data, size_t length);

/* SCM_VERSION of the library actually linked, and its version string. */
SCM_API int scm_version(void);
SCM_API const char *scm_version_string(void);

#ifdef __cplusplus
}
#endif

#endif
