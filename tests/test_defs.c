/* Creation options shared by every object: each constructor's def is
 * checked the same way (scm__def_allocator). A def from a newer header (a
 * larger struct_size) is refused, naming struct_size, with *out left NULL;
 * one from an older header that ends before `allocator` gets the defaults;
 * the def's allocator serves every allocation of the object, and a NULL
 * allocator falls back on the default (or the parent object's). */
#include <string.h>

#include "support.h"
#if SCM_HAS_JSON
#include <scm/scm_file.h>
#endif
#if SCM_HAS_CAIRO
#include <scm/scm_cairo.h>
#endif

typedef struct fixture {
    scm_complex *c;
    scm_space *space;
    scm_model *model;
} fixture;

static const char *const symbols[] = {"a", "b"};
static const char *const members[] = {"a", "b"};
static const size_t sizes[] = {2};
static const char *const params[] = {"x"};
static const char doc[] =
    "{\"format\": \"scm-scene\", \"version\": 1,"
    " \"factors\": [{\"name\": \"S\", \"symbols\": [\"a\", \"b\"], \"simplices\": [[\"a\", \"b\"]]}],"
    " \"models\": [{\"name\": \"m\", \"factors\": [\"S\"], \"parameters\": [\"x\"],"
    " \"vertices\": [[0], [1]]}]}";

/* Runs one constructor with def and destroys what it made; *made tells
 * whether it made something. */
#define CREATE(type, make, destroy)                                           \
    do {                                                                      \
        type *obj_ = NULL;                                                    \
        st = (make);                                                          \
        made = obj_ != NULL;                                                  \
        if (obj_ != NULL)                                                     \
            destroy(obj_);                                                    \
    } while (0)

/* Every object kind, made with a def whose struct_size and allocator are
 * given. Returns the status; *made says whether an object came out. */
static scm_status create(int kind, const fixture *fx, size_t struct_size,
                         const scm_allocator *allocator, int *made_out, scm_error *err)
{
    scm_status st = SCM_ERR_INVALID_ARGUMENT;
    int made = 0;
#define DEF(type, fn)                                                         \
    type d = fn();                                                            \
    d.struct_size = struct_size;                                              \
    d.allocator = allocator
    switch (kind) {
    case 0: {
        DEF(scm_complex_def, scm_complex_default_def);
        CREATE(scm_complex, scm_complex_create_named(&d, 2, symbols, 1, sizes, members,
                                                     &obj_, err), scm_complex_destroy);
        break;
    }
    case 1: {
        DEF(scm_space_def, scm_space_default_def);
        scm_complex *f[1];
        f[0] = fx->c;
        CREATE(scm_space, scm_space_create(&d, 1, f, NULL, &obj_, err), scm_space_destroy);
        break;
    }
    case 2: {
        DEF(scm_model_def, scm_model_default_def);
        CREATE(scm_model, scm_model_create(&d, fx->space, 1, params, &obj_, err),
               scm_model_destroy);
        break;
    }
    case 3: {
        DEF(scm_state_def, scm_state_default_def);
        CREATE(scm_state, scm_state_create(&d, fx->space, &obj_, err), scm_state_destroy);
        break;
    }
    case 4: {
        DEF(scm_tugger_def, scm_tugger_default_def);
        CREATE(scm_tugger, scm_tugger_create(&d, fx->space, 2, &obj_, err),
               scm_tugger_destroy);
        break;
    }
    case 5: {
        DEF(scm_instance_def, scm_instance_default_def);
        CREATE(scm_instance, scm_instance_create(&d, fx->model, &obj_, err),
               scm_instance_destroy);
        break;
    }
    case 6: {
        DEF(scm_graphic_def, scm_graphic_default_def);
        CREATE(scm_graphic, scm_graphic_create(&d, 1, &obj_, err), scm_graphic_destroy);
        break;
    }
    case 7: {
        DEF(scm_scene_def, scm_scene_default_def);
        CREATE(scm_scene, scm_scene_create(&d, &obj_, err), scm_scene_destroy);
        break;
    }
#if SCM_HAS_JSON
    case 8: {
        DEF(scm_file_def, scm_file_default_def);
        CREATE(scm_file, scm_file_load_buffer(&d, doc, strlen(doc), "doc", &obj_, err),
               scm_file_destroy);
        break;
    }
#endif
    default:
        break;
    }
#undef DEF
    *made_out = made;
    return st;
}

#if SCM_HAS_JSON
#define N_KINDS 9
#else
#define N_KINDS 8
#endif

static void every_constructor_checks_its_def(void **unused)
{
    fixture fx;
    int kind;
    (void)unused;
    fx.c = make_complex("a b", "a b");
    expect_ok(scm_space_create(NULL, 1, &fx.c, NULL, &fx.space, NULL));
    expect_ok(scm_model_create(NULL, fx.space, 1, params, &fx.model, NULL));
    for (kind = 0; kind < N_KINDS; kind++) {
        test_allocator counted;
        scm_error err;
        int made;
        /* Newer header (larger than any def): refused, nothing made. */
        expect_error(&err, create(kind, &fx, 4096, NULL, &made, &err),
                     SCM_ERR_INVALID_ARGUMENT, "struct_size");
        assert_false(made);
        /* Too small even for struct_size. */
        expect_error(&err, create(kind, &fx, 1, NULL, &made, &err),
                     SCM_ERR_INVALID_ARGUMENT, "struct_size");
        assert_false(made);
        /* Older header, ending before allocator: defaults, the allocator
         * given past the end is not read. */
        test_allocator_init(&counted, -1);
        expect_ok(create(kind, &fx, sizeof(size_t), &counted.hooks, &made, &err));
        assert_true(made);
        assert_int_equal(counted.allocs, 0);
        /* The def's allocator serves every allocation and gets every one
         * back. */
        {
            size_t sizes_by_kind[N_KINDS] = {
                sizeof(scm_complex_def), sizeof(scm_space_def), sizeof(scm_model_def),
                sizeof(scm_state_def),   sizeof(scm_tugger_def), sizeof(scm_instance_def),
                sizeof(scm_graphic_def), sizeof(scm_scene_def),
#if SCM_HAS_JSON
                sizeof(scm_file_def),
#endif
            };
            expect_ok(create(kind, &fx, sizes_by_kind[kind], &counted.hooks, &made, &err));
            assert_true(made);
            if (counted.allocs == 0)
                fail_msg("kind %d: the def's allocator was not used", kind);
            assert_int_equal(counted.allocs, counted.frees);
            /* An allocator missing one of its hooks is refused by name. */
            {
                scm_allocator half = counted.hooks;
                half.free = NULL;
                expect_error(&err, create(kind, &fx, sizes_by_kind[kind], &half, &made, &err),
                             SCM_ERR_INVALID_ARGUMENT, "allocator");
                assert_false(made);
            }
        }
    }
    scm_model_destroy(fx.model);
    scm_space_destroy(fx.space);
    scm_complex_destroy(fx.c);
}

/* The initialiser rule (docs/design.md): every struct's <type>_init, and
 * 0.1's *_default_def and *_default_options names as aliases returning the
 * same bytes (each initialiser clears its struct before it sets it). */
#define SAME(type, init, alias)                                               \
    do {                                                                      \
        type a_ = init(), b_ = alias();                                       \
        assert_int_equal(a_.struct_size, sizeof(type));                       \
        assert_memory_equal(&a_, &b_, sizeof(type));                          \
    } while (0)

static void every_alias_returns_its_initialisers_defaults(void **unused)
{
    (void)unused;
    SAME(scm_attach_def, scm_attach_def_init, scm_attach_default_def);
    SAME(scm_complex_def, scm_complex_def_init, scm_complex_default_def);
    SAME(scm_graphic_def, scm_graphic_def_init, scm_graphic_default_def);
    SAME(scm_instance_def, scm_instance_def_init, scm_instance_default_def);
    SAME(scm_mass_spring_def, scm_mass_spring_def_init, scm_mass_spring_default_def);
    SAME(scm_mesh_options, scm_mesh_options_init, scm_mesh_default_options);
    SAME(scm_model_def, scm_model_def_init, scm_model_default_def);
    SAME(scm_oscillator_def, scm_oscillator_def_init, scm_oscillator_default_def);
    SAME(scm_scene_def, scm_scene_def_init, scm_scene_default_def);
    SAME(scm_space_def, scm_space_def_init, scm_space_default_def);
    SAME(scm_squash_def, scm_squash_def_init, scm_squash_default_def);
    SAME(scm_state_def, scm_state_def_init, scm_state_default_def);
    SAME(scm_tug_options, scm_tug_options_init, scm_tug_default_options);
    SAME(scm_tugger_def, scm_tugger_def_init, scm_tugger_default_def);
#if SCM_HAS_JSON
    SAME(scm_file_def, scm_file_def_init, scm_file_default_def);
#endif
#if SCM_HAS_CAIRO
    SAME(scm_render_options, scm_render_options_init, scm_render_default_options);
#endif
    /* The three that were always named by the rule. */
    assert_int_equal(scm_gradient_def_init().struct_size, sizeof(scm_gradient_def));
    assert_int_equal(scm_path_def_init().struct_size, sizeof(scm_path_def));
    assert_int_equal(scm_mesh_report_init().struct_size, sizeof(scm_mesh_report));
}
#undef SAME

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_constructor_checks_its_def),
        cmocka_unit_test(every_alias_returns_its_initialisers_defaults),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
