/* memory_sink.h: a growable, NUL-terminated memory sink for the library's
 * scm_write_fn writers (scm_file_write, scm_cairo_write): what the tests,
 * the fuzz targets, the scm tool and the JavaScript glue save into.
 *
 * Header-only and outside the library's interface: the library itself never
 * writes to memory this way, and a public type would be frozen forever for
 * fifteen lines every host can write. Each program that includes it gets
 * its own static copy, so it needs no link against anything but the C
 * library (scripts/web compiles bindings/js/scm_js.c for WASI, which has
 * realloc). */
#ifndef SCM_MEMORY_SINK_H
#define SCM_MEMORY_SINK_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Start from {NULL, 0, 0}; after the writes data holds len bytes and a NUL
 * (data is NULL when nothing was written); free(data) when done. */
typedef struct memory_sink {
    char *data;
    size_t len, cap;
} memory_sink;

/* An scm_write_fn: appends data to the memory_sink `closure`. Returns 0, or
 * 1 (the writer then fails with SCM_ERR_IO) when the bytes and the NUL
 * would not fit in a size_t or realloc fails; the sink is then as it was. */
static inline int memory_sink_write(void *closure, const unsigned char *data, size_t len)
{
    memory_sink *b = closure;
    size_t need;
    if (len >= SIZE_MAX - b->len) /* len + b->len + 1 would wrap around */
        return 1;
    need = b->len + len + 1;
    if (need > b->cap) {
        size_t cap = need <= SIZE_MAX / 2 ? 2 * need : need;
        char *grown = realloc(b->data, cap);
        if (grown == NULL)
            return 1;
        b->data = grown;
        b->cap = cap;
    }
    memcpy(b->data + b->len, data, len);
    b->len += len;
    b->data[b->len] = '\0';
    return 0;
}

#endif
