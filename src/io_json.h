/* io_json.h: what the scene-file modules share: the file's layout, the
 * loader's state, jansson's allocator hooks (io_json_memory.c) and error
 * location (io_json_locate.c). io_json_read.c loads (through io_json_read.h's
 * readers, one file per section), io_json_write.c saves. */
#ifndef SCM_IO_JSON_H
#define SCM_IO_JSON_H

#include <jansson.h>

#include "internal.h"
#include "scm_file.h"

#define FORMAT_NAME "scm-scene"
#define FORMAT_VERSION 1
#define MAX_GRAPHICS 256

typedef struct named_graphic {
    const char *name;
    scm_graphic *graphic;
    json_t *params; /* its parameter names */
} named_graphic;

struct scm_file {
    scm_allocator alloc;
    json_t *root;
    scm_scene *scene;
    scm_clip **clips;
    const char **clip_names;
    size_t n_clips;
    const char **behavior_names; /* per scene behaviour; NULL: unnamed */
    size_t n_behaviors;
};

typedef struct loader {
    scm_file *file;
    const char *text, *name;
    size_t len;
    scm_file_def def;
    char path[512];
    size_t path_len;
    named_graphic graphics[MAX_GRAPHICS];
    size_t n_graphics;
    scm_error *err;
} loader;

/* ---- jansson's memory (io_json_memory.c) -------------------------------- */

/* jansson's hooks (its memory.c calls them; never set at run time). */
void *scm__json_block_alloc(size_t size);
void scm__json_block_free(void *ptr);
/* Makes a the allocator jansson uses on this thread; returns the one
 * before, for the caller to restore. */
const scm_allocator *scm__json_use_allocator(const scm_allocator *a);
/* True when an allocation failed since the allocator was set: jansson
 * reports some of those as syntax errors ("string or '}' expected"). */
int scm__json_out_of_memory(void);

/* ---- error location (io_json_locate.c) --------------------------------- */

/* Fails with the message behind the loader's current JSON path and, found
 * by a scan of the text, its line and column. */
scm_status scm__json_fail(loader *ld, scm_status status, const char *fmt, ...)
    SCM__PRINTF(3, 4);
/* A building function failed: its message, behind the path. */
scm_status scm__json_passed_on(loader *ld, scm_status st);
/* The path stack: enter a member or an element (returning the length to
 * go back to), leave it again. */
size_t scm__json_enter_key(loader *ld, const char *key);
size_t scm__json_enter_index(loader *ld, size_t i);
void scm__json_leave(loader *ld, size_t old);
/* The JSON path of the value being read at byte `offset` of the text, for
 * jansson's own errors, which give only a line and column. */
void scm__json_path_at(const char *text, size_t len, size_t offset, char *out, size_t cap);
/* The def's limits and the tree's size, checked on the text before any
 * tree is built. */
scm_status scm__json_measure_text(const loader *ld, scm_error *err);

#endif
