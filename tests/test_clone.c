/* test_clone.c: scm_scene_clone. A clone moves exactly as its source would
 * (bit for bit: the same step, tug and render from the same state), keeps
 * everything that moves -- behaviours' motion, clip players, hysteresis,
 * attachments, draw orders, pending tugs -- and is independent of it: a
 * tug of one leaves the other, and either may outlive the other. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "support.h"

static const char *examples;

static scm_file *load_example(const char *name) { return load_example_file(examples, name); }

static scm_scene *clone_of(const scm_scene *src)
{
    scm_scene *copy = NULL;
    scm_error err;
    if (scm_scene_clone(src, NULL, &copy, &err) != SCM_OK)
        fail_msg("%s", err.message);
    return copy;
}

/* Everything that moves, as bytes: the state spec, the time, every model's
 * configuration, placement and world transform, every mass, the rendered
 * display list's items and bounds. Two scenes in the same condition give
 * the same bytes. */
typedef struct print {
    unsigned char *data;
    size_t len, cap;
} print;

static void add(print *p, const void *bytes, size_t n)
{
    if (p->len + n > p->cap) {
        p->cap = (p->len + n) * 2;
        p->data = realloc(p->data, p->cap);
        assert_non_null(p->data);
    }
    memcpy(p->data + p->len, bytes, n);
    p->len += n;
}

static print fingerprint(scm_scene *sc)
{
    print p = {NULL, 0, 0};
    char spec[4096];
    double t = scm_scene_time(sc), box[4], xy[2], v[2], tr[6];
    scm_display_list *dl = NULL;
    size_t m, b, i;
    expect_ok(scm_scene_get_spec(sc, spec, sizeof spec, NULL, NULL));
    add(&p, spec, strlen(spec));
    add(&p, &t, sizeof t);
    for (m = 0; m < scm_scene_model_count(sc); m++) {
        size_t n = scm_model_param_count(scm_instance_model(scm_scene_model_instance(sc, m)));
        double *config = calloc(n + 1, sizeof(double));
        expect_ok(scm_scene_model_eval(sc, m, config, n, NULL));
        add(&p, config, n * sizeof(double));
        free(config);
        expect_ok(scm_scene_get_placement(sc, m, box, NULL));
        add(&p, box, 3 * sizeof(double));
        expect_ok(scm_scene_model_transform(sc, m, tr, NULL));
        add(&p, tr, sizeof tr);
    }
    for (b = 0; b < scm_scene_behavior_count(sc); b++)
        if (scm_scene_get_mass(sc, b, xy, v, NULL) == SCM_OK) {
            add(&p, xy, sizeof xy);
            add(&p, v, sizeof v);
        }
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_scene_render(sc, dl, NULL));
    for (i = 0; i < scm_display_list_count(dl); i++) {
        scm_display_item item = scm_display_item_init();
        expect_ok(scm_display_list_item(dl, i, &item, NULL));
        add(&p, &item.model, sizeof item.model);
        add(&p, &item.n_points, sizeof item.n_points);
        if (item.n_points > 0)
            add(&p, item.points, 2 * item.n_points * sizeof(double));
        add(&p, item.fill_rgba, sizeof item.fill_rgba);
        add(&p, &item.opacity, sizeof item.opacity);
    }
    if (scm_display_list_count(dl) > 0) {
        expect_ok(scm_display_list_bounds(dl, box, NULL));
        add(&p, box, sizeof box);
    }
    scm_display_list_destroy(dl);
    return p;
}

static void assert_same(scm_scene *a, scm_scene *b)
{
    print pa = fingerprint(a), pb = fingerprint(b);
    assert_int_equal(pa.len, pb.len);
    assert_memory_equal(pa.data, pb.data, pa.len);
    free(pa.data);
    free(pb.data);
}

static void assert_differ(scm_scene *a, scm_scene *b)
{
    print pa = fingerprint(a), pb = fingerprint(b);
    assert_true(pa.len != pb.len || memcmp(pa.data, pb.data, pa.len) != 0);
    free(pa.data);
    free(pb.data);
}

/* A host's hand: requests a tug of point p along a circle at step k. */
static void hand(scm_scene *sc, size_t p, size_t k)
{
    double xy[2], goal[2];
    expect_ok(scm_scene_tug_point_position(sc, p, xy, NULL));
    goal[0] = xy[0] + 3 * cos(0.2 * (double)k);
    goal[1] = xy[1] + 3 * sin(0.2 * (double)k);
    expect_ok(scm_scene_request_tug(sc, p, goal, NULL));
}

/* Steps source and clone side by side, the same hand on point p of each
 * every third step (p SCM_SCENE_NONE: no hand), checking they agree. */
static void run_together(scm_scene *a, scm_scene *b, size_t p, size_t steps)
{
    size_t k;
    for (k = 0; k < steps; k++) {
        if (p != SCM_SCENE_NONE && k % 3 == 0) {
            hand(a, p, k);
            hand(b, p, k);
        }
        expect_ok(scm_scene_step(a, 1.0 / 60, NULL));
        expect_ok(scm_scene_step(b, 1.0 / 60, NULL));
        if (k % 10 == 0)
            assert_same(a, b);
    }
    assert_same(a, b);
}

static size_t point_named(const scm_scene *sc, const char *name)
{
    size_t p = 0;
    expect_ok(scm_scene_tug_point_index(sc, name, &p, NULL));
    return p;
}

/* A clone taken in mid-motion goes on exactly as its source: the
 * trapeze's spring swinging after a drag of the bar, the bouncing ball and
 * block, the beach's oscillator. */
static void clone_moves_like_its_source(void **state)
{
    static const struct {
        const char *file, *point;
    } cases[] = {{"trapeze.json", "bar"}, {"bounce.json", NULL}, {"beach.json", NULL}};
    size_t c, k;
    (void)state;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        scm_file *f = load_example(cases[c].file);
        scm_scene *src = scm_file_scene(f), *copy;
        size_t p = cases[c].point ? point_named(src, cases[c].point) : SCM_SCENE_NONE;
        for (k = 0; k < 25; k++) { /* set it moving */
            if (p != SCM_SCENE_NONE)
                hand(src, p, k);
            expect_ok(scm_scene_step(src, 1.0 / 60, NULL));
        }
        if (p != SCM_SCENE_NONE)
            hand(src, p, 99); /* a pending request is copied too */
        copy = clone_of(src);
        assert_same(src, copy);
        run_together(src, copy, p, 120);
        scm_scene_destroy(copy);
        scm_file_destroy(f);
    }
}

/* The walker's clip, playing in the source, plays on in the clone from
 * where it was; pausing it in one leaves the other playing. */
static void clone_keeps_clip_players(void **state)
{
    scm_file *f = load_example("walker.json");
    scm_scene *src = scm_file_scene(f), *copy;
    size_t k;
    (void)state;
    assert_true(scm_file_clip_count(f) >= 1); /* playing from the file's "play" */
    for (k = 0; k < 10; k++)
        expect_ok(scm_scene_step(src, 1.0 / 30, NULL));
    copy = clone_of(src);
    run_together(src, copy, SCM_SCENE_NONE, 40);
    expect_ok(scm_scene_pause_clip(copy, 0, 1, NULL));
    for (k = 0; k < 10; k++) {
        expect_ok(scm_scene_step(src, 1.0 / 30, NULL));
        expect_ok(scm_scene_step(copy, 1.0 / 30, NULL));
    }
    assert_differ(src, copy);
    scm_scene_destroy(copy);
    scm_file_destroy(f);
}

/* The wheel's hysteretic angle: after a loop around its ring the source's
 * actual values differ from the relative ones; the clone has the source's
 * (so the same picture) and accumulates the same from there. */
static void clone_keeps_hysteresis(void **state)
{
    scm_file *f = load_example("wheel.json");
    scm_scene *src = scm_file_scene(f), *copy;
    size_t p = 0, k, n, i;
    double xy[2], goal[2];
    (void)state;
    for (k = 0; k < 40; k++) { /* drag the point around */
        expect_ok(scm_scene_tug_point_position(src, p, xy, NULL));
        goal[0] = xy[0] + 20 * cos(0.3 * (double)k);
        goal[1] = xy[1] + 20 * sin(0.3 * (double)k);
        expect_ok(scm_scene_tug(src, p, goal, NULL, 0, NULL, NULL, NULL));
    }
    copy = clone_of(src);
    n = scm_model_param_count(scm_instance_model(scm_scene_model_instance(src, 0)));
    for (i = 0; i < n; i++) {
        double a = 0, b = 0;
        expect_ok(scm_instance_get_actual(scm_scene_model_instance(src, 0), i, &a, NULL));
        expect_ok(scm_instance_get_actual(scm_scene_model_instance(copy, 0), i, &b, NULL));
        assert_memory_equal(&a, &b, sizeof a);
    }
    assert_same(src, copy);
    for (k = 0; k < 20; k++) {
        expect_ok(scm_scene_tug_point_position(src, p, xy, NULL));
        goal[0] = xy[0] - 15 * sin(0.4 * (double)k);
        goal[1] = xy[1] + 15 * cos(0.4 * (double)k);
        expect_ok(scm_scene_tug(src, p, goal, NULL, 0, NULL, NULL, NULL));
        expect_ok(scm_scene_tug(copy, p, goal, NULL, 0, NULL, NULL, NULL));
    }
    assert_same(src, copy);
    scm_scene_destroy(copy);
    scm_file_destroy(f);
}

/* The cartoon: attachments, the zone draw order (his arm behind when he
 * turns) and tugs through a chain of models, the same in the clone. */
static void clone_keeps_attachments(void **state)
{
    scm_file *f = load_example("cartoon.json");
    scm_scene *src = scm_file_scene(f), *copy;
    size_t m, parent_a, parent_b, order_a[64], order_b[64], n, k, p;
    double goal[2], xy[2];
    (void)state;
    expect_ok(scm_scene_set_spec(src, "turn:three_quarter=0.3,side=0.7", NULL));
    copy = clone_of(src);
    n = scm_scene_model_count(src);
    assert_true(n <= 64);
    for (m = 0; m < n; m++) {
        scm_attach_def da = scm_attach_default_def(), db = scm_attach_default_def();
        expect_ok(scm_scene_model_parent(src, m, &parent_a, &da, NULL));
        expect_ok(scm_scene_model_parent(copy, m, &parent_b, &db, NULL));
        assert_int_equal(parent_a, parent_b);
        assert_int_equal(da.frame, db.frame);
        assert_int_equal(da.tug_point, db.tug_point);
        assert_int_equal(da.parent_follows, db.parent_follows);
    }
    expect_ok(scm_scene_draw_order(src, order_a, n, NULL));
    expect_ok(scm_scene_draw_order(copy, order_b, n, NULL));
    assert_memory_equal(order_a, order_b, n * sizeof(size_t));
    assert_same(src, copy);
    for (p = 0; p < scm_scene_tug_point_count(src); p++)
        for (k = 0; k < 3; k++) { /* every point, through its chain */
            expect_ok(scm_scene_tug_point_position(src, p, xy, NULL));
            goal[0] = xy[0] + 4;
            goal[1] = xy[1] - 3;
            expect_ok(scm_scene_tug(src, p, goal, NULL, 0, NULL, NULL, NULL));
            expect_ok(scm_scene_tug(copy, p, goal, NULL, 0, NULL, NULL, NULL));
        }
    assert_same(src, copy);
    scm_scene_destroy(copy);
    scm_file_destroy(f);
}

/* A tug of the clone leaves the source as it was, and the clone outlives
 * its source and the file that made it. */
static void clone_is_independent(void **state)
{
    scm_file *f = load_example("trapeze.json");
    scm_scene *src = scm_file_scene(f), *copy = clone_of(src), *witness = clone_of(src);
    size_t p = point_named(src, "bar"), k;
    double xy[2], goal[2];
    (void)state;
    expect_ok(scm_scene_tug_point_position(copy, p, xy, NULL));
    goal[0] = xy[0] + 40;
    goal[1] = xy[1];
    expect_ok(scm_scene_tug(copy, p, goal, NULL, 0, NULL, NULL, NULL));
    assert_same(src, witness);
    assert_differ(src, copy);
    scm_file_destroy(f); /* the source and its file go first */
    for (k = 0; k < 30; k++)
        expect_ok(scm_scene_step(copy, 1.0 / 60, NULL));
    assert_differ(witness, copy);
    scm_scene_destroy(witness);
    scm_scene_destroy(copy);
}

/* A recording in progress stays with its scene: the clone's steps key
 * nothing, the source's do. */
static void clone_leaves_the_recording(void **state)
{
    scm_file *f = load_example("trapeze.json");
    scm_scene *src = scm_file_scene(f), *copy;
    scm_clip *clip = NULL;
    size_t k, before;
    (void)state;
    expect_ok(scm_clip_create(NULL, &clip, NULL));
    expect_ok(scm_scene_record(src, clip, NULL));
    expect_ok(scm_scene_step(src, 1.0 / 60, NULL));
    copy = clone_of(src);
    before = scm_clip_key_count(clip, 0);
    for (k = 0; k < 5; k++)
        expect_ok(scm_scene_step(copy, 1.0 / 60, NULL));
    assert_int_equal(scm_clip_key_count(clip, 0), before);
    expect_ok(scm_scene_step(src, 1.0 / 60, NULL));
    assert_int_equal(scm_clip_key_count(clip, 0), before + 1);
    expect_ok(scm_scene_stop_recording(src, NULL));
    scm_clip_destroy(clip);
    scm_scene_destroy(copy);
    scm_file_destroy(f);
}

static void clone_errors(void **state)
{
    scm_file *f = load_example("trapeze.json");
    scm_scene *copy = (scm_scene *)&copy; /* a sentinel: must stay */
    scm_scene_def def = scm_scene_default_def();
    scm_error err;
    (void)state;
    expect_error(&err, scm_scene_clone(NULL, NULL, &copy, &err), SCM_ERR_INVALID_ARGUMENT,
                 "scm_scene_clone", "scene");
    expect_error(&err, scm_scene_clone(scm_file_scene(f), NULL, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "scm_scene_clone", "out");
    def.struct_size = 3;
    expect_error(&err, scm_scene_clone(scm_file_scene(f), &def, &copy, &err),
                 SCM_ERR_INVALID_ARGUMENT, "scm_scene_clone", "struct_size");
    assert_ptr_equal(copy, (scm_scene *)&copy);
    scm_file_destroy(f);
}

/* Every allocation of a clone (share: in a family) failing in turn: each
 * is SCM_ERR_NO_MEMORY, frees what it took and leaves *out; then the clone
 * works. Returns how many allocations a clone made. */
static long sweep_clones(const scm_scene *src, int share)
{
    long at;
    for (at = 0;; at++) {
        test_allocator t;
        scm_scene_def def = scm_scene_default_def();
        scm_scene *copy = NULL;
        scm_error err;
        scm_status st;
        test_allocator_init(&t, at);
        def.allocator = &t.hooks;
        def.share_scratch = share;
        st = scm_scene_clone(src, &def, &copy, &err);
        if (st == SCM_OK) {
            assert_int_equal(t.failures, 0);
            t.fail_at = -1;
            expect_ok(scm_scene_step(copy, 1.0 / 60, NULL));
            scm_scene_destroy(copy);
            assert_int_equal(t.allocs, t.frees);
            return at;
        }
        expect_error(&err, st, SCM_ERR_NO_MEMORY, "scm_scene_clone", "out of memory");
        assert_null(copy);
        assert_int_equal(t.allocs, t.frees);
    }
}

/* The sweep above, then a clone's first tug (building its chain and
 * tugger) failing cleanly at each allocation too; the source unchanged. */
static void clone_allocation_failures(void **state)
{
    scm_file *f = load_example("cartoon.json");
    scm_scene *src = scm_file_scene(f);
    print before = fingerprint(src);
    long at = sweep_clones(src, 0);
    (void)state;
    assert_true(at > 20);
    for (at = 0;; at++) { /* a clone's first tug */
        test_allocator t;
        scm_scene_def def = scm_scene_default_def();
        scm_scene *copy = NULL;
        scm_error err;
        double xy[2], goal[2];
        scm_status st;
        test_allocator_init(&t, -1);
        def.allocator = &t.hooks;
        expect_ok(scm_scene_clone(src, &def, &copy, NULL));
        expect_ok(scm_scene_tug_point_position(copy, 0, xy, NULL));
        goal[0] = xy[0] + 5;
        goal[1] = xy[1];
        t.fail_at = t.allocs + at;
        st = scm_scene_tug(copy, 0, goal, NULL, 0, NULL, NULL, &err);
        scm_scene_destroy(copy);
        assert_int_equal(t.allocs, t.frees);
        if (st == SCM_OK)
            break;
        expect_error(&err, st, SCM_ERR_NO_MEMORY, "out of memory");
    }
    assert_true(at > 0);
    {
        print after = fingerprint(src);
        assert_int_equal(before.len, after.len);
        assert_memory_equal(before.data, after.data, before.len);
        free(after.data);
    }
    free(before.data);
    scm_file_destroy(f);
}

static scm_scene *family_clone(const scm_scene *src, const scm_allocator *a)
{
    scm_scene_def def = scm_scene_default_def();
    scm_scene *copy = NULL;
    scm_error err;
    def.allocator = a;
    def.share_scratch = 1;
    if (scm_scene_clone(src, &def, &copy, &err) != SCM_OK)
        fail_msg("%s", err.message);
    return copy;
}

/* Clones in one family (share_scratch) move exactly as clones with scratch
 * of their own; once one member has tugged, another's steps allocate
 * nothing; the member that began the family may go first; a member that
 * changes its structure leaves the family and still tugs right. */
static void families_share_scratch(void **state)
{
    scm_file *f = load_example("trapeze.json");
    scm_scene *src = scm_file_scene(f), *own[4], *kin[4];
    test_allocator t;
    size_t bar = point_named(src, "bar"), i, k;
    long before;
    (void)state;
    test_allocator_init(&t, -1);
    for (i = 0; i < 4; i++) {
        own[i] = clone_of(src);
        kin[i] = i == 0 ? family_clone(src, &t.hooks) : family_clone(kin[0], &t.hooks);
    }
    for (k = 0; k < 40; k++)
        for (i = 0; i < 4; i++) {
            if (k % 4 == 0) {
                double xy[2];
                expect_ok(scm_scene_tug_point_position(own[i], bar, xy, NULL));
                xy[0] += (double)(i + 1) * 2;
                expect_ok(scm_scene_request_tug(own[i], bar, xy, NULL));
                expect_ok(scm_scene_request_tug(kin[i], bar, xy, NULL));
            }
            expect_ok(scm_scene_step(own[i], 1.0 / 60, NULL));
            if (i > 0 && k == 0)
                before = t.allocs;
            expect_ok(scm_scene_step(kin[i], 1.0 / 60, NULL));
            if (i > 0 && k == 0) /* the family's chains and tuggers exist */
                assert_int_equal(t.allocs, before);
        }
    for (i = 0; i < 4; i++)
        assert_same(own[i], kin[i]);
    scm_scene_destroy(kin[0]); /* the family's first member goes first */
    expect_ok(scm_scene_attach(kin[1], 1, 0, NULL, NULL)); /* kin[1] leaves */
    for (k = 0; k < 20; k++)
        for (i = 1; i < 4; i++) {
            expect_ok(scm_scene_step(kin[i], 1.0 / 60, NULL));
            if (i != 1)
                expect_ok(scm_scene_step(own[i], 1.0 / 60, NULL));
        }
    for (i = 2; i < 4; i++)
        assert_same(own[i], kin[i]);
    for (i = 0; i < 4; i++) {
        scm_scene_destroy(own[i]);
        if (i > 0)
            scm_scene_destroy(kin[i]);
    }
    assert_int_equal(t.allocs, t.frees);
    scm_file_destroy(f);
}

/* Joining a family fails cleanly when memory runs out, as any clone. */
static void family_allocation_failures(void **state)
{
    scm_file *f = load_example("trapeze.json");
    (void)state;
    assert_true(sweep_clones(scm_file_scene(f), 1) > 20);
    scm_file_destroy(f);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(clone_moves_like_its_source),
        cmocka_unit_test(clone_keeps_clip_players),
        cmocka_unit_test(clone_keeps_hysteresis),
        cmocka_unit_test(clone_keeps_attachments),
        cmocka_unit_test(clone_is_independent),
        cmocka_unit_test(clone_leaves_the_recording),
        cmocka_unit_test(clone_errors),
        cmocka_unit_test(clone_allocation_failures),
        cmocka_unit_test(families_share_scratch),
        cmocka_unit_test(family_allocation_failures),
    };
    examples = argc > 1 ? argv[1] : "examples";
    return cmocka_run_group_tests(tests, NULL, NULL);
}
