/* scm_file.h: scene files (JSON; docs/format.md is the format, with the
 * JSON Schema docs/scene.schema.json beside it).
 *
 * A file holds a whole scene: factors, named graphics, models (parameters
 * and modes, vertex configurations, per-zone discrete values, hysteresis
 * data, graphic, placement, what the model rides on), the draw order, tug
 * points with their locks, clips and behaviours. Loading validates
 * strictly: an unknown field, a wrong array length, a dangling name, a
 * duplicate name, a number that is not finite are all errors, each naming
 * its JSON path and its line and column:
 *
 *     scene.json:14:21: models[2].vertices[5]: expected 24 numbers, got 23
 *
 * A loaded file keeps its document: saving writes it back with the scene's
 * current factor states (and hysteretic "actual" values), numbers printed
 * so that they read back exactly, so load -> save -> load gives an
 * identical scene. What a host changes through the scene's own functions
 * -- placements, attachments, draw orders -- is not written: the document's
 * are.
 */
#ifndef SCM_FILE_H
#define SCM_FILE_H

#include "scm_clip.h"

#if !SCM_HAS_JSON
#error "this libscm was built without scene files (-Djson=disabled): scm_file.h is not available"
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scm_file scm_file;

typedef struct scm_file_def {
    size_t struct_size;              /* sizeof(scm_file_def) */
    const scm_allocator *allocator;  /* NULL: malloc and free */
    size_t max_bytes;                /* largest file; default 64 MiB */
    size_t max_depth;                /* deepest nesting of arrays/objects; 32 */
    size_t max_items;                /* longest array; default 1 << 20 */
} scm_file_def;
/* The limits are checked by one pass over the text before any JSON tree is
 * built, and so is the tree's size: a document whose tree would take more
 * than 32 times the text's size plus 1 MiB (many tiny values, "[],[],...")
 * is SCM_ERR_LIMIT. So a load's peak memory is bounded by about 33 times
 * the file's size (measured: 20 times for 62 MB of "0,"; 70 MB to refuse
 * a 64 MiB "[],[],..." that would have taken 3 GB).
 *
 * Every allocation of a load and a save goes through the def's allocator,
 * the JSON tree's included: libscm parses with a private copy of jansson
 * (src/third_party/jansson, linked in with its symbols hidden), so setting
 * that copy's hooks (json_set_alloc_funcs, one per copy) changes nothing
 * for a host that uses jansson itself. During a load or a save the hooks
 * allocate from the file's allocator of that thread (a thread-local
 * "current allocator"), and each block records its allocator, so a file's
 * tree is freed by the allocator that made it, from any thread. Running out
 * of memory anywhere, jansson included, is SCM_ERR_NO_MEMORY. */

SCM_API scm_file_def scm_file_default_def(void);

/* Loads and builds the scene in the file at path, or in len bytes of
 * memory (name is used in messages). path must be a regular file: a FIFO,
 * directory or device is SCM_ERR_IO at once (read a pipe yourself, within
 * your limit, and pass the bytes). SCM_ERR_IO for an unreadable file;
 * SCM_ERR_INVALID_ARGUMENT for a malformed or invalid document, the message
 * as above; SCM_ERR_LIMIT past the def's limits; and the statuses of the
 * building functions (SCM_ERR_INVALID_COMPLEX, ...), their messages
 * prefixed with the path. */
SCM_API scm_status scm_file_load(const scm_file_def *def, const char *path,
                                 scm_file **out, scm_error *err);
SCM_API scm_status scm_file_load_buffer(const scm_file_def *def, const char *data,
                                        size_t len, const char *name, scm_file **out,
                                        scm_error *err);
SCM_API void scm_file_destroy(scm_file *file);

/* Borrowed: valid while the file lives. */
SCM_API scm_scene *scm_file_scene(const scm_file *file);
SCM_API size_t scm_file_clip_count(const scm_file *file);
SCM_API scm_clip *scm_file_clip(const scm_file *file, size_t clip);
SCM_API const char *scm_file_clip_name(const scm_file *file, size_t clip);
/* A behaviour's "name" in the file (NULL: unnamed or out of range), and the
 * scene behaviour index of a name (SCM_ERR_UNKNOWN_NAME). Behaviours are
 * the scene's in file order. */
SCM_API const char *scm_file_behavior_name(const scm_file *file, size_t behavior);
SCM_API scm_status scm_file_behavior_index(const scm_file *file, const char *name,
                                           size_t *behavior, scm_error *err);
SCM_API scm_status scm_file_clip_index(const scm_file *file, const char *name,
                                       size_t *clip, scm_error *err);

/* Writes the document with the scene's current factor states (and models'
 * accumulated "actual" values). The file is replaced atomically: written
 * to a temporary file beside it, renamed over it when complete; on any
 * failure what was at path is untouched (SCM_ERR_IO names the path). */
SCM_API scm_status scm_file_save(scm_file *file, const char *path, scm_error *err);
SCM_API scm_status scm_file_write(scm_file *file, scm_write_fn fn, void *closure,
                                  scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
