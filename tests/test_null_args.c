/* Every public function, with NULL in each pointer parameter in turn
 * (tests/null_args.py writes the calls from the headers): a required
 * pointer is refused with a status and a message that names the function
 * and the parameter, the same with a NULL error; an optional one is taken;
 * a query given a NULL object answers 0 or NULL; nothing crashes. The
 * other parameters come from a fixture: the walker sample, loaded.
 *
 * And every function taking a struct that starts with struct_size (a
 * *_def, *_options, report, batch or polyline struct), with a caller's
 * struct of every size an older header's could have had (where each member
 * ends), in memory of exactly that size: under AddressSanitizer a read or
 * write past it fails the run. An older size answers as the current one
 * does (or is refused as too old, naming struct_size); a newer one and a
 * struct_size below a size_t's are refused, naming struct_size. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#if SCM_HAS_CAIRO
#include <cairo.h>
#include <scm/scm_cairo.h>
#endif

enum { RET_STATUS, RET_VOID, RET_VALUE };

typedef struct world {
    scm_file *file;
    scm_scene *scene;
    scm_clip *clip;
    scm_complex *complex;
    scm_complex *complexes[4];
    scm_space *space;
    scm_model *model;
    scm_graphic *graphic;
    scm_state *state;
    scm_instance *instance;
    scm_display_list *display_list;
    scm_tugger *tugger;
    scm_mesh *mesh;
    scm_mesh_report mesh_report;
    scm_tug_target target;
    scm_polyline polyline;
#if SCM_HAS_CAIRO
    cairo_surface_t *surface;
    cairo_t *cr;
#endif
    /* Buffers for everything else, large enough for any count the
     * fixture has (the counts passed are 0). */
    size_t sizes[4096];
    double doubles[4096];
    int ints[64];
    int32_t int32s[64];
    char chars[4096];
    unsigned char bytes[4096];
    const char *names[64];
    const char *const *name_lists[8];
    scm_binding bindings[64];
} world;

typedef struct case_result {
    scm_status status;
    int zero;
} case_result;

/* One struct parameter of one function, for the older-size sweep. */
typedef struct size_case {
    const char *function, *param, *type;
    size_t size;        /* this header's sizeof */
    const size_t *ends; /* where each member ends */
    size_t n_ends;
    void (*fill)(void *buf, size_t size); /* the defaults, as much as fits */
    int output;         /* the function writes it (a report, a batch) */
    scm_status (*call)(struct world *w, scm_error *err, void *buf);
} size_case;

typedef struct null_case {
    const char *function, *param;
    int index, optional, returns;
    void (*call)(world *w, scm_error *err, case_result *r);
} null_case;

static int sink(void *closure, const unsigned char *data, size_t length)
{
    (void)closure, (void)data, (void)length;
    return 0;
}

static const char *examples_dir;

/* A tug target of one row, already at its goal of 0. */
static scm_status eval_zero(void *user_data, const scm_state *state, double *values,
                            double *jacobian, size_t rows, size_t cols, scm_error *err)
{
    (void)user_data, (void)state, (void)err;
    memset(values, 0, rows * sizeof *values);
    if (jacobian != NULL)
        memset(jacobian, 0, rows * cols * sizeof *jacobian);
    return SCM_OK;
}

static const double zero_goal[1] = {0.0};

static scm_tug_target fill_target(void)
{
    scm_tug_target t = scm_tug_target_init();
    t.rows = 1;
    t.goal = zero_goal;
    t.eval = eval_zero;
    return t;
}

static world *world_open(void)
{
    world *w = calloc(1, sizeof *w);
    char path[4096];
    assert_non_null(w);
    snprintf(path, sizeof path, "%s/walker.json", examples_dir);
    expect_ok(scm_file_load(NULL, path, &w->file, &ok_err_));
    w->scene = scm_file_scene(w->file);
    w->clip = scm_file_clip(w->file, 0);
    w->complex = scm_scene_factor_complex(w->scene, 0);
    for (size_t i = 0; i < 4; i++)
        w->complexes[i] = w->complex;
    w->graphic = scm_scene_model_graphic(w->scene, 0);
    w->model = scm_instance_model(scm_scene_model_instance(w->scene, 0));
    w->space = scm_model_space(w->model);
    expect_ok(scm_state_create(NULL, w->space, &w->state, &ok_err_));
    expect_ok(scm_instance_create(NULL, w->model, &w->instance, &ok_err_));
    expect_ok(scm_display_list_create(NULL, &w->display_list, &ok_err_));
    expect_ok(scm_tugger_create(NULL, w->space, 16, &w->tugger, &ok_err_));
    expect_ok(scm_mesh_create(NULL, &w->mesh, &ok_err_));
    /* Items and batches to read (index 0 of each). Without GLU the fills
     * cannot be meshed (SCM_ERR_UNSUPPORTED): the mesh stays empty, and
     * reading a batch of it is refused alike at every struct size. */
    expect_ok(scm_scene_render(w->scene, w->display_list, &ok_err_));
    if (SCM_HAS_GLU)
        expect_ok(scm_mesh_build(w->mesh, w->display_list, NULL, NULL, &ok_err_));
    w->mesh_report.struct_size = sizeof w->mesh_report;
    w->polyline.struct_size = sizeof w->polyline;
    w->target = fill_target();
    assert_non_null(w->clip);
    assert_non_null(w->graphic);
    for (size_t i = 0; i < 64; i++)
        w->names[i] = "";
    for (size_t i = 0; i < 8; i++)
        w->name_lists[i] = w->names;
#if SCM_HAS_CAIRO
    w->surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8);
    w->cr = cairo_create(w->surface);
#endif
    return w;
}

static void world_close(world *w)
{
#if SCM_HAS_CAIRO
    cairo_destroy(w->cr);
    cairo_surface_destroy(w->surface);
#endif
    scm_tugger_destroy(w->tugger);
    scm_mesh_destroy(w->mesh);
    scm_display_list_destroy(w->display_list);
    scm_instance_destroy(w->instance);
    scm_state_destroy(w->state);
    scm_file_destroy(w->file);
    free(w);
}

#include "test_null_args_cases.h"
#include "test_struct_size_cases.h"

/* A refusal of a NULL names the parameter as the header does; a message
 * about another problem (the fixture passes counts of 0, which some
 * functions check first) is fine. */
static int names_param(const char *message, const char *param)
{
    char want[128];
    if (strstr(message, "is NULL") == NULL)
        return 1;
    snprintf(want, sizeof want, "'%s'", param);
    return strstr(message, want) != NULL;
}

/* 1 when the call refused the NULL as it must, else 0, saying why. */
static int refuses(const null_case *c, world *w)
{
    scm_error err;
    case_result r = {SCM_OK, 0}, quiet = {SCM_OK, 0};
    memset(&err, 0, sizeof err);
    c->call(w, &err, &r);
    c->call(w, NULL, &quiet);
    if (r.status == SCM_OK)
        print_error("%s with NULL '%s' succeeded\n", c->function, c->param);
    else if (quiet.status != r.status)
        print_error("%s with NULL '%s': %s, but %s with a NULL error\n", c->function,
                    c->param, scm_status_name(r.status), scm_status_name(quiet.status));
    else if (err.status != r.status || strstr(err.message, c->function) == NULL)
        print_error("%s with NULL '%s': the message \"%s\" does not name the function\n",
                    c->function, c->param, err.message);
    else if (!names_param(err.message, c->param))
        print_error("%s with NULL '%s': the message \"%s\" names another parameter\n",
                    c->function, c->param, err.message);
    else
        return 1;
    return 0;
}

static void test_every_pointer(void **unused)
{
    (void)unused;
    size_t n = sizeof null_cases / sizeof null_cases[0], refused = 0, taken = 0, bad = 0;
    world *w = world_open();
    for (size_t i = 0; i < n; i++) {
        const null_case *c = &null_cases[i];
        case_result r = {SCM_OK, 0};
        if (c->returns == RET_STATUS && !c->optional) {
            if (refuses(c, w))
                refused++;
            else
                bad++;
            continue;
        }
        c->call(w, NULL, &r);
        /* A query of a NULL object answers 0 or NULL. */
        if (c->returns == RET_VALUE && c->index == 0 && !r.zero) {
            print_error("%s(NULL, ...) did not return 0 or NULL\n", c->function);
            bad++;
        }
        /* What an optional NULL let through may have changed the fixture. */
        world_close(w);
        w = world_open();
        taken++;
    }
    world_close(w);
    print_message("%zu cases: %zu required pointers refused, %zu taken or queried, %zu wrong\n",
                  n, refused, taken, bad);
    assert_int_equal(bad, 0);
    assert_true(n > 300);
}

/* One call of c with a caller's struct of `alloc` bytes whose struct_size
 * says `size`, on a fresh fixture; its status, its message in *err. */
static scm_status sized_call(const size_case *c, size_t alloc, size_t size, scm_error *err)
{
    unsigned char *buf = malloc(alloc); /* exactly: ASan sees any byte past it */
    world *w = world_open();
    scm_status st;
    assert_non_null(buf);
    memset(buf, 0, alloc);
    c->fill(buf, alloc);
    memcpy(buf, &size, alloc < sizeof size ? alloc : sizeof size);
    memset(err, 0, sizeof *err);
    st = c->call(w, err, buf);
    if (alloc >= sizeof size) { /* the caller's struct_size is the caller's */
        size_t after;
        memcpy(&after, buf, sizeof after);
        if (after != size)
            print_error("%s: '%s'.struct_size %zu became %zu\n", c->function, c->param, size,
                        after);
        assert_int_equal(after, size);
    }
    world_close(w);
    free(buf);
    return st;
}

/* A refusal of the struct's size: invalid, naming the function and
 * struct_size. */
static int refused_size(const size_case *c, scm_status st, const scm_error *err,
                        size_t size)
{
    if (st == SCM_ERR_INVALID_ARGUMENT && strstr(err->message, c->function) == err->message &&
        strstr(err->message, "struct_size") != NULL)
        return 1;
    print_error("%s: '%s' (%s) with struct_size %zu: %s \"%s\", not a refusal naming "
                "struct_size\n", c->function, c->param, c->type, size, scm_status_name(st),
                err->message);
    return 0;
}

static void test_older_struct_sizes(void **unused)
{
    (void)unused;
    size_t n = sizeof size_cases / sizeof size_cases[0], calls = 0, older = 0, too_old = 0,
           bad = 0;
    for (size_t i = 0; i < n; i++) {
        const size_case *c = &size_cases[i];
        scm_error err, full_err;
        scm_status full = sized_call(c, c->size, c->size, &full_err), st;
        calls++;
        /* A newer header's struct (8 bytes more, zero) is refused: that
         * also shows the call reached the struct. */
        st = sized_call(c, c->size + 8, c->size + 8, &err);
        calls++;
        if (!refused_size(c, st, &err, c->size + 8))
            bad++;
        /* struct_size not set, or too small to be one: refused. */
        for (size_t size = 0; size < sizeof(size_t); size += sizeof(size_t) - 1) {
            st = sized_call(c, sizeof(size_t), size, &err);
            calls++;
            if (!refused_size(c, st, &err, size))
                bad++;
        }
        /* Every older size: the current answer, its fields' defaults
         * standing in for the missing ones; or refused as too old. */
        for (size_t k = 0; k < c->n_ends; k++) {
            size_t size = c->ends[k];
            if (size >= c->size || (k > 0 && size == c->ends[k - 1]))
                continue;
            st = sized_call(c, size, size, &err);
            calls++;
            /* The same status and message: a refusal of today's size for
             * another reason must not pass for an answer. */
            if (st == full && strcmp(err.message, full_err.message) == 0) {
                older++;
            } else if (st == SCM_ERR_INVALID_ARGUMENT &&
                       strstr(err.message, "struct_size") != NULL &&
                       strstr(err.message, c->function) == err.message) {
                too_old++;
            } else {
                print_error("%s: '%s' (%s) of %zu bytes: %s \"%s\", but %s \"%s\" with "
                            "%zu\n", c->function, c->param, c->type, size,
                            scm_status_name(st), err.message, scm_status_name(full),
                            full_err.message, c->size);
                bad++;
            }
        }
    }
    print_message("older struct sizes: %zu calls checked over %zu struct parameters: %zu "
                  "older sizes answered as today's, %zu refused as too old, %zu wrong\n",
                  calls, n, older, too_old, bad);
    assert_int_equal(bad, 0);
    assert_true(n >= 30);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_every_pointer),
                                       cmocka_unit_test(test_older_struct_sizes)};
    if (argc < 2) {
        fprintf(stderr, "usage: %s EXAMPLES_DIR\n", argv[0]);
        return 2;
    }
    examples_dir = argv[1];
    return cmocka_run_group_tests(tests, NULL, NULL);
}
