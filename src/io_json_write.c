/* io_json_write.c: saving scene files: the loaded document with the
 * scene's current states, replaced atomically (file_output.c). */
#include <stdio.h>

#include "io_json.h"

typedef struct dump_target {
    scm_write_fn fn;
    void *closure;
} dump_target;

static int dump_to(const char *buffer, size_t size, void *data)
{
    const dump_target *t = data;
    return t->fn(t->closure, (const unsigned char *)buffer, size) == 0 ? 0 : -1;
}

/* Each model's "actual": the hysteretic parameters' values, which are not
 * a function of state and so must be saved. Returns 0, or -1 out of memory. */
static int save_actual(scm_file *f)
{
    json_t *models = json_object_get(f->root, "models");
    size_t i, p;
    for (i = 0; i < json_array_size(models); i++) {
        const scm_instance *inst = scm_scene_model_instance(f->scene, i);
        const scm_model *m = scm_instance_model(inst);
        json_t *actual = NULL;
        for (p = 0; p < scm_model_param_count(m); p++) {
            double value;
            if (scm_model_param_mode(m, p) == SCM_PARAM_CONSERVATIVE)
                continue;
            if (actual == NULL && (actual = json_object()) == NULL)
                return -1;
            scm_instance_get_actual(inst, p, &value, NULL);
            if (json_object_set_new(actual, scm_model_param_name(m, p), json_real(value)) != 0) {
                json_decref(actual);
                return -1;
            }
        }
        if (actual != NULL && json_object_set_new(json_array_get(models, i), "actual",
                                                  actual) != 0)
            return -1;
    }
    return 0;
}

/* The document with the scene's current states into jansson's tree. */
static scm_status update_document(scm_file *f, const char *fn_name, scm_error *err)
{
    json_t *factors = json_object_get(f->root, "factors");
    size_t i, j;
    for (i = 0; i < json_array_size(factors); i++) { /* the current states */
        json_t *fo = json_array_get(factors, i), *state = json_object();
        const scm_complex *c = scm_scene_factor_complex(f->scene, i);
        size_t n = scm_complex_symbol_count(c);
        double *w = scm__calloc(&f->alloc, n, sizeof(double));
        if (state == NULL || w == NULL) {
            json_decref(state);
            scm__free(&f->alloc, w);
            return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn_name);
        }
        scm_scene_get_factor(f->scene, i, NULL, w, n, NULL);
        for (j = 0; j < n; j++)
            if (w[j] != 0.0)
                json_object_set_new(state, scm_complex_symbol_name(c, j), json_real(w[j]));
        json_object_set_new(fo, "state", state);
        scm__free(&f->alloc, w);
    }
    if (save_actual(f) != 0)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn_name);
    return SCM_OK;
}

scm_status scm_file_write(scm_file *f, scm_write_fn fn, void *closure, scm_error *err)
{
    static const char fn_name[] = "scm_file_write";
    const scm_allocator *previous;
    scm_status st;
    SCM__CHECK_PARAM(err, fn_name, f, "file");
    SCM__CHECK_ARG(err, fn_name, fn);
    previous = scm__json_use_allocator(&f->alloc);
    st = update_document(f, fn_name, err);
    if (st == SCM_OK && scm__json_out_of_memory()) /* a member jansson could not add */
        st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn_name);
    if (st == SCM_OK) {
        dump_target t;
        t.fn = fn;
        t.closure = closure;
        if (json_dump_callback(f->root, dump_to, &t,
                               JSON_INDENT(2) | JSON_REAL_PRECISION(17)) != 0)
            st = scm__json_out_of_memory()
                     ? scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn_name)
                     : scm__fail(err, SCM_ERR_IO, "%s: writing failed", fn_name);
    }
    scm__json_use_allocator(previous);
    return st == SCM_OK ? scm__ok(err) : st;
}

static int write_file(void *closure, const unsigned char *data, size_t len)
{
    return fwrite(data, 1, len, (FILE *)closure) == len ? 0 : 1;
}

static scm_status save_body(void *closure, FILE *out, scm_error *err)
{
    scm_status st = scm_file_write(closure, write_file, out, err);
    if (st == SCM_OK && fputc('\n', out) == EOF)
        st = scm__fail(err, SCM_ERR_IO, "scm_file_save: writing failed");
    return st;
}

scm_status scm_file_save(scm_file *f, const char *path, scm_error *err)
{
    static const char fn[] = "scm_file_save";
    SCM__CHECK_PARAM(err, fn, f, "file");
    SCM__CHECK_ARG(err, fn, path);
    return scm__write_file(&f->alloc, path, save_body, f, fn, err);
}
