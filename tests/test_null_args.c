/* Every public function, with NULL in each pointer parameter in turn
 * (tests/null_args.py writes the calls from the headers): a required
 * pointer is refused with a status and a message that names the function
 * and the parameter, the same with a NULL error; an optional one is taken;
 * a query given a NULL object answers 0 or NULL; nothing crashes. The
 * other parameters come from a fixture: the walker sample, loaded. */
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
    w->mesh_report.struct_size = sizeof w->mesh_report;
    w->polyline.struct_size = sizeof w->polyline;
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

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_every_pointer)};
    if (argc < 2) {
        fprintf(stderr, "usage: %s EXAMPLES_DIR\n", argv[0]);
        return 2;
    }
    examples_dir = argv[1];
    return cmocka_run_group_tests(tests, NULL, NULL);
}
