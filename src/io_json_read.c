/* io_json_read.c: loading scene files: strict JSON (jansson) into scenes,
 * section by section (io_json_read_<section>.c), and the scm_file_*
 * accessors. Errors name the JSON path and its line and column
 * (io_json_locate.c). */
#include <math.h>
#include <stdint.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#if !defined(S_ISREG) && defined(S_IFMT) && defined(S_IFREG) /* Windows */
#define S_ISREG(m) (((m) & S_IFMT) == S_IFREG)
#endif

#include "internal.h" /* SCM__NONE */
#include "graphic.h"
#include "io_json_read.h"
#include "scene.h" /* scm__scene_set_file_owned */
#include "scm_behavior.h"

/* ---- loading ----------------------------------------------------------- */

scm_file_def scm_file_default_def(void)
{
    scm_file_def d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.max_bytes = (size_t)64 << 20;
    d.max_depth = 32;
    d.max_items = (size_t)1 << 20;
    return d;
}

/* The rule's name (docs/design.md); scm_file_default_def stays for 0.1's hosts. */
scm_file_def scm_file_def_init(void)
{
    return scm_file_default_def();
}

/* Each top-level section through its loader, entry by entry. */
static scm_status load_section(loader *ld, const char *key,
                               scm_status (*each)(loader *, json_t *, size_t))
{
    json_t *list = json_object_get(ld->file->root, key);
    size_t n, i, old;
    scm_status st = SCM_OK;
    if (list == NULL)
        return SCM_OK;
    old = enter_key(ld, key);
    st = get_array(ld, list, &n);
    if (st == SCM_OK && strcmp(key, "behaviors") == 0) {
        ld->file->behavior_names = scm__calloc(&ld->file->alloc, n + 1, sizeof(char *));
        if (ld->file->behavior_names == NULL)
            st = scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    }
    if (st == SCM_OK && strcmp(key, "clips") == 0) {
        ld->file->clips = scm__calloc(&ld->file->alloc, n + 1, sizeof *ld->file->clips);
        ld->file->clip_names = scm__calloc(&ld->file->alloc, n + 1, sizeof(char *));
        if (!ld->file->clips || !ld->file->clip_names)
            st = scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    }
    for (i = 0; i < n && st == SCM_OK; i++) {
        size_t o = enter_index(ld, i);
        st = each(ld, json_array_get(list, i), i);
        leave(ld, o);
    }
    leave(ld, old);
    return st;
}

static scm_status each_factor(loader *ld, json_t *v, size_t i) { (void)i; return load_factor(ld, v); }
static scm_status each_graphic(loader *ld, json_t *v, size_t i) { (void)i; return load_named_graphic(ld, v); }
static scm_status each_model(loader *ld, json_t *v, size_t i) { (void)i; return load_model(ld, v); }
static scm_status each_point(loader *ld, json_t *v, size_t i) { (void)i; return load_tug_point(ld, v); }
static scm_status each_clip(loader *ld, json_t *v, size_t i) { return load_clip(ld, v, i); }
/* A behaviour, and its optional "name" (distinct; the string lives in the
 * document, which the file keeps). */
static scm_status each_behavior(loader *ld, json_t *v, size_t i)
{
    scm_file *file = ld->file;
    json_t *nv = json_is_object(v) ? json_object_get(v, "name") : NULL;
    scm_status st = load_behavior(ld, v);
    if (st == SCM_OK)
        file->n_behaviors = i + 1;
    if (st != SCM_OK || nv == NULL)
        return st;
    {
        size_t o = enter_key(ld, "name");
        if (!json_is_string(nv))
            st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a name");
        else
            st = check_file_name(ld, json_string_value(nv), "behaviour", i);
        if (st == SCM_OK &&
            find_name(file->behavior_names, i, json_string_value(nv)) != SCM__NONE)
            st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "two behaviours named '%s'",
                         json_string_value(nv));
        leave(ld, o);
    }
    if (st == SCM_OK)
        file->behavior_names[i] = json_string_value(nv);
    return st;
}

static scm_status load_document(loader *ld)
{
    static const char *const allowed[] = {"format", "version", "factors", "graphics",
                                          "models", "draw_order", "tug_points", "clips",
                                          "behaviors", NULL};
    static const char *const required[] = {"format", "version", NULL};
    const char *format;
    double version;
    scm_status st = check_object(ld, ld->file->root, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, ld->file->root, "format", get_string(ld, v_, &format));
    if (strcmp(format, FORMAT_NAME) != 0) {
        size_t old = enter_key(ld, "format");
        st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected \"%s\", got \"%s\"", FORMAT_NAME,
                     format);
        leave(ld, old);
        return st;
    }
    MEMBER(ld, ld->file->root, "version", get_number(ld, v_, &version));
    if (version != FORMAT_VERSION) {
        size_t old = enter_key(ld, "version");
        st = fail_at(ld, SCM_ERR_UNSUPPORTED, "version %g; this libscm reads version %d",
                     version, FORMAT_VERSION);
        leave(ld, old);
        return st;
    }
    if ((st = load_section(ld, "factors", each_factor)) != SCM_OK ||
        (st = load_section(ld, "graphics", each_graphic)) != SCM_OK ||
        (st = load_section(ld, "models", each_model)) != SCM_OK ||
        (st = load_draw_order(ld)) != SCM_OK ||
        (st = load_section(ld, "tug_points", each_point)) != SCM_OK ||
        (st = load_section(ld, "clips", each_clip)) != SCM_OK ||
        (st = load_section(ld, "behaviors", each_behavior)) != SCM_OK)
        return st;
    return SCM_OK;
}

void scm_file_destroy(scm_file *f)
{
    scm_allocator a;
    size_t i;
    if (f == NULL)
        return;
    a = f->alloc;
    for (i = 0; i < f->n_clips; i++)
        scm_clip_destroy(f->clips[i]);
    scm__free(&a, f->clips);
    scm__free(&a, f->clip_names);
    scm__free(&a, f->behavior_names);
    if (f->scene != NULL)
        scm__scene_set_file_owned(f->scene, 0);
    scm_scene_destroy(f->scene);
    json_decref(f->root);
    scm__free(&a, f);
}

scm_status scm_file_load_buffer(const scm_file_def *def, const char *data, size_t len,
                                const char *name, scm_file **out, scm_error *err)
{
    static const char fn[] = "scm_file_load_buffer";
    loader *ld;
    scm_allocator alloc;
    const scm_allocator *previous;
    json_error_t jerr;
    scm_scene_def sdef = scm_scene_default_def();
    scm_status st;
    size_t i;
    SCM__CHECK_ARG(err, fn, data);
    SCM__CHECK_ARG(err, fn, out);
    if (name == NULL)
        name = "(buffer)";
    {
        scm_file_def d = scm_file_default_def();
        if ((st = scm__def_read(&d, def, sizeof d, fn, err)) != SCM_OK)
            return st;
        st = scm__allocator_init(&alloc, d.allocator, fn, err);
        if (st != SCM_OK)
            return st;
        if (len > d.max_bytes)
            return scm__fail(err, SCM_ERR_LIMIT, "%s: %zu bytes, more than the limit %zu",
                             name, len, d.max_bytes);
        ld = scm__calloc(&alloc, 1, sizeof *ld);
        if (ld == NULL)
            return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
        ld->def = d;
    }
    ld->text = data;
    ld->len = len;
    ld->name = name;
    ld->err = err;
    ld->file = scm__calloc(&alloc, 1, sizeof *ld->file);
    if (ld->file == NULL) {
        scm__free(&alloc, ld);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    ld->file->alloc = alloc;
    previous = scm__json_use_allocator(&ld->file->alloc);
    st = scm__json_measure_text(ld, err);
    ld->file->root = st == SCM_OK ? json_loadb(data, len, JSON_REJECT_DUPLICATES, &jerr) : NULL;
    if (st != SCM_OK) {
        /* refused before any tree was built */
    } else if (ld->file->root == NULL) {
        /* jansson says nothing when its first allocation fails */
        if (scm__json_out_of_memory() || json_error_code(&jerr) == json_error_out_of_memory ||
            jerr.text[0] == '\0')
            st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory while parsing", name);
        else {
            char where[256];
            scm__json_path_at(data, len, (size_t)(jerr.position > 0 ? jerr.position - 1 : 0), where,
                    sizeof where);
            st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s:%d:%d: %s: %s", name, jerr.line,
                           jerr.column, where, jerr.text);
        }
    } else if (scm__json_out_of_memory()) {
        /* jansson's lexer drops a character when its buffer cannot grow
         * and goes on (found failing one allocation at a time): the tree
         * may hold a mangled string, so it is not read at all. */
        st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory while parsing", name);
    } else {
        sdef.allocator = &alloc;
        st = scm_scene_create(&sdef, &ld->file->scene, err);
        if (st == SCM_OK) {
            scm__scene_set_file_owned(ld->file->scene, 1);
            st = load_document(ld);
        }
        /* An allocation jansson let pass, whatever the document's reading
         * then made of it, is what went wrong. */
        if (scm__json_out_of_memory() && st != SCM_ERR_NO_MEMORY)
            st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", name);
    }
    for (i = 0; i < ld->n_graphics; i++) /* the models hold what they use */
        scm_graphic_destroy(ld->graphics[i].graphic);
    if (st == SCM_OK) {
        *out = ld->file;
        scm__ok(err);
    } else {
        scm_file_destroy(ld->file);
    }
    scm__json_use_allocator(previous);
    scm__free(&alloc, ld);
    return st;
}

/* Reads all of f into a new buffer (*data, *size), at most limit bytes.
 * Reading rather than asking for the size (ftell's long is 32 bits on
 * Windows and on 32-bit targets) keeps the limit exact everywhere. */
static scm_status read_whole(FILE *f, const scm_allocator *alloc, size_t limit, char **data,
                             size_t *size, const char *fn, const char *path, scm_error *err)
{
    size_t cap, n = 0, got;
    char *buf, *bigger;
    if (limit == SIZE_MAX)
        limit = SIZE_MAX - 1; /* so that limit + 1 is a size */
    cap = limit < 65535 ? limit + 1 : 65536;
    buf = scm__calloc(alloc, cap, 1);
    while (buf != NULL && (got = fread(buf + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n > limit) {
            scm__free(alloc, buf);
            return scm__fail(err, SCM_ERR_LIMIT, "%s: '%s' is more than the limit %zu bytes "
                             "(scm_file_def.max_bytes)", fn, path, limit);
        }
        if (n == cap) { /* double, but never past the limit's one byte more */
            size_t next = cap > (limit - 1) / 2 ? limit + 1 : 2 * cap;
            bigger = scm__calloc(alloc, next, 1);
            if (bigger != NULL)
                memcpy(bigger, buf, n);
            scm__free(alloc, buf);
            buf = bigger;
            cap = next;
        }
    }
    if (buf == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    if (ferror(f)) {
        char eb[SCM__ERRNO_BUF];
        int e = errno;
        scm__free(alloc, buf);
        return scm__fail(err, SCM_ERR_IO, "%s: cannot read '%s': %s", fn, path,
                         scm__errno_text(e, eb));
    }
    *data = buf;
    *size = n;
    return SCM_OK;
}

scm_status scm_file_load(const scm_file_def *def, const char *path, scm_file **out,
                         scm_error *err)
{
    static const char fn[] = "scm_file_load";
    char eb[SCM__ERRNO_BUF];
    FILE *f;
    char *data = NULL;
    size_t size = 0, limit = scm_file_default_def().max_bytes;
    scm_allocator alloc;
    scm_status st;
    SCM__CHECK_ARG(err, fn, path);
    st = SCM__DEF_ALLOCATOR(def, NULL, &alloc, fn, err);
    if (st != SCM_OK)
        return st;
    if (def != NULL && SCM__DEF_HAS(def, scm_file_def, max_bytes) && def->max_bytes)
        limit = def->max_bytes;
    {
        /* Only regular files: opening a FIFO blocks until someone writes,
         * and a directory or a device has no size to check. */
        struct stat info;
        if (stat(path, &info) != 0)
            return scm__fail(err, SCM_ERR_IO, "%s: cannot open '%s': %s", fn, path,
                             scm__errno_text(errno, eb));
        if (!S_ISREG(info.st_mode))
            return scm__fail(err, SCM_ERR_IO, "%s: '%s' is not a regular file (a directory, "
                             "pipe or device); give a file, or load a buffer "
                             "(scm_file_load_buffer)", fn, path);
    }
    f = fopen(path, "rb");
    if (f == NULL)
        return scm__fail(err, SCM_ERR_IO, "%s: cannot open '%s': %s", fn, path,
                         scm__errno_text(errno, eb));
    st = read_whole(f, &alloc, limit, &data, &size, fn, path, err);
    fclose(f);
    if (st != SCM_OK)
        return st;
    st = scm_file_load_buffer(def, data, size, path, out, err);
    scm__free(&alloc, data);
    return st;
}

scm_scene *scm_file_scene(const scm_file *f) { return f ? f->scene : NULL; }
size_t scm_file_clip_count(const scm_file *f) { return f ? f->n_clips : 0; }

scm_clip *scm_file_clip(const scm_file *f, size_t i)
{
    return (f && i < f->n_clips) ? f->clips[i] : NULL;
}

const char *scm_file_clip_name(const scm_file *f, size_t i)
{
    return (f && i < f->n_clips) ? f->clip_names[i] : NULL;
}

const char *scm_file_behavior_name(const scm_file *f, size_t behavior)
{
    return (f && behavior < f->n_behaviors) ? f->behavior_names[behavior] : NULL;
}

scm_status scm_file_behavior_index(const scm_file *f, const char *name, size_t *behavior,
                                   scm_error *err)
{
    size_t i;
    SCM__CHECK_PARAM(err, "scm_file_behavior_index", f, "file");
    SCM__CHECK_ARG(err, "scm_file_behavior_index", name);
    SCM__CHECK_ARG(err, "scm_file_behavior_index", behavior);
    i = find_name(f->behavior_names, f->n_behaviors, name);
    if (i == SCM__NONE)
        return scm__fail(err, SCM_ERR_UNKNOWN_NAME, "no behaviour named '%s'", name);
    *behavior = i;
    return scm__ok(err);
}

scm_status scm_file_clip_index(const scm_file *f, const char *name, size_t *clip,
                               scm_error *err)
{
    size_t i;
    SCM__CHECK_PARAM(err, "scm_file_clip_index", f, "file");
    SCM__CHECK_ARG(err, "scm_file_clip_index", name);
    SCM__CHECK_ARG(err, "scm_file_clip_index", clip);
    i = find_name(f->clip_names, f->n_clips, name);
    if (i == SCM__NONE)
        return scm__fail(err, SCM_ERR_UNKNOWN_NAME, "no clip named '%s'", name);
    *clip = i;
    return scm__ok(err);
}
