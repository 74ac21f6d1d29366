/* test_file.c: scene files: the bundled examples load, load-save-load is
 * identical, and malformed documents are refused with their JSON path and
 * line and column. Usage: test_file EXAMPLES_DIR */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm_file.h>

static const char *examples;
static const char *const names[] = {"s1xs2.json", "arm.json", "wheel.json", "walker.json",
                                    "trapeze.json", "cartoon.json", "fern.json",
                                    "beach.json", "bounce.json"};
#define N_NAMES (sizeof names / sizeof names[0])

static scm_file *load(const char *name) { return load_example_file(examples, name); }

static void examples_load(void **unused)
{
    size_t i;
    (void)unused;
    for (i = 0; i < N_NAMES; i++) {
        scm_file *f = load(names[i]);
        scm_scene *sc = scm_file_scene(f);
        assert_true(scm_scene_model_count(sc) >= 1);
        assert_true(scm_scene_tug_point_count(sc) >= 1);
        scm_file_destroy(f);
    }
}

static void save_then_load_is_identical(void **unused)
{
    size_t i;
    (void)unused;
    for (i = 0; i < N_NAMES; i++) {
        scm_file *a = load(names[i]), *b = NULL;
        memory_sink first = {NULL, 0, 0}, second = {NULL, 0, 0};
        char spec_a[4096], spec_b[4096];
        size_t m;
        /* Move the state first, so saving has something of its own. */
        {
            scm_scene *sc = scm_file_scene(a);
            double goal[2], xy[2];
            expect_ok(scm_scene_tug_point_position(sc, 0, xy, NULL));
            goal[0] = xy[0] + 3.0 / 7.0;
            goal[1] = xy[1] - 1.0 / 3.0;
            expect_ok(scm_scene_tug(sc, 0, goal, NULL, 0, NULL, NULL, NULL));
        }
        expect_ok(scm_file_write(a, memory_sink_write, &first, NULL));
        expect_ok(scm_file_load_buffer(NULL, first.data, first.len, "saved", &b, NULL));
        expect_ok(scm_file_write(b, memory_sink_write, &second, NULL));
        assert_int_equal(first.len, second.len);
        assert_memory_equal(first.data, second.data, first.len);
        expect_ok(scm_scene_get_spec(scm_file_scene(a), spec_a, sizeof spec_a, NULL, NULL));
        expect_ok(scm_scene_get_spec(scm_file_scene(b), spec_b, sizeof spec_b, NULL, NULL));
        assert_string_equal(spec_a, spec_b); /* doubles exactly */
        for (m = 0; m < scm_scene_model_count(scm_file_scene(a)); m++) {
            const scm_model *ma = scm_instance_model(scm_scene_model_instance(scm_file_scene(a), m));
            const scm_model *mb = scm_instance_model(scm_scene_model_instance(scm_file_scene(b), m));
            size_t n = scm_space_vertex_count(scm_model_space(ma)) * scm_model_param_count(ma);
            double *va = malloc(n * sizeof *va), *vb = malloc(n * sizeof *vb);
            expect_ok(scm_model_get_vertices(ma, va, n, NULL));
            expect_ok(scm_model_get_vertices(mb, vb, n, NULL));
            assert_memory_equal(va, vb, n * sizeof *va);
            free(va);
            free(vb);
        }
        free(first.data);
        free(second.data);
        scm_file_destroy(a);
        scm_file_destroy(b);
    }
}

/* The wheel rolled, lifted, moved back and lowered: its rotation is not a
 * function of state, so the file keeps it and loading restores it. */
static void saving_keeps_accumulated_values(void **unused)
{
    scm_file *a = load("wheel.json"), *b = NULL;
    scm_scene *sc = scm_file_scene(a);
    memory_sink saved = {NULL, 0, 0};
    /* pos weight on L, and whether up in the air: roll right, lift, move
     * back, lower. */
    const double at_l[] = {0.2, 0.2, 0.9, 0.9};
    const int up[] = {0, 1, 1, 0};
    size_t k, pos, height, theta;
    double before, after;
    (void)unused;
    expect_ok(scm_scene_factor_index(sc, "pos", &pos, NULL));
    expect_ok(scm_scene_factor_index(sc, "height", &height, NULL));
    expect_ok(scm_model_param_index(scm_instance_model(scm_scene_model_instance(sc, 0)),
                                    "theta", &theta, NULL));
    for (k = 0; k < 4; k++) {
        double p[2], h[3] = {1, 0, 0};
        p[0] = at_l[k];
        p[1] = 1 - at_l[k];
        if (up[k]) {
            h[0] = 0;
            h[1] = h[2] = 0.5;
        }
        expect_ok(scm_scene_set_factor_weights(sc, height, h, 3, NULL));
        expect_ok(scm_scene_set_factor_weights(sc, pos, p, 2, NULL));
    }
    expect_ok(scm_instance_get_actual(scm_scene_model_instance(sc, 0), theta, &before, NULL));
    expect_ok(scm_file_write(a, memory_sink_write, &saved, NULL));
    assert_non_null(strstr(saved.data, "\"actual\""));
    expect_ok(scm_file_load_buffer(NULL, saved.data, saved.len, "saved", &b, NULL));
    expect_ok(scm_instance_get_actual(scm_scene_model_instance(scm_file_scene(b), 0), theta,
                                      &after, NULL));
    assert_true(after == before);
    {   /* differs from what the state alone gives */
        double fresh;
        scm_instance *inst = NULL;
        scm_instance_def def = scm_instance_default_def();
        def.state = scm_instance_state(scm_scene_model_instance(sc, 0));
        expect_ok(scm_instance_create(&def, scm_instance_model(scm_scene_model_instance(sc, 0)),
                                      &inst, NULL));
        expect_ok(scm_instance_get_actual(inst, theta, &fresh, NULL));
        assert_true(fabs(fresh - before) > 1e-3);
        scm_instance_destroy(inst);
    }
    free(saved.data);
    scm_file_destroy(a);
    scm_file_destroy(b);
}

static char *read_example(const char *name, size_t *len)
{
    char path[1024];
    FILE *in;
    char *text = malloc(1 << 20);
    snprintf(path, sizeof path, "%s/%s", examples, name);
    in = fopen(path, "rb");
    assert_non_null(in);
    *len = fread(text, 1, (1 << 20) - 1, in);
    text[*len] = '\0';
    fclose(in);
    return text;
}

/* Two hysteresis entries for one parameter and zone: the later would win
 * silently, so the file is refused, naming both. */
static void duplicate_zone_data_is_refused(void **unused)
{
    size_t len;
    char *text = read_example("wheel.json", &len), *second;
    scm_file *f = NULL;
    scm_error err;
    (void)unused;
    second = strstr(text, "\"zone\": [\n            0,\n            1");
    assert_non_null(second);
    second[strlen("\"zone\": [\n            0,\n            ")] = '0'; /* zone [0, 0] again */
    expect_error(&err, scm_file_load_buffer(NULL, text, len, "twice", &f, &err),
                 SCM_ERR_INVALID_ARGUMENT, "models[0].hysteresis[1]", "models[0].hysteresis[0]",
                 "'theta'");
    assert_null(f);
    free(text);
}

/* A NUL byte after a number inside an array (jansson takes it) and a
 * problem further on: the error-locating scan stood still at the NUL and
 * the load never returned. */
static void nul_byte_does_not_hang(void **unused)
{
    static const char doc[] =
        "{\"format\": \"scm-scene\", \"version\": 1, \"factors\": [{\"name\": \"S\", "
        "\"symbols\": [\"a\", \"b\"], \"simplices\": [[\"a\", \"b\"]]}], \"models\": "
        "[{\"name\": \"m\", \"factors\": [\"S\"], \"parameters\": [\"x\"], "
        "\"vertices\": [[1\0], [2, 5]]}]}";
    scm_file *f = NULL;
    scm_error err;
    scm_status st;
    (void)unused;
    st = scm_file_load_buffer(NULL, doc, sizeof doc - 1, "nul", &f, &err);
    assert_int_not_equal(st, SCM_OK);
    assert_null(f);
    assert_non_null(strstr(err.message, "models[0].vertices[1]"));
}

/* Models whose graphics draw nothing render to an empty list (the append
 * of an empty list copied from a NULL buffer: undefined behaviour, caught
 * by the sanitizer build). */
static void empty_graphics_render(void **unused)
{
    static const char doc[] =
        "{\"format\": \"scm-scene\", \"version\": 1, \"factors\": [{\"name\": \"S\", "
        "\"symbols\": [\"a\", \"b\"], \"simplices\": [[\"a\", \"b\"]]}], \"models\": ["
        "{\"name\": \"m\", \"factors\": [\"S\"], \"parameters\": [\"x\"], "
        "\"vertices\": [[0], [1]], \"graphic\": {\"items\": []}}, "
        "{\"name\": \"n\", \"factors\": [\"S\"], \"parameters\": [\"x\"], "
        "\"vertices\": [[0], [1]], \"graphic\": {\"items\": []}}]}";
    scm_file *f = NULL;
    scm_display_list *dl = NULL;
    (void)unused;
    expect_ok(scm_file_load_buffer(NULL, doc, sizeof doc - 1, "empty", &f, NULL));
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_scene_render(scm_file_scene(f), dl, NULL));
    assert_int_equal(scm_display_list_count(dl), 0);
    scm_display_list_destroy(dl);
    scm_file_destroy(f);
}

/* Every allocation of a load and a save, jansson's included (libscm's
 * private jansson allocates through the file's allocator), fails in turn:
 * each failure is SCM_ERR_NO_MEMORY, nothing leaks, and the same allocator
 * sees every block come back. */
static void allocation_failures_reach_jansson(void **unused)
{
    size_t len;
    char *text = read_example("walker.json", &len); /* clips and hysteresis, small */
    long n, total = -1;
    (void)unused;
    for (n = 0;; n++) {
        test_allocator ta;
        scm_file_def def = scm_file_default_def();
        scm_file *f = NULL;
        scm_error err;
        scm_status st;
        test_allocator_init(&ta, n);
        def.allocator = &ta.hooks;
        st = scm_file_load_buffer(&def, text, len, "walker", &f, &err);
        if (st == SCM_OK) {
            memory_sink out = {NULL, 0, 0};
            st = scm_file_write(f, memory_sink_write, &out, &err);
            free(out.data);
            scm_file_destroy(f);
            if (st == SCM_OK) {
                total = n;
                assert_int_equal(ta.allocs, ta.frees);
                break;
            }
        }
        if (st != SCM_ERR_NO_MEMORY)
            fail_msg("allocation %ld: %s, %s", n, scm_status_name(st), err.message);
        if (f == NULL)
            assert_int_equal(ta.allocs, ta.frees);
    }
    /* jansson's blocks are among them: far more than libscm's own. */
    assert_true(total > 500);
    free(text);
}

/* Behaviours have names in files: found by name, refused when doubled. */
static void behaviours_by_name(void **unused)
{
    scm_file *f = load("trapeze.json"), *g = NULL;
    scm_error err;
    size_t b = 99, len;
    char *text, *at;
    (void)unused;
    expect_ok(scm_file_behavior_index(f, "swing", &b, NULL));
    assert_int_equal(b, 0);
    assert_string_equal(scm_file_behavior_name(f, 0), "swing");
    assert_null(scm_file_behavior_name(f, 1));
    expect_error(&err, scm_file_behavior_index(f, "sway", &b, &err), SCM_ERR_UNKNOWN_NAME,
                 "'sway'");
    scm_file_destroy(f);
    text = read_example("trapeze.json", &len); /* the behaviour twice, same name */
    at = strstr(text, "\"behaviors\": [");
    assert_non_null(at);
    {
        char *open = strchr(at, '{'), *close = strchr(open, '}');
        size_t n = (size_t)(close - open + 1), rest = strlen(close + 1);
        char *doubled = malloc(len + n + 8);
        memcpy(doubled, text, (size_t)(close + 1 - text));
        memcpy(doubled + (close + 1 - text), ", ", 2);
        memcpy(doubled + (close + 1 - text) + 2, open, n);
        memcpy(doubled + (close + 1 - text) + 2 + n, close + 1, rest + 1);
        expect_error(&err, scm_file_load_buffer(NULL, doubled, strlen(doubled), "t", &g, &err),
                     SCM_ERR_INVALID_ARGUMENT, "behaviors[1].name", "two behaviours named "
                     "'swing'");
        free(doubled);
    }
    free(text);
}

/* A small valid document, and ways to break it. */
static const char base[] =
    "{\n"
    "  \"format\": \"scm-scene\",\n"
    "  \"version\": 1,\n"
    "  \"factors\": [\n"
    "    {\"name\": \"S\", \"symbols\": [\"a\", \"b\", \"c\"],\n"
    "     \"simplices\": [[\"a\", \"b\"], [\"b\", \"c\"]]}\n"
    "  ],\n"
    "  \"models\": [\n"
    "    {\"name\": \"m\", \"factors\": [\"S\"], \"parameters\": [\"x\", \"y\"],\n"
    "     \"vertices\": [[0, 0], [1, 0], [2, 1]]}\n"
    "  ]\n"
    "}\n";

typedef struct breakage {
    const char *find, *replace;
    scm_status status;
    const char *fragments[3];
} breakage;

static void refused_with_path_and_position(void **unused)
{
    static const breakage cases[] = {
        {"[2, 1]", "[2]", SCM_ERR_SIZE, {"models[0].vertices[2]", "expected 2 numbers, got 1", ":10:"}},
        {"\"version\": 1", "\"version\": 1, \"colour\": 3", SCM_ERR_INVALID_ARGUMENT,
         {"test:3:", "colour: unknown field", NULL}},
        {"\"factors\": [\"S\"]", "\"factors\": [\"T\"]", SCM_ERR_UNKNOWN_NAME,
         {"models[0].factors[0]", "no factor named 'T'", ":9:"}},
        {"[\"b\", \"c\"]]", "[\"b\", \"c\"], [\"c\", \"b\"]]", SCM_ERR_INVALID_COMPLEX,
         {"factors[0]", "repeats simplex 1", NULL}},
        {"[1, 0]", "[1, 0, ]", SCM_ERR_INVALID_ARGUMENT, {"test:10:", NULL, NULL}},
        {"[1, 0]", "[1e999, 0]", SCM_ERR_INVALID_ARGUMENT,
         {"test:10:", "models[0].vertices[1][0]", "overflow"}},
        {"\"vertices\"", "\"actual\": {\"x\": 1}, \"vertices\"", SCM_ERR_INVALID_ARGUMENT,
         {"models[0].actual.x", "conservative", NULL}},
        {"\"vertices\"", "\"actual\": {\"z\": 1}, \"vertices\"", SCM_ERR_UNKNOWN_NAME,
         {"models[0].actual.z", "no parameter 'z'", NULL}},
        {"\"version\": 1", "\"version\": 2", SCM_ERR_UNSUPPORTED, {"version", "version 2", ":3:"}},
        {"\"scm-scene\"", "\"svg\"", SCM_ERR_INVALID_ARGUMENT, {"format", "expected \"scm-scene\"", NULL}},
        {"\"name\": \"m\"", "\"name\": \"m x\"", SCM_ERR_INVALID_ARGUMENT, {"models[0]", "forbidden", NULL}},
        {"{\"name\": \"S\",", "{\"name\": \"S\", \"name\": \"S2\",", SCM_ERR_INVALID_ARGUMENT,
         {"duplicate", NULL, NULL}},
        {"\"vertices\"", "\"vertexes\"", SCM_ERR_INVALID_ARGUMENT, {"models[0]", "unknown field 'vertexes'", NULL}},
        {"\"parameters\": [\"x\", \"y\"]", "\"parameters\": [\"x\", {\"name\": \"y\", \"mode\": \"sticky\"}]",
         SCM_ERR_INVALID_ARGUMENT, {"models[0].parameters[1].mode", "unknown value 'sticky'", NULL}},
        /* Names of the scene: a behaviour's factor, model and tug point. */
        {"[2, 1]]}\n  ]", "[2, 1]]}\n  ],\n  \"behaviors\": [{\"kind\": \"oscillator\", \"factor\": \"Q\"}]",
         SCM_ERR_UNKNOWN_NAME, {"behaviors[0].factor", "no factor named 'Q'", ":12:"}},
        {"[2, 1]]}\n  ]", "[2, 1]]}\n  ],\n  \"behaviors\": [{\"kind\": \"squash_stretch\", \"model\": \"n\", \"factor\": \"S\"}]",
         SCM_ERR_UNKNOWN_NAME, {"behaviors[0].model", "no model named 'n'", ":12:"}},
        {"[2, 1]]}\n  ]", "[2, 1]]}\n  ],\n  \"behaviors\": [{\"kind\": \"mass_spring\", \"tug_point\": \"tip\"}]",
         SCM_ERR_UNKNOWN_NAME, {"behaviors[0].tug_point", "no tug point named 'tip'", ":12:"}},
    };
    size_t i;
    (void)unused;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char doc[2048];
        const char *at = strstr(base, cases[i].find);
        scm_file *f = NULL;
        scm_error err;
        size_t k;
        scm_status st;
        assert_non_null(at);
        snprintf(doc, sizeof doc, "%.*s%s%s", (int)(at - base), base, cases[i].replace,
                 at + strlen(cases[i].find));
        st = scm_file_load_buffer(NULL, doc, strlen(doc), "test", &f, &err);
        if (st != cases[i].status)
            fail_msg("case %zu: expected %s, got %s: %s", i, scm_status_name(cases[i].status),
                     scm_status_name(st), err.message);
        for (k = 0; k < 3 && cases[i].fragments[k]; k++)
            if (strstr(err.message, cases[i].fragments[k]) == NULL)
                fail_msg("case %zu: \"%s\" lacks \"%s\"", i, err.message,
                         cases[i].fragments[k]);
        assert_null(f);
    }
}

static void limits(void **unused)
{
    scm_file_def def = scm_file_default_def();
    scm_file *f = NULL;
    scm_error err;
    char deep[512];
    size_t i;
    (void)unused;
    def.max_bytes = 100;
    expect_error(&err, scm_file_load_buffer(&def, base, strlen(base), "t", &f, &err),
                 SCM_ERR_LIMIT, "more than the limit 100");
    def = scm_file_default_def();
    def.max_items = 2;
    expect_error(&err, scm_file_load_buffer(&def, base, strlen(base), "t", &f, &err),
                 SCM_ERR_LIMIT, "more than 2 entries", "t:4:");
    {
        /* Many tiny values: refused before a tree 50 times the text's size
         * is built (the bound is 32 times it, plus 1 MiB). */
        size_t n = 400000, k;
        char *text = malloc(3 * n + 3);
        text[0] = '[';
        for (k = 0; k < n; k++)
            memcpy(text + 1 + 3 * k, "[],", 3);
        memcpy(text + 3 * n, "[]]", 3);
        expect_error(&err, scm_file_load_buffer(NULL, text, 3 * n + 3, "tiny", &f, &err),
                     SCM_ERR_LIMIT, "too many small values", "tiny:1:");
        free(text);
    }
    for (i = 0; i < 100; i++)
        deep[i] = '[';
    for (i = 0; i < 100; i++)
        deep[100 + i] = ']';
    deep[200] = '\0';
    expect_error(&err, scm_file_load_buffer(NULL, deep, 200, "deep", &f, &err), SCM_ERR_LIMIT,
                 "deeper than the limit 32");
    /* The system's reason, by its symbol, the same in every locale. */
    expect_error(&err, scm_file_load(NULL, "/nonexistent/scene.json", &f, &err), SCM_ERR_IO,
                 "scm_file_load: cannot open '/nonexistent/scene.json': ENOENT: no such file");
    expect_ok(scm_file_load_buffer(NULL, base, strlen(base), "t", &f, NULL));
    expect_error(&err, scm_file_save(f, "/nonexistent/dir/x.json", &err), SCM_ERR_IO,
                 "cannot open", "ENOENT: no such file");
    expect_error(&err, scm_file_clip_index(f, "none", &i, &err), SCM_ERR_UNKNOWN_NAME, "'none'");
    scm_file_destroy(f);
}

/* Files are read in chunks (not by asking their size, which ftell's long
 * cannot give past 2 GiB on Windows and 32-bit targets): a file several
 * chunks long loads whole, and the byte limit is exact. */
static void files_read_whole_and_limited(void **unused)
{
    const char *path = "test_file_large.json";
    size_t pad = 300000, size = strlen(base) + pad, k;
    scm_file_def def = scm_file_default_def();
    scm_file *f = NULL;
    scm_error err;
    char said[64];
    FILE *out = fopen(path, "wb");
    (void)unused;
    assert_non_null(out);
    fputs(base, out);
    for (k = 0; k < pad; k++)
        fputc(k % 80 == 79 ? '\n' : ' ', out);
    assert_int_equal(fclose(out), 0);
    def.max_bytes = size;
    expect_ok(scm_file_load(&def, path, &f, NULL));
    assert_non_null(scm_file_scene(f));
    scm_file_destroy(f);
    f = NULL;
    def.max_bytes = size - 1;
    snprintf(said, sizeof said, "more than the limit %zu bytes", size - 1);
    expect_error(&err, scm_file_load(&def, path, &f, &err), SCM_ERR_LIMIT, said, path);
    assert_null(f);
    remove(path);
}

/* A host that destroys a file's scene itself, then the file: the scene is
 * the file's, so the first destroy does nothing (before, the file freed it
 * a second time: a heap use-after-free under ASan). */
static void file_scene_is_the_files(void **unused)
{
    scm_file *f = load("walker.json");
    scm_scene *sc = scm_file_scene(f);
    size_t points = scm_scene_tug_point_count(sc);
    scm_scene *clone = NULL;
    (void)unused;
    assert_true(points > 0);
    scm_scene_destroy(sc); /* refused: the file's */
    assert_ptr_equal(scm_file_scene(f), sc);
    assert_int_equal(scm_scene_tug_point_count(sc), points);
    expect_ok(scm_scene_step(sc, 0.1, NULL));
    /* A clone is the host's own, destroyed as any scene. */
    expect_ok(scm_scene_clone(sc, NULL, &clone, NULL));
    scm_scene_destroy(clone);
    scm_file_destroy(f);
}

static void specs(void **unused)
{
    scm_file *f = load("s1xs2.json");
    scm_scene *sc = scm_file_scene(f);
    scm_error err;
    char spec[256];
    double x[2];
    (void)unused;
    expect_ok(scm_scene_set_spec(sc, "S1:q=0.5,r=0.5;S2:w=1", NULL));
    expect_ok(scm_scene_get_spec(sc, spec, sizeof spec, NULL, NULL));
    assert_string_equal(spec, "S1:q=0.5,r=0.5;S2:w=1");
    expect_ok(scm_scene_model_eval(sc, 0, x, 2, NULL));
    assert_near(x[0], 0.5 * 2 + 0.5 * 4.5, 1e-12);
    expect_error(&err, scm_scene_set_spec(sc, "S1:o=0.5,r=0.5", &err), SCM_ERR_NOT_IN_COMPLEX,
                 "{o,r}");
    expect_error(&err, scm_scene_set_spec(sc, "S9:o=1", &err), SCM_ERR_UNKNOWN_NAME, "'S9'");
    expect_error(&err, scm_scene_set_spec(sc, "S1:zz=1", &err), SCM_ERR_UNKNOWN_NAME, "'zz'");
    expect_error(&err, scm_scene_set_spec(sc, "S1:o=abc", &err), SCM_ERR_INVALID_ARGUMENT,
                 "bad weight");
    expect_error(&err, scm_scene_set_spec(sc, "S2:w=1;S1:o", &err), SCM_ERR_INVALID_ARGUMENT,
                 "symbol=weight");
    expect_ok(scm_scene_get_spec(sc, spec, sizeof spec, NULL, NULL));
    assert_string_equal(spec, "S1:q=0.5,r=0.5;S2:w=1"); /* all or nothing */
    scm_file_destroy(f);
}

/* Paths' paint in files: fill rules, miter limits, dashes, gradients with
 * bound stops, and their errors located. */
static void paint_in_files(void **unused)
{
    static const char head[] =
        "{\"format\": \"scm-scene\", \"version\": 1, \"factors\": [{\"name\": \"f\", "
        "\"symbols\": [\"a\", \"b\"], \"simplices\": [[\"a\", \"b\"]]}], \"models\": "
        "[{\"name\": \"m\", \"factors\": [\"f\"], \"parameters\": [\"g\"], "
        "\"vertices\": [[0], [1]], \"graphic\": {\"frames\": [{\"name\": \"at\", "
        "\"kind\": \"translate\", \"params\": [5, 0]}], \"items\": [{\"path\": {"
        "\"ops\": \"M L L Z\", \"points\": [[0, 0], [10, 0], [0, 10]], ";
    static const char tail[] = "}}]}}]}";
    static const struct {
        const char *paint, *error;
    } cases[] = {
        {"\"fill\": {\"linear\": [0, 0, 10, 0], \"frame\": \"at\", \"extend\": \"reflect\", "
         "\"stops\": [[0, 1, 0, 0, 1], [1, 0, \"g\", 1, 1]]}, \"fill_rule\": \"evenodd\", "
         "\"stroke\": [0, 0, 0, 1], \"dashes\": [4, 2], \"dash_offset\": 1, "
         "\"miter_limit\": 4", NULL},
        {"\"fill\": {\"radial\": [5, 5, 5, 5, 5, 0], \"stops\": [[0, 1, 1, 1, 1]]}", NULL},
        {"\"fill\": {\"stops\": [[0, 1, 0, 0, 1]]}", "give \"linear\""},
        {"\"fill\": {\"linear\": [0, 0, 1, 0], \"stops\": []}", "fill.stops: 0 stops"},
        {"\"fill\": {\"linear\": [0, 0, 1, 0], \"stops\": [[0, 1, 0, 0]]}",
         "fill.stops[0]: expected 5"},
        {"\"fill_rule\": \"odd\"", "fill_rule"},
        {"\"dashes\": [0, 0]", "the dashes are all 0"},
        {"\"miter_limit\": 0", "miter limit 0 is below 1"},
        {"\"fill\": {\"linear\": [0, 0, 1, 0], \"shine\": 1, \"stops\": [[0, 1, 0, 0, 1]]}",
         "unknown field 'shine'"},
    };
    size_t i;
    (void)unused;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[4096];
        scm_file *f = NULL;
        scm_error err;
        scm_status st;
        snprintf(text, sizeof text, "%s%s%s", head, cases[i].paint, tail);
        st = scm_file_load_buffer(NULL, text, strlen(text), "paint.json", &f, &err);
        if (cases[i].error == NULL) {
            scm_display_list *dl = NULL;
            scm_display_item it = scm_display_item_init();
            if (st != SCM_OK)
                fail_msg("case %zu: %s", i, err.message);
            expect_ok(scm_display_list_create(NULL, &dl, NULL));
            expect_ok(scm_scene_render(scm_file_scene(f), dl, NULL));
            expect_ok(scm_display_list_item(dl, 0, &it, NULL));
            assert_non_null(it.fill_gradient);
            if (i == 0) {
                assert_int_equal(it.fill_rule, SCM_FILL_EVEN_ODD);
                assert_int_equal(it.fill_gradient->extend, SCM_EXTEND_REFLECT);
                assert_near(it.fill_gradient->points[0], 5, 0); /* in frame "at" */
                assert_int_equal(it.n_dashes, 2);
                assert_near(it.miter_limit, 4, 0);
            }
            scm_display_list_destroy(dl);
            scm_file_destroy(f);
        } else if (st == SCM_OK || strstr(err.message, cases[i].error) == NULL ||
                   strstr(err.message, "paint.json:1:") == NULL) {
            fail_msg("case %zu: got \"%s\", wanted \"%s\"", i, st == SCM_OK ? "ok" :
                     err.message, cases[i].error);
        }
    }
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(examples_load),
        cmocka_unit_test(save_then_load_is_identical),
        cmocka_unit_test(saving_keeps_accumulated_values),
        cmocka_unit_test(duplicate_zone_data_is_refused),
        cmocka_unit_test(nul_byte_does_not_hang),
        cmocka_unit_test(empty_graphics_render),
        cmocka_unit_test(allocation_failures_reach_jansson),
        cmocka_unit_test(behaviours_by_name),
        cmocka_unit_test(refused_with_path_and_position),
        cmocka_unit_test(limits),
        cmocka_unit_test(files_read_whole_and_limited),
        cmocka_unit_test(specs),
        cmocka_unit_test(file_scene_is_the_files),
        cmocka_unit_test(paint_in_files),
    };
    examples = argc > 1 ? argv[1] : "examples";
    return cmocka_run_group_tests_name("file", tests, NULL, NULL);
}
