/* test_attach.c: the hierarchy across models (paper section 3): world
 * transforms through attachments, tugging through them (with the parent
 * following or not, author and per-call locks), analytic Jacobians against
 * finite differences, cycles and limits refused without changing anything,
 * scene draw orders, display-item identity, behaviour anchors on points,
 * and the cartoon character of section 4 as built in examples/.
 * Usage: test_attach EXAMPLES_DIR */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm_file.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char *examples;

/* An upper arm on the scene (placed at 10, 20) turning 0 .. pi/2 about its
 * shoulder, a forearm riding on its "elbow" frame turning 0 .. 1 about the
 * elbow, a knob nested in the upper arm's graphic, and a ball riding on
 * the forearm's tip point. ATTACH is the forearm's attachment object. */
#ifndef LOWER_PARAMS
#define LOWER_PARAMS "\"parameters\": [\"angle\"],"
#endif
#define RIG_BEFORE                                                                            \
    "{\"format\": \"scm-scene\", \"version\": 1,"                                             \
    " \"factors\": [{\"name\": \"sh\", \"symbols\": [\"a\", \"b\"], \"simplices\": [[\"a\", " \
    "\"b\"]]},"                                                                               \
    "  {\"name\": \"el\", \"symbols\": [\"c\", \"d\"], \"simplices\": [[\"c\", \"d\"]]}],"    \
    " \"graphics\": [{\"name\": \"knob\", \"parameters\": [],"                                \
    "   \"items\": [{\"path\": {\"ops\": \"M L L Z\", \"points\": [[0, 0], [3, 0], [0, 3]], " \
    "\"fill\": [0, 0, 0, 1]}}]}],"                                                            \
    " \"models\": ["                                                                          \
    "  {\"name\": \"upper\", \"factors\": [\"sh\"], \"parameters\": [\"angle\"],"             \
    "   \"vertices\": [[0], [1.5707963267948966]], \"placement\": [10, 20, 0],"               \
    "   \"graphic\": {\"frames\": [{\"name\": \"arm\", \"kind\": \"rotate\", \"params\": "    \
    "[\"angle\", 0, 0]},"                                                                     \
    "     {\"name\": \"elbow\", \"parent\": \"arm\", \"kind\": \"translate\", \"params\": "   \
    "[100, 0]}],"                                                                             \
    "    \"items\": [{\"path\": {\"ops\": \"M L\", \"frame\": \"arm\", \"points\": [[0, 0], " \
    "[100, 0]], \"stroke\": [0, 0, 0, 1]}},"                                                  \
    "     {\"instance\": {\"graphic\": \"knob\", \"frame\": \"elbow\", \"bind\": []}}],"      \
    "    \"tug_points\": [{\"name\": \"elbow\", \"frame\": \"elbow\"}]}},"                    \
    "  {\"name\": \"lower\", \"factors\": [\"el\"], \"vertices\": [[0], [1]], "              \
    LOWER_PARAMS                                                                              \
    "   \"graphic\": {\"frames\": [{\"name\": \"fore\", \"kind\": \"rotate\", \"params\": "   \
    "[\"angle\", 0, 0]},"                                                                     \
    "     {\"name\": \"tip\", \"parent\": \"fore\", \"kind\": \"translate\", \"params\": "    \
    "[50, 0]}],"                                                                              \
    "    \"items\": [{\"path\": {\"ops\": \"M L\", \"frame\": \"fore\", \"points\": [[0, 0], "\
    "[50, 0]], \"stroke\": [0, 0, 0, 1]}}],"                                                  \
    "    \"tug_points\": [{\"name\": \"tip\", \"frame\": \"tip\"}]},"                         \
    "   \"attach\": "
#define RIG_AFTER                                                                             \
    "},"                                                                                      \
    "  {\"name\": \"ball\", \"factors\": [\"el\"], \"parameters\": [\"s\"], \"vertices\": [[0], [0]],"\
    "   \"graphic\": {\"items\": [{\"path\": {\"ops\": \"M L\", \"points\": [[0, 0], [1, 1]],"\
    " \"stroke\": [0, 0, 0, 1]}}]},"                                                          \
    "   \"attach\": {\"parent\": \"lower\", \"point\": \"tip\"}, \"placement\": [2, 3, 0]}],"  \
    " \"tug_points\": [{\"name\": \"tip\", \"model\": \"lower\", \"point\": \"tip\"},"         \
    "  {\"name\": \"elbow\", \"model\": \"upper\", \"point\": \"elbow\"}]}"

static void edit(char *text, const char *from, const char *to);

static scm_file *load_text(const char *text)
{
    scm_file *f = NULL;
    scm_error err;
    if (scm_file_load_buffer(NULL, text, strlen(text), "rig.json", &f, &err) != SCM_OK)
        fail_msg("%s", err.message);
    return f;
}

static scm_file *rig(const char *attach)
{
    char text[8192];
    snprintf(text, sizeof text, "%s%s%s", RIG_BEFORE, attach, RIG_AFTER);
    return load_text(text);
}

static scm_file *load_example(const char *name) { return load_example_file(examples, name); }

static size_t index_of(const scm_scene *sc, const char *kind, const char *name)
{
    size_t i = 0;
    if (strcmp(kind, "model") == 0)
        expect_ok(scm_scene_model_index(sc, name, &i, NULL));
    else if (strcmp(kind, "factor") == 0)
        expect_ok(scm_scene_factor_index(sc, name, &i, NULL));
    else
        expect_ok(scm_scene_tug_point_index(sc, name, &i, NULL));
    return i;
}

static void position(const scm_scene *sc, const char *point, double *xy)
{
    expect_ok(scm_scene_tug_point_position(sc, index_of(sc, "point", point), xy, NULL));
}

static void set_weights(scm_scene *sc, const char *factor, double w0)
{
    double w[2];
    w[0] = w0;
    w[1] = 1 - w0;
    expect_ok(scm_scene_set_factor_weights(sc, index_of(sc, "factor", factor), w, 2, NULL));
}

static double weight(const scm_scene *sc, const char *factor, size_t symbol)
{
    double w[16];
    size_t f = index_of(sc, "factor", factor);
    expect_ok(scm_scene_get_factor(sc, f, NULL, w,
                                   scm_complex_symbol_count(scm_scene_factor_complex(sc, f)),
                                   NULL));
    return w[symbol];
}

/* The forearm's tip in the scene for shoulder and elbow angles s, e. */
static void tip_at(double s, double e, double *xy)
{
    xy[0] = 10 + 100 * cos(s) + 50 * cos(s + e);
    xy[1] = 20 + 100 * sin(s) + 50 * sin(s + e);
}

static void world_transforms_chain(void **unused)
{
    scm_file *f = rig("{\"parent\": \"upper\", \"frame\": \"elbow\"}");
    scm_scene *sc = scm_file_scene(f);
    double t[6], xy[2], want[2], box[4];
    size_t parent;
    scm_attach_def d = scm_attach_default_def();
    (void)unused;
    expect_ok(scm_scene_model_parent(sc, 1, &parent, &d, NULL));
    assert_int_equal(parent, 0);
    assert_int_equal(d.frame, 2);
    assert_int_equal(d.tug_point, SCM_SCENE_NONE);
    assert_int_equal(d.parent_follows, 1);
    expect_ok(scm_scene_model_parent(sc, 0, &parent, NULL, NULL));
    assert_int_equal(parent, SCM_SCENE_NONE);
    set_weights(sc, "sh", 0.5); /* shoulder at pi/4 */
    set_weights(sc, "el", 0.25); /* elbow at 0.75 */
    expect_ok(scm_scene_model_transform(sc, 1, t, NULL));
    assert_near(t[4], 10 + 100 * cos(M_PI / 4), 1e-12);
    assert_near(t[5], 20 + 100 * sin(M_PI / 4), 1e-12);
    assert_near(t[0], cos(M_PI / 4), 1e-12);
    position(sc, "tip", xy);
    tip_at(M_PI / 4, 0.75, want);
    assert_near(xy[0], want[0], 1e-12);
    assert_near(xy[1], want[1], 1e-12);
    /* The ball rides on the tip by translation only, then its placement. */
    expect_ok(scm_scene_model_transform(sc, 2, t, NULL));
    assert_near(t[0], 1, 1e-15);
    assert_near(t[1], 0, 1e-15);
    assert_near(t[4], want[0] + 2, 1e-12);
    assert_near(t[5], want[1] + 3, 1e-12);
    {
        /* Rendered through the same transforms, each item naming its
         * model; the knob's path is nested in the upper arm's item 1. */
        scm_display_list *dl = NULL;
        scm_display_item it = scm_display_item_init();
        size_t i, n, models[3] = {0, 0, 0};
        expect_ok(scm_display_list_create(NULL, &dl, NULL));
        expect_ok(scm_scene_render(sc, dl, NULL));
        n = scm_display_list_count(dl);
        assert_int_equal(n, 4);
        for (i = 0; i < n; i++) {
            expect_ok(scm_display_list_item(dl, i, &it, NULL));
            assert_true(it.model < 3);
            models[it.model]++;
            if (i == 1) { /* the knob */
                assert_int_equal(it.model, 0);
                assert_int_equal(it.n_nesting, 1);
                assert_int_equal(it.nesting[0], 1);
                assert_near(it.points[0], 10 + 100 * cos(M_PI / 4), 1e-12);
            } else {
                assert_int_equal(it.n_nesting, 0);
            }
            if (it.model == 1)
                assert_near(it.points[2], want[0], 1e-12);
        }
        assert_int_equal(models[0], 2);
        assert_int_equal(models[1], 1);
        assert_int_equal(models[2], 1);
        expect_ok(scm_display_list_bounds(dl, box, NULL));
        scm_display_list_destroy(dl);
    }
    scm_file_destroy(f);
}

static void tug_moves_the_parent(void **unused)
{
    scm_file *f = rig("{\"parent\": \"upper\", \"frame\": \"elbow\"}");
    scm_scene *sc = scm_file_scene(f);
    scm_tug_report r = scm_tug_report_init();
    double goal[2], xy[2];
    (void)unused;
    tip_at(0.6, 0.4, goal);
    expect_ok(scm_scene_tug(sc, index_of(sc, "point", "tip"), goal, NULL, 0, NULL, &r, NULL));
    assert_int_equal(r.stop, SCM_TUG_CONVERGED);
    assert_near(weight(sc, "sh", 1), 0.6 / (M_PI / 2), 1e-8);
    assert_near(weight(sc, "el", 1), 0.4, 1e-8);
    position(sc, "tip", xy);
    assert_near(xy[0], goal[0], 1e-9);
    assert_near(xy[1], goal[1], 1e-9);
    /* The ball, sharing the elbow factor, was moved too (factor sync). */
    {
        double t[6];
        expect_ok(scm_scene_model_transform(sc, 2, t, NULL));
        assert_near(t[4], goal[0] + 2, 1e-9);
    }
    scm_file_destroy(f);
}

static void tug_with_the_parent_held(void **unused)
{
    const char *const cases[] = {"{\"parent\": \"upper\", \"frame\": \"elbow\", "
                                 "\"parent_follows\": false}",
                                 "{\"parent\": \"upper\", \"frame\": \"elbow\"}"};
    size_t c;
    (void)unused;
    for (c = 0; c < 3; c++) {
        scm_file *f = rig(cases[c == 0 ? 0 : 1]);
        scm_scene *sc = scm_file_scene(f);
        scm_tug_report r = scm_tug_report_init();
        size_t sh = index_of(sc, "factor", "sh");
        double goal[2], before = weight(sc, "sh", 1);
        tip_at(0.6, 0.4, goal);
        if (c == 2) { /* an author lock, written on a new point */
            const char *locked[] = {"sh"};
            size_t p;
            expect_ok(scm_scene_add_tug_point(sc, "held", 1, 0, locked, 1, &p, NULL));
            expect_ok(scm_scene_tug(sc, p, goal, NULL, 0, NULL, &r, NULL));
        } else if (c == 1) { /* a per-call lock */
            expect_ok(scm_scene_tug(sc, index_of(sc, "point", "tip"), goal, &sh, 1, NULL, &r,
                                    NULL));
        } else { /* the parent does not follow */
            expect_ok(scm_scene_tug(sc, index_of(sc, "point", "tip"), goal, NULL, 0, NULL, &r,
                                    NULL));
        }
        assert_int_not_equal(r.stop, SCM_TUG_CONVERGED);
        assert_true(weight(sc, "sh", 1) == before);
        assert_true(weight(sc, "el", 1) > 0); /* the elbow did what it could */
        scm_file_destroy(f);
    }
}

/* Finite differences of a point along every feasible direction of every
 * factor (weight from a symbol of the owning simplex to another), against
 * scm_scene_tug_point_jacobian. */
static void check_jacobian(scm_scene *sc, size_t p, double tol)
{
    size_t nf = scm_scene_factor_count(sc), total = 0, f, first = 0;
    double *jac, xy[2];
    for (f = 0; f < nf; f++)
        total += scm_complex_symbol_count(scm_scene_factor_complex(sc, f));
    jac = calloc(2 * total, sizeof *jac);
    expect_ok(scm_scene_tug_point_jacobian(sc, p, jac, 2 * total, NULL));
    expect_ok(scm_scene_tug_point_position(sc, p, xy, NULL));
    for (f = 0; f < nf; f++) {
        const scm_complex *c = scm_scene_factor_complex(sc, f);
        size_t n = scm_complex_symbol_count(c), simplex, size, i, j;
        double w[16], probe[16];
        const size_t *syms;
        expect_ok(scm_scene_get_factor(sc, f, &simplex, w, n, NULL));
        syms = scm_complex_simplex_symbols(c, simplex, &size);
        for (i = 0; i < size; i++)
            for (j = 0; j < size; j++) {
                const double h = 1e-6;
                double plus[2], minus[2], fd[2];
                size_t a = syms[i], b = syms[j], k;
                if (i == j || w[a] < 2 * h)
                    continue;
                for (k = 0; k < 2; k++) {
                    memcpy(probe, w, n * sizeof *w);
                    probe[a] -= k ? -h : h;
                    probe[b] += k ? -h : h;
                    expect_ok(scm_scene_set_factor_weights(sc, f, probe, n, NULL));
                    expect_ok(scm_scene_tug_point_position(sc, p, k ? minus : plus, NULL));
                }
                expect_ok(scm_scene_set_factor_weights(sc, f, w, n, NULL));
                fd[0] = (plus[0] - minus[0]) / (2 * h);
                fd[1] = (plus[1] - minus[1]) / (2 * h);
                assert_near(fd[0], jac[first + b] - jac[first + a], tol);
                assert_near(fd[1], jac[total + first + b] - jac[total + first + a], tol);
            }
        first += n;
    }
    free(jac);
}

static void jacobian_through_attachments(void **unused)
{
    scm_file *f = rig("{\"parent\": \"upper\", \"frame\": \"elbow\"}");
    scm_scene *sc = scm_file_scene(f);
    size_t p;
    (void)unused;
    set_weights(sc, "sh", 0.3);
    set_weights(sc, "el", 0.6);
    for (p = 0; p < scm_scene_tug_point_count(sc); p++)
        check_jacobian(sc, p, 1e-6);
    scm_file_destroy(f);
}

static void cycles_and_limits_change_nothing(void **unused)
{
    scm_file *f = rig("{\"parent\": \"upper\", \"frame\": \"elbow\"}");
    scm_scene *sc = scm_file_scene(f);
    scm_attach_def d = scm_attach_default_def();
    scm_error err;
    double before[2], after[2];
    size_t parent, i, prev;
    (void)unused;
    position(sc, "tip", before);
    expect_error(&err, scm_scene_attach(sc, 0, 2, NULL, &err), SCM_ERR_INVALID_ARGUMENT,
                 "attaching 'upper' to 'ball' makes a cycle: ball -> lower -> upper");
    expect_error(&err, scm_scene_attach(sc, 1, 1, NULL, &err), SCM_ERR_INVALID_ARGUMENT,
                 "'lower' cannot ride on itself");
    d.frame = 7;
    expect_error(&err, scm_scene_attach(sc, 1, 0, &d, &err), SCM_ERR_OUT_OF_RANGE,
                 "model 'upper''s graphic has 3 frames, not 8");
    d = scm_attach_default_def();
    d.tug_point = 4;
    expect_error(&err, scm_scene_attach(sc, 1, 0, &d, &err), SCM_ERR_OUT_OF_RANGE,
                 "1 tug points, not 5");
    d.struct_size = 3;
    expect_error(&err, scm_scene_attach(sc, 1, 0, &d, &err), SCM_ERR_INVALID_ARGUMENT,
                 "scm_scene_attach");
    expect_error(&err, scm_scene_attach(sc, 9, 0, NULL, &err), SCM_ERR_OUT_OF_RANGE,
                 "model 9 is out of range");
    expect_error(&err, scm_scene_attach(NULL, 0, 1, NULL, &err), SCM_ERR_INVALID_ARGUMENT,
                 "NULL");
    expect_ok(scm_scene_model_parent(sc, 1, &parent, NULL, NULL));
    assert_int_equal(parent, 0);
    expect_ok(scm_scene_model_parent(sc, 0, &parent, NULL, NULL));
    assert_int_equal(parent, SCM_SCENE_NONE);
    position(sc, "tip", after);
    assert_true(before[0] == after[0] && before[1] == after[1]);
    /* A chain longer than SCM_MAX_ATTACH_DEPTH: ball -> lower -> upper is
     * 3; 13 more fit. */
    prev = 2;
    for (i = 0; i < SCM_MAX_ATTACH_DEPTH; i++) {
        char name[16];
        size_t m;
        const char *el = "el";
        snprintf(name, sizeof name, "m%zu", i);
        expect_ok(scm_scene_add_model(sc, name, scm_instance_model(scm_scene_model_instance(
                                                    sc, 2)),
                                      &el, 1, scm_scene_model_graphic(sc, 2), &m, NULL));
        if (i + 3 < SCM_MAX_ATTACH_DEPTH) {
            expect_ok(scm_scene_attach(sc, m, prev, NULL, NULL));
        } else {
            expect_error(&err, scm_scene_attach(sc, m, prev, NULL, &err), SCM_ERR_LIMIT,
                         "makes a chain of 17 models, more than 16");
            break;
        }
        prev = m;
    }
    /* Detaching: the placement is in scene coordinates again. */
    expect_ok(scm_scene_detach(sc, 1, NULL));
    position(sc, "tip", after);
    assert_near(after[0], 50, 1e-12);
    assert_near(after[1], 0, 1e-12);
    scm_file_destroy(f);
}

static void draw_orders(void **unused)
{
    scm_file *f = rig("{\"parent\": \"upper\", \"frame\": \"elbow\"}");
    scm_scene *sc = scm_file_scene(f);
    const size_t order[] = {2, 0, 1}, zone_order[] = {1, 2, 0}, bad[] = {0, 0, 1};
    size_t got[3], factor = 1, simplex = 0, big = 5;
    scm_display_list *dl = NULL;
    scm_display_item it = scm_display_item_init();
    scm_error err;
    (void)unused;
    expect_ok(scm_scene_draw_order(sc, got, 3, NULL));
    assert_true(got[0] == 0 && got[1] == 1 && got[2] == 2);
    expect_ok(scm_scene_set_draw_order(sc, order, 3, NULL));
    expect_ok(scm_scene_draw_order(sc, got, 3, NULL));
    assert_memory_equal(got, order, sizeof order);
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_scene_render(sc, dl, NULL));
    expect_ok(scm_display_list_item(dl, 0, &it, NULL));
    assert_int_equal(it.model, 2);
    /* The elbow factor's only simplex holds always: its order wins. */
    expect_ok(scm_scene_add_zone_draw_order(sc, &factor, &simplex, 1, zone_order, 3, NULL));
    expect_ok(scm_scene_draw_order(sc, got, 3, NULL));
    assert_memory_equal(got, zone_order, sizeof zone_order);
    expect_ok(scm_scene_render(sc, dl, NULL));
    expect_ok(scm_display_list_item(dl, 0, &it, NULL));
    assert_int_equal(it.model, 1);
    expect_error(&err, scm_scene_set_draw_order(sc, bad, 3, &err), SCM_ERR_INVALID_ARGUMENT,
                 "model 'upper' appears twice");
    expect_error(&err, scm_scene_set_draw_order(sc, order, 2, &err), SCM_ERR_SIZE,
                 "2 models, the scene 3");
    expect_error(&err, scm_scene_add_zone_draw_order(sc, &factor, &big, 1, order, 3, &err),
                 SCM_ERR_OUT_OF_RANGE, "factor 'el' has no simplex 5");
    expect_error(&err, scm_scene_add_zone_draw_order(sc, &big, &simplex, 1, order, 3, &err),
                 SCM_ERR_OUT_OF_RANGE, "factors[0] = 5");
    expect_error(&err, scm_scene_add_zone_draw_order(sc, &factor, &simplex, 0, order, 3, &err),
                 SCM_ERR_SIZE, "0 factors");
    expect_ok(scm_scene_set_draw_order(sc, NULL, 0, NULL)); /* back to addition */
    scm_display_list_destroy(dl);
    scm_file_destroy(f);
}

/* The rig with the forearm's angle non-conservative (it accumulates: a
 * move from weights l to l' adds l^T D l'). */
static scm_file *hysteretic_rig(const char *attach)
{
    static const char *const params =
        "\"parameters\": [{\"name\": \"angle\", \"mode\": \"non-conservative\"}], "
        "\"hysteresis\": [{\"parameter\": \"angle\", \"zone\": [0], \"differences\": [[0, 1],"
        " [-1, 0]]}],";
    char text[8192];
    snprintf(text, sizeof text, "%s%s%s", RIG_BEFORE, attach, RIG_AFTER);
    edit(text, LOWER_PARAMS, params);
    if (strstr(text, "\"attach\": \"none\"") != NULL) /* unattached, placed where the
                                                          elbow is (the shoulder at 0) */
        edit(text, "\"attach\": \"none\"", "\"placement\": [110, 20, 0]");
    return load_text(text);
}

/* The forearm riding on the upper arm (held) or placed where the upper arm
 * would carry it: the same drag, there and part way back, gives the same
 * history, accumulated per step through the chain. */
static void hysteresis_through_a_chain(void **unused)
{
    double angle[2], tip[2][2];
    int k, step;
    (void)unused;
    for (k = 0; k < 2; k++) {
        scm_file *f = hysteretic_rig(k == 0 ? "{\"parent\": \"upper\", \"frame\": \"elbow\", "
                                              "\"parent_follows\": false}"
                                            : "\"none\"");
        scm_scene *sc = scm_file_scene(f);
        for (step = 1; step <= 5; step++) {
            double g[2], u = step <= 3 ? step / 3.0 : 1 - (step - 3) / 4.0;
            g[0] = 110 + 50 * cos(0.5 * u);
            g[1] = 20 + 50 * sin(0.5 * u);
            expect_ok(scm_scene_tug(sc, 0, g, NULL, 0, NULL, NULL, NULL));
        }
        expect_ok(scm_scene_model_eval(sc, 1, &angle[k], 1, NULL));
        position(sc, "tip", tip[k]);
        assert_true(weight(sc, "sh", 1) == 0);
        scm_file_destroy(f);
    }
    assert_true(angle[0] != 0);
    assert_near(angle[0], angle[1], 1e-9);
    assert_near(tip[0][0], tip[1][0], 1e-9);
    assert_near(tip[0][1], tip[1][1], 1e-9);
}

/* A ball carried by another model's frame squashes and stretches with
 * its flight in the scene, though its own placement never moves. */
static void flight_is_read_in_the_scene(void **unused)
{
    static const char text[] =
        "{\"format\": \"scm-scene\", \"version\": 1,"
        " \"factors\": [{\"name\": \"slide\", \"symbols\": [\"l\", \"r\"], \"simplices\": [[\"l\","
        " \"r\"]]}, {\"name\": \"shape\", \"symbols\": [\"squash\", \"neutral\", \"stretch\"],"
        " \"simplices\": [[\"squash\", \"neutral\"], [\"neutral\", \"stretch\"]],"
        " \"state\": {\"neutral\": 1}}],"
        " \"models\": [{\"name\": \"cart\", \"factors\": [\"slide\"], \"parameters\": [\"x\"],"
        "  \"vertices\": [[0], [100]], \"graphic\": {\"frames\": [{\"name\": \"seat\", \"kind\":"
        "  \"translate\", \"params\": [\"x\", 0]}], \"items\": []}},"
        "  {\"name\": \"ball\", \"factors\": [\"shape\"], \"parameters\": [\"s\"],"
        "   \"vertices\": [[0], [0], [0]], \"attach\": {\"parent\": \"cart\", \"frame\": \"seat\"}}],"
        " \"behaviors\": [{\"kind\": \"squash_stretch\", \"model\": \"ball\", \"factor\": \"shape\","
        "  \"full_speed\": 400}]}";
    scm_file *f = load_text(text);
    scm_scene *sc = scm_file_scene(f);
    double w[3], place[3];
    int k;
    (void)unused;
    for (k = 1; k <= 6; k++) { /* 5 units a frame at 60 frames a second: 300 a second */
        set_weights(sc, "slide", 1 - 0.05 * k);
        expect_ok(scm_scene_step(sc, 1.0 / 60, NULL));
    }
    expect_ok(scm_scene_get_factor(sc, 1, NULL, w, 3, NULL));
    assert_near(w[2], 300.0 / 400.0, 1e-9); /* stretched by the speed */
    expect_ok(scm_scene_get_placement(sc, 1, place, NULL));
    assert_true(place[0] == 0 && place[1] == 0);
    assert_near(place[2], -M_PI / 2, 1e-12); /* its y axis along the flight */
    scm_file_destroy(f);
}

/* ---- behaviour anchors on points --------------------------------------- */

#define SWING                                                                                 \
    "{\"format\": \"scm-scene\", \"version\": 1,"                                             \
    " \"factors\": [{\"name\": \"slide\", \"symbols\": [\"l\", \"r\"], \"simplices\": "       \
    "[[\"l\", \"r\"]]},"                                                                      \
    "  {\"name\": \"reach\", \"symbols\": [\"u\", \"v\", \"w\"], \"simplices\": [[\"u\", "    \
    "\"v\", \"w\"]]}],"                                                                       \
    " \"models\": [{\"name\": \"bar\", \"factors\": [\"slide\"], \"parameters\": [\"x\"],"    \
    "   \"vertices\": [[0], [80]], \"placement\": [100, 50, 0],"                              \
    "   \"graphic\": {\"frames\": [{\"name\": \"at\", \"kind\": \"translate\", \"params\": "  \
    "[\"x\", 0]}],"                                                                           \
    "    \"items\": [], \"tug_points\": [{\"name\": \"bar\", \"frame\": \"at\"}]}},"          \
    "  {\"name\": \"guy\", \"factors\": [\"reach\"], \"parameters\": [\"x\", \"y\"],"         \
    "   \"vertices\": [[-60, 0], [60, 0], [0, 90]], \"placement\": [140, 60, 0],"             \
    "   \"graphic\": {\"frames\": [{\"name\": \"at\", \"kind\": \"translate\", \"params\": "  \
    "[\"x\", \"y\"]}],"                                                                       \
    "    \"items\": [], \"tug_points\": [{\"name\": \"feet\", \"frame\": \"at\"}]}}],"        \
    " \"tug_points\": [{\"name\": \"bar\", \"model\": \"bar\", \"point\": \"bar\"},"           \
    "  {\"name\": \"feet\", \"model\": \"guy\", \"point\": \"feet\"}],"                       \
    " \"behaviors\": [{\"kind\": \"mass_spring\", \"tug_point\": \"feet\""

static void anchor_follows_a_point(void **unused)
{
    /* The anchor on the bar's point against a host that sets the anchor to
     * the bar's position before every step: the same masses bit for bit. */
    scm_file *a = load_text(SWING ", \"anchor\": \"bar\"}]}");
    scm_file *b = load_text(SWING ", \"anchor\": [100, 50]}]}"); /* where the bar is */
    scm_scene *sa = scm_file_scene(a), *sb = scm_file_scene(b);
    double pa[2], pb[2], bar[2];
    int k;
    (void)unused;
    for (k = 0; k < 60; k++) {
        double w = 0.5 + 0.5 * sin(k / 8.0);
        set_weights(sa, "slide", w);
        set_weights(sb, "slide", w);
        position(sb, "bar", bar);
        expect_ok(scm_scene_set_anchor(sb, 0, bar[0], bar[1], NULL));
        expect_ok(scm_scene_step(sa, 1.0 / 60, NULL));
        expect_ok(scm_scene_step(sb, 1.0 / 60, NULL));
        expect_ok(scm_scene_get_mass(sa, 0, pa, NULL, NULL));
        expect_ok(scm_scene_get_mass(sb, 0, pb, NULL, NULL));
        assert_true(pa[0] == pb[0] && pa[1] == pb[1]);
    }
    {
        /* Anchors on the mass's own point, out of range or not finite are
         * refused. */
        scm_mass_spring_def d = scm_mass_spring_default_def();
        scm_error err;
        d.anchor_given = 1;
        d.anchor[0] = NAN;
        expect_error(&err, scm_scene_add_mass_spring(sa, 1, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "the given anchor (nan, 0) is not finite");
        d = scm_mass_spring_default_def();
        d.anchor_point = 1;
        expect_error(&err, scm_scene_add_mass_spring(sa, 1, &d, NULL, &err),
                     SCM_ERR_OUT_OF_RANGE, "not another scene tug point");
        d.anchor_point = 7;
        expect_error(&err, scm_scene_add_mass_spring(sa, 1, &d, NULL, &err),
                     SCM_ERR_OUT_OF_RANGE, "anchor_point 7");
    }
    scm_file_destroy(a);
    scm_file_destroy(b);
}

static void ground_follows_a_point(void **unused)
{
    /* A ballistic ball over the bar's point as its ground (y = 50), against
     * the same ball over a fixed ground at 50. */
    const char *ball = "{\"name\": \"ball\", \"factors\": [\"shape\"], \"parameters\": [\"s\"],"
                       " \"vertices\": [[0], [0], [0]], \"placement\": [100, 0, 0]}";
    char ta[4096], tb[4096];
    scm_file *a, *b;
    double pa[3], pb[3];
    int k;
    (void)unused;
    for (k = 0; k < 2; k++)
        snprintf(k ? tb : ta, sizeof ta,
                 "{\"format\": \"scm-scene\", \"version\": 1, \"factors\": [{\"name\": "
                 "\"slide\", \"symbols\": [\"l\", \"r\"], \"simplices\": [[\"l\", \"r\"]]}, "
                 "{\"name\": \"shape\", \"symbols\": [\"squash\", \"neutral\", \"stretch\"], "
                 "\"simplices\": [[\"squash\", \"neutral\"], [\"neutral\", \"stretch\"]]}], "
                 "\"models\": [{\"name\": \"bar\", \"factors\": [\"slide\"], \"parameters\": "
                 "[\"x\"], \"vertices\": [[0], [80]], \"placement\": [100, 50, 0], \"graphic\": "
                 "{\"frames\": [{\"name\": \"at\", \"kind\": \"translate\", \"params\": [\"x\", "
                 "0]}], \"items\": [], \"tug_points\": [{\"name\": \"bar\", \"frame\": \"at\"}]}},"
                 " %s], \"tug_points\": [{\"name\": \"bar\", \"model\": \"bar\", \"point\": "
                 "\"bar\"}], \"behaviors\": [{\"kind\": \"squash_stretch\", \"model\": \"ball\","
                 " \"factor\": \"shape\", \"ballistic\": true, %s}]}",
                 ball, k ? "\"ground\": 50" : "\"ground_point\": \"bar\"");
    a = load_text(ta);
    b = load_text(tb);
    for (k = 0; k < 120; k++) {
        expect_ok(scm_scene_step(scm_file_scene(a), 1.0 / 60, NULL));
        expect_ok(scm_scene_step(scm_file_scene(b), 1.0 / 60, NULL));
        expect_ok(scm_scene_get_placement(scm_file_scene(a), 1, pa, NULL));
        expect_ok(scm_scene_get_placement(scm_file_scene(b), 1, pb, NULL));
        assert_true(pa[0] == pb[0] && pa[1] == pb[1] && pa[2] == pb[2]);
        assert_true(pa[1] <= 50);
    }
    scm_file_destroy(a);
    scm_file_destroy(b);
}

/* ---- the cartoon ------------------------------------------------------- */

static void cartoon_is_a_character(void **unused)
{
    scm_file *f = load_example("cartoon.json");
    scm_scene *sc = scm_file_scene(f);
    size_t m, n_attached = 0, f_i;
    (void)unused;
    assert_true(scm_scene_model_count(sc) >= 10);
    assert_true(scm_scene_factor_count(sc) >= 8);
    for (m = 0; m < scm_scene_model_count(sc); m++) {
        size_t parent;
        expect_ok(scm_scene_model_parent(sc, m, &parent, NULL, NULL));
        n_attached += parent != SCM_SCENE_NONE;
    }
    assert_true(n_attached >= 9);
    /* The mouth: four triangles and two tetrahedra. */
    f_i = index_of(sc, "factor", "mouth");
    {
        const scm_complex *c = scm_scene_factor_complex(sc, f_i);
        size_t s, n, triangles = 0, tetrahedra = 0;
        for (s = 0; s < scm_complex_simplex_count(c); s++) {
            scm_complex_simplex_symbols(c, s, &n);
            triangles += n == 3;
            tetrahedra += n == 4;
        }
        assert_int_equal(triangles, 4);
        assert_int_equal(tetrahedra, 2);
    }
    scm_file_destroy(f);
}

/* Every factor's state as a spec, to compare what a tug moved. */
static void spec_of(const scm_scene *sc, size_t f, char *out, size_t cap)
{
    size_t n = scm_complex_symbol_count(scm_scene_factor_complex(sc, f)), i, len = 0;
    double w[16];
    expect_ok(scm_scene_get_factor(sc, f, NULL, w, n, NULL));
    for (i = 0; i < n; i++)
        len += (size_t)snprintf(out + len, cap - len, "%.17g,", w[i]);
}

/* Drags point toward (dx, dy) away in steps and returns which factors
 * moved (a bit per factor). */
static unsigned long drag(scm_scene *sc, const char *point, double dx, double dy)
{
    char before[64][512], after[512];
    size_t p = index_of(sc, "point", point), nf = scm_scene_factor_count(sc), f, k;
    double start[2];
    unsigned long moved = 0;
    for (f = 0; f < nf; f++)
        spec_of(sc, f, before[f], sizeof before[f]);
    expect_ok(scm_scene_tug_point_position(sc, p, start, NULL));
    for (k = 1; k <= 10; k++) {
        double goal[2];
        goal[0] = start[0] + dx * (double)k / 10;
        goal[1] = start[1] + dy * (double)k / 10;
        expect_ok(scm_scene_tug(sc, p, goal, NULL, 0, NULL, NULL, NULL));
    }
    for (f = 0; f < nf; f++) {
        spec_of(sc, f, after, sizeof after);
        if (strcmp(before[f], after) != 0)
            moved |= 1ul << f;
    }
    return moved;
}

static unsigned long bits(const scm_scene *sc, const char *const *factors)
{
    unsigned long b = 0;
    for (; *factors; factors++)
        b |= 1ul << index_of(sc, "factor", *factors);
    return b;
}

static void cartoon_drags(void **unused)
{
    static const char *const arm[] = {"l_shoulder", "l_elbow", NULL};
    static const char *const gaze[] = {"gaze", NULL};
    scm_file *f = load_example("cartoon.json");
    scm_scene *sc = scm_file_scene(f);
    double before[2], after[2], t0[6], t1[6], p0[2], p1[2];
    unsigned long moved;
    size_t head = index_of(sc, "model", "head"), l_eye = index_of(sc, "model", "l_eye");
    (void)unused;
    /* A hand drags its arm and nothing else. */
    moved = drag(sc, "l_hand", -30, -40);
    assert_true(moved != 0);
    assert_true((moved & ~bits(sc, arm)) == 0);
    /* The head carries the eyes: the gaze stays, the eyes move with it. */
    expect_ok(scm_scene_model_transform(sc, l_eye, t0, NULL));
    expect_ok(scm_scene_model_transform(sc, head, t1, NULL));
    position(sc, "crown", before);
    moved = drag(sc, "crown", 25, 5);
    assert_true((moved & bits(sc, gaze)) == 0);
    {
        double h[6], e[6], rel0[2], rel1[2];
        expect_ok(scm_scene_model_transform(sc, head, h, NULL));
        expect_ok(scm_scene_model_transform(sc, l_eye, e, NULL));
        assert_true(fabs(e[4] - t0[4]) > 1); /* the eye moved */
        /* ... and stayed where it was on the (turning) face: its offset from
         * the head's origin turned with the head. */
        rel0[0] = t0[4] - t1[4], rel0[1] = t0[5] - t1[5];
        rel1[0] = e[4] - h[4], rel1[1] = e[5] - h[5];
        assert_near(rel0[0] * rel0[0] + rel0[1] * rel0[1],
                    rel1[0] * rel1[0] + rel1[1] * rel1[1], 0.2);
    }
    position(sc, "crown", after);
    assert_true(fabs(after[0] - before[0]) > 5);
    /* A left-eye drag moves both eyes, and not the head. */
    position(sc, "r_pupil", p0);
    expect_ok(scm_scene_model_transform(sc, head, t0, NULL));
    moved = drag(sc, "l_pupil", 3, 0);
    assert_true(moved == bits(sc, gaze));
    position(sc, "r_pupil", p1);
    assert_near(p1[0] - p0[0], 3, 0.01);
    expect_ok(scm_scene_model_transform(sc, head, t1, NULL));
    assert_memory_equal(t0, t1, sizeof t0);
    scm_file_destroy(f);
}

static void cartoon_jacobians(void **unused)
{
    scm_file *f = load_example("cartoon.json");
    scm_scene *sc = scm_file_scene(f);
    test_rng rng = {42};
    int round;
    (void)unused;
    for (round = 0; round < 3; round++) {
        size_t fi, p;
        for (fi = 0; fi < scm_scene_factor_count(sc); fi++) { /* a random interior state */
            const scm_complex *c = scm_scene_factor_complex(sc, fi);
            size_t n = scm_complex_symbol_count(c), size, i;
            size_t s = rng_below(&rng, scm_complex_simplex_count(c));
            const size_t *syms = scm_complex_simplex_symbols(c, s, &size);
            double w[16], sum = 0;
            memset(w, 0, sizeof w);
            for (i = 0; i < size; i++)
                sum += w[syms[i]] = 0.1 + rng_uniform(&rng);
            for (i = 0; i < size; i++)
                w[syms[i]] /= sum;
            expect_ok(scm_scene_set_factor_weights(sc, fi, w, n, NULL));
        }
        for (p = 0; p < scm_scene_tug_point_count(sc); p++)
            check_jacobian(sc, p, 1e-4);
    }
    scm_file_destroy(f);
}

static void cartoon_turns_its_arm_behind(void **unused)
{
    scm_file *f = load_example("cartoon.json");
    scm_scene *sc = scm_file_scene(f);
    size_t order[32], n = scm_scene_model_count(sc), i, arm = index_of(sc, "model",
                                                                         "l_upper_arm");
    size_t torso = index_of(sc, "model", "torso"), at_arm = 0, at_torso = 0;
    (void)unused;
    expect_ok(scm_scene_set_spec(sc, "turn:side=1", NULL));
    expect_ok(scm_scene_draw_order(sc, order, n, NULL));
    for (i = 0; i < n; i++) {
        at_arm = order[i] == arm ? i : at_arm;
        at_torso = order[i] == torso ? i : at_torso;
    }
    assert_true(at_arm < at_torso);
    expect_ok(scm_scene_set_spec(sc, "turn:front=1", NULL));
    expect_ok(scm_scene_draw_order(sc, order, n, NULL));
    for (i = 0; i < n; i++) {
        at_arm = order[i] == arm ? i : at_arm;
        at_torso = order[i] == torso ? i : at_torso;
    }
    assert_true(at_arm > at_torso);
    scm_file_destroy(f);
}

/* ---- files ------------------------------------------------------------- */

static void files_round_trip(void **unused)
{
    scm_file *f = load_example("cartoon.json"), *g;
    scm_scene *a = scm_file_scene(f), *b;
    memory_sink out = {NULL, 0, 0};
    size_t m, oa[32], ob[32];
    (void)unused;
    expect_ok(scm_scene_set_spec(a, "turn:three_quarter=0.5,side=0.5", NULL));
    expect_ok(scm_file_write(f, memory_sink_write, &out, NULL));
    expect_ok(scm_file_load_buffer(NULL, out.data, out.len, "saved", &g, NULL));
    b = scm_file_scene(g);
    for (m = 0; m < scm_scene_model_count(a); m++) {
        size_t pa, pb;
        scm_attach_def da = scm_attach_default_def(), db = scm_attach_default_def();
        double ta[6], tb[6];
        expect_ok(scm_scene_model_parent(a, m, &pa, &da, NULL));
        expect_ok(scm_scene_model_parent(b, m, &pb, &db, NULL));
        assert_int_equal(pa, pb);
        assert_memory_equal(&da, &db, sizeof da);
        expect_ok(scm_scene_model_transform(a, m, ta, NULL));
        expect_ok(scm_scene_model_transform(b, m, tb, NULL));
        assert_memory_equal(ta, tb, sizeof ta);
    }
    expect_ok(scm_scene_draw_order(a, oa, scm_scene_model_count(a), NULL));
    expect_ok(scm_scene_draw_order(b, ob, scm_scene_model_count(b), NULL));
    assert_memory_equal(oa, ob, scm_scene_model_count(a) * sizeof *oa);
    free(out.data);
    scm_file_destroy(g);
    scm_file_destroy(f);
}

/* Replaces the first `from` in text by `to` (same buffer, big enough). */
static void edit(char *text, const char *from, const char *to)
{
    char *at = strstr(text, from), rest[8192];
    assert_non_null(at);
    snprintf(rest, sizeof rest, "%s", at + strlen(from));
    sprintf(at, "%s%s", to, rest);
}

static void file_errors_are_located(void **unused)
{
    static const struct {
        const char *attach, *from, *to, *message;
    } cases[] = {
        {"{\"parent\": \"nobody\"}", NULL, NULL, "attach.parent: no model named 'nobody'"},
        {"{\"parent\": \"upper\", \"frame\": \"wrist\"}", NULL, NULL,
         "attach.frame: model 'upper''s graphic has no frame named 'wrist'"},
        {"{\"parent\": \"upper\", \"point\": \"knee\"}", NULL, NULL,
         "attach.point: model 'upper''s graphic has no tug point named 'knee'"},
        {"{\"parent\": \"upper\", \"frame\": \"elbow\", \"point\": \"elbow\"}", NULL, NULL,
         "give a frame or a point to ride on, not both"},
        {"{\"parent\": \"upper\", \"parent_follows\": 1}", NULL, NULL,
         "attach.parent_follows: expected true or false"},
        {"{\"parent\": \"upper\", \"hinge\": 1}", NULL, NULL, "unknown field 'hinge'"},
        {"{\"parent\": \"lower\"}", NULL, NULL, "'lower' cannot ride on itself"},
        {"{\"parent\": \"upper\"}", "\"tug_points\": [{\"name\": \"tip\", \"model\"",
         "\"draw_order\": {\"models\": [\"upper\", \"ball\"]}, \"tug_points\": [{\"name\": "
         "\"tip\", \"model\"",
         "draw_order.models: 2 models named, the scene has 3"},
        {"{\"parent\": \"upper\"}", "\"tug_points\": [{\"name\": \"tip\", \"model\"",
         "\"draw_order\": {\"models\": [\"upper\", \"ball\", \"upper\"]}, \"tug_points\": "
         "[{\"name\": \"tip\", \"model\"",
         "draw_order: scm_scene_set_draw_order: model 'upper' appears twice"},
        {"{\"parent\": \"upper\"}", "\"tug_points\": [{\"name\": \"tip\", \"model\"",
         "\"draw_order\": {\"zones\": [{\"zone\": {\"elbow\": 0}, \"models\": [\"upper\", "
         "\"lower\", \"ball\"]}]}, \"tug_points\": [{\"name\": \"tip\", \"model\"",
         "draw_order.zones[0].zone.elbow: no factor named 'elbow'"},
        {"{\"parent\": \"upper\"}", "\"tug_points\": [{\"name\": \"tip\", \"model\"",
         "\"draw_order\": {\"zones\": [{\"zone\": {\"el\": 3}, \"models\": [\"upper\", "
         "\"lower\", \"ball\"]}]}, \"tug_points\": [{\"name\": \"tip\", \"model\"",
         "factor 'el' has no simplex 3"},
    };
    size_t i;
    (void)unused;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[8192];
        scm_file *f = NULL;
        scm_error err;
        scm_status st;
        snprintf(text, sizeof text, "%s%s%s", RIG_BEFORE, cases[i].attach, RIG_AFTER);
        if (cases[i].from != NULL)
            edit(text, cases[i].from, cases[i].to);
        st = scm_file_load_buffer(NULL, text, strlen(text), "rig.json", &f, &err);
        assert_null(f);
        if (st == SCM_OK || strstr(err.message, cases[i].message) == NULL ||
            strstr(err.message, "rig.json:1:") == NULL)
            fail_msg("case %zu: got \"%s\", wanted \"%s\"", i, err.message, cases[i].message);
    }
    {
        /* Behaviour anchors and grounds name tug points. */
        char text[8192];
        scm_file *f = NULL;
        scm_error err;
        snprintf(text, sizeof text, "%s", SWING ", \"anchor\": \"nowhere\"}]}");
        expect_error(&err, scm_file_load_buffer(NULL, text, strlen(text), "s", &f, &err),
                     SCM_ERR_UNKNOWN_NAME, "behaviors[0].anchor: no tug point named 'nowhere'");
        snprintf(text, sizeof text, "%s", SWING ", \"anchor\": [1]}]}");
        expect_error(&err, scm_file_load_buffer(NULL, text, strlen(text), "s", &f, &err),
                     SCM_ERR_SIZE, "behaviors[0].anchor: expected 2 numbers, got 1");
    }
}

/* Every allocation of loading a rig, tugging through it, its Jacobian,
 * attaching, zone orders and rendering fails in turn: each failure is
 * SCM_ERR_NO_MEMORY, the scene stays usable (its points still evaluate to
 * where they were), and nothing leaks. */
static void allocation_failures(void **unused)
{
    char text[8192];
    long n;
    int done = 0, with_err;
    (void)unused;
    snprintf(text, sizeof text, "%s%s%s", RIG_BEFORE,
             "{\"parent\": \"upper\", \"frame\": \"elbow\"}", RIG_AFTER);
    /* Twice: with an error struct and without (a status must not depend on
     * it). */
    for (with_err = 0; with_err < 2; with_err++, done = 0)
    for (n = 0; !done; n++) {
        test_allocator ta;
        scm_file_def def = scm_file_default_def();
        scm_file *f = NULL;
        scm_display_list *dl = NULL;
        scm_attach_def d = scm_attach_default_def();
        scm_scene *sc;
        scm_error err_struct, *err = with_err ? &err_struct : NULL;
        double goal[2], jac[8], before[2], after[2];
        const size_t order[] = {2, 1, 0}, factor = 0, simplex = 0;
        scm_status st;
        int step;
        test_allocator_init(&ta, n);
        def.allocator = &ta.hooks;
        st = scm_file_load_buffer(&def, text, strlen(text), "rig", &f, err);
        if (st != SCM_OK) {
            if (st != SCM_ERR_NO_MEMORY)
                fail_msg("allocation %ld: %s", n, err ? err->message : scm_status_name(st));
            assert_int_equal(ta.allocs, ta.frees);
            continue;
        }
        sc = scm_file_scene(f);
        tip_at(0.6, 0.4, goal);
        d.tug_point = 0;
        for (step = 0, st = SCM_OK; step < 6 && st == SCM_OK; step++) {
            expect_ok(scm_scene_tug_point_position(sc, 0, before, NULL));
            switch (step) {
            case 0: st = scm_scene_tug(sc, 0, goal, NULL, 0, NULL, NULL, err); break;
            case 1: st = scm_scene_tug_point_jacobian(sc, 0, jac, 8, err); break;
            case 2: st = scm_scene_attach(sc, 2, 0, &d, err); break;
            case 3: st = scm_scene_add_zone_draw_order(sc, &factor, &simplex, 1, order, 3,
                                                       err); break;
            case 4:
                st = scm_display_list_create(&ta.hooks, &dl, err);
                if (st == SCM_OK)
                    st = scm_scene_render(sc, dl, err);
                break;
            default: st = scm_scene_detach(sc, 2, err); break;
            }
            if (st != SCM_OK) {
                if (st != SCM_ERR_NO_MEMORY)
                    fail_msg("allocation %ld, step %d: %s", n, step,
                             err ? err->message : scm_status_name(st));
                expect_ok(scm_scene_tug_point_position(sc, 0, after, NULL));
                assert_true(before[0] == after[0] && before[1] == after[1]);
            }
        }
        done = st == SCM_OK;
        scm_display_list_destroy(dl);
        scm_file_destroy(f);
        assert_int_equal(ta.allocs, ta.frees);
    }
}

/* A point's position comes from its chain once it has one (only the
 * parameters it depends on) and from the whole configuration before: the
 * two agree, at the samples' states and after drags that move them (the
 * samples without hysteresis, whose state alone fixes the picture). */
static void positions_agree_before_and_after_chains(void **state)
{
    static const char *files[] = {"cartoon.json", "trapeze.json", "beach.json", "arm.json"};
    size_t fi, p, round;
    (void)state;
    for (fi = 0; fi < sizeof files / sizeof files[0]; fi++)
        for (round = 0; round < 2; round++) {
            scm_file *f = load_example(files[fi]), *g = load_example(files[fi]);
            scm_scene *fresh = scm_file_scene(f), *used = scm_file_scene(g);
            size_t n = scm_scene_tug_point_count(used);
            for (p = 0; p < n; p++) { /* every chain built, the state moved */
                double xy[2], goal[2];
                expect_ok(scm_scene_tug_point_position(used, p, xy, NULL));
                goal[0] = xy[0] + (round ? 7.0 : 0.0);
                goal[1] = xy[1] - (round ? 5.0 : 0.0);
                expect_ok(scm_scene_tug(used, p, goal, NULL, 0, NULL, NULL, NULL));
            }
            {
                char spec[4096];
                expect_ok(scm_scene_get_spec(used, spec, sizeof spec, NULL, NULL));
                expect_ok(scm_scene_set_spec(fresh, spec, NULL));
            }
            for (p = 0; p < n; p++) {
                double a[2], b[2];
                expect_ok(scm_scene_tug_point_position(fresh, p, a, NULL)); /* dense */
                expect_ok(scm_scene_tug_point_position(used, p, b, NULL));  /* chain */
                assert_near(b[0], a[0], 1e-12);
                assert_near(b[1], a[1], 1e-12);
            }
            scm_file_destroy(f);
            scm_file_destroy(g);
        }
}

/* A mass-spring's mass ends each substep where its point could go, taken
 * from the tug's own last evaluation: bit for bit the position the scene
 * reports for the point, on the trapeze guy (his feet through the bar he
 * rides on) while his bar is dragged, on the swing above, and on the
 * wheel's rim, whose angle is hysteretic (it rolls as it is dragged), its
 * anchor moved by hand. */
static void mass_sits_where_its_point_is(void **state)
{
    scm_file *files[3];
    size_t fi;
    (void)state;
    files[0] = load_example("trapeze.json");
    files[1] = load_text(SWING ", \"anchor\": \"bar\"}]}");
    files[2] = load_example("wheel.json");
    {
        scm_scene *sc = scm_file_scene(files[2]);
        scm_mass_spring_def d = scm_mass_spring_default_def();
        double rim[2];
        size_t ms;
        position(sc, "rim", rim);
        d.anchor_given = 1;
        d.anchor[0] = rim[0] + 60;
        d.anchor[1] = rim[1];
        expect_ok(scm_scene_add_mass_spring(sc, index_of(sc, "point", "rim"), &d, &ms, NULL));
        assert_int_equal(ms, 0);
        expect_ok(scm_scene_step(sc, 1.0 / 60, NULL)); /* the mass's point tugged once */
    }
    for (fi = 0; fi < 3; fi++) {
        scm_scene *sc = scm_file_scene(files[fi]);
        const char *moved = fi < 2 ? "bar" : NULL, *on = fi < 2 ? "feet" : "rim";
        double start[2], mass[2], xy[2], first[2];
        int k;
        position(sc, fi < 2 ? "bar" : "rim", start);
        position(sc, on, first);
        for (k = 0; k < 90; k++) {
            double goal[2];
            goal[0] = start[0] + 40 * sin(k / 9.0);
            goal[1] = start[1];
            /* now, not requested: a requested tug comes after the
             * behaviours in a step and moves the feet with the bar */
            if (moved != NULL)
                expect_ok(scm_scene_tug(sc, index_of(sc, "point", moved), goal, NULL, 0, NULL,
                                        NULL, NULL));
            else
                expect_ok(scm_scene_set_anchor(sc, 0, goal[0] + 60, goal[1], NULL));
            expect_ok(scm_scene_step(sc, 1.0 / 60, NULL));
            expect_ok(scm_scene_get_mass(sc, 0, mass, NULL, NULL));
            expect_ok(scm_scene_tug_point_position(sc, index_of(sc, "point", on), xy, NULL));
            assert_true(mass[0] == xy[0] && mass[1] == xy[1]);
        }
        assert_true(fabs(xy[0] - first[0]) + fabs(xy[1] - first[1]) > 1); /* it swung */
        scm_file_destroy(files[fi]);
    }
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(world_transforms_chain),
        cmocka_unit_test(tug_moves_the_parent),
        cmocka_unit_test(tug_with_the_parent_held),
        cmocka_unit_test(jacobian_through_attachments),
        cmocka_unit_test(cycles_and_limits_change_nothing),
        cmocka_unit_test(draw_orders),
        cmocka_unit_test(hysteresis_through_a_chain),
        cmocka_unit_test(flight_is_read_in_the_scene),
        cmocka_unit_test(anchor_follows_a_point),
        cmocka_unit_test(ground_follows_a_point),
        cmocka_unit_test(cartoon_is_a_character),
        cmocka_unit_test(cartoon_drags),
        cmocka_unit_test(cartoon_jacobians),
        cmocka_unit_test(cartoon_turns_its_arm_behind),
        cmocka_unit_test(files_round_trip),
        cmocka_unit_test(file_errors_are_located),
        cmocka_unit_test(allocation_failures),
        cmocka_unit_test(positions_agree_before_and_after_chains),
        cmocka_unit_test(mass_sits_where_its_point_is),
    };
    examples = argc > 1 ? argv[1] : "examples";
    return cmocka_run_group_tests(tests, NULL, NULL);
}
