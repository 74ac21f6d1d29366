/* test_scene.c: scenes: factor synchronisation, tugging across models,
 * clips (reuse, travel, record and replay), behaviours (oscillator,
 * mass-spring, squash and stretch), hybrid stepping, determinism. */
#include "support.h"

#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char *const xy_names[] = {"x", "y"};

/* A graphic that draws a small square at (x, y) = parameters 0 and 1, with
 * a tug point "dot" at that place. */
static scm_graphic *dot_graphic(void)
{
    static const scm_path_op ops[] = {SCM_PATH_MOVE, SCM_PATH_LINE, SCM_PATH_LINE,
                                      SCM_PATH_LINE, SCM_PATH_CLOSE};
    scm_graphic *g = NULL;
    scm_binding tr[] = {scm_param(0), scm_param(1)};
    scm_binding pts[8];
    scm_path_def d = scm_path_def_init();
    const double xy[] = {-2, -2, 2, -2, 2, 2, -2, 2};
    size_t f, i;
    expect_ok(scm_graphic_create(NULL, 2, &g, NULL));
    expect_ok(scm_graphic_add_frame(g, 0, SCM_TRANSFORM_TRANSLATE, tr, 2, &f, NULL));
    for (i = 0; i < 8; i++)
        pts[i] = scm_const(xy[i]);
    d.n_ops = 5;
    d.ops = ops;
    d.n_points = 4;
    d.points = pts;
    d.frame = f;
    d.fill = 1;
    expect_ok(scm_graphic_add_path(g, &d, NULL, NULL));
    expect_ok(scm_graphic_add_tug_frame(g, "dot", f, NULL, NULL));
    return g;
}

/* A model over the scene factors named in `factors`, with (x, y) at each
 * vertex from f(vertex symbols, out). */
typedef void (*vertex_fn)(const size_t *symbols, double *xy);

static size_t add_dot_model(scm_scene *sc, const char *name, const char *const *factors,
                            size_t k, vertex_fn f, size_t *point)
{
    scm_complex *cx[4];
    scm_space *sp = NULL;
    scm_model *m = NULL;
    scm_graphic *g = dot_graphic();
    size_t i, v, idx, V;
    double configs[2 * 64];
    char pname[64];
    for (i = 0; i < k; i++) {
        size_t fi;
        expect_ok(scm_scene_factor_index(sc, factors[i], &fi, NULL));
        cx[i] = scm_scene_factor_complex(sc, fi);
    }
    expect_ok(scm_space_create(NULL, k, cx, factors, &sp, NULL));
    V = scm_space_vertex_count(sp);
    for (v = 0; v < V; v++) {
        size_t sym[4];
        expect_ok(scm_space_vertex_symbols(sp, v, sym, k, NULL));
        f(sym, configs + 2 * v);
    }
    expect_ok(scm_model_create(NULL, sp, 2, xy_names, &m, NULL));
    expect_ok(scm_model_set_vertices(m, configs, 2 * V, NULL));
    expect_ok(scm_scene_add_model(sc, name, m, factors, k, g, &idx, NULL));
    snprintf(pname, sizeof pname, "%s-dot", name);
    expect_ok(scm_scene_add_tug_point(sc, pname, idx, 0, NULL, 0, point, NULL));
    scm_model_destroy(m);
    scm_space_destroy(sp);
    scm_graphic_destroy(g);
    return idx;
}

/* The beach, simplified: a sun on a chain east - noon - west, its
 * reflection in the sea, and a castle whose shadow depends on the sun and
 * on the castle's own chain small - big. */
static void sun(const size_t *s, double *xy)
{
    xy[0] = 100.0 * (double)s[0];
    xy[1] = s[0] == 1 ? 10.0 : 60.0;
}
static void reflection(const size_t *s, double *xy)
{
    xy[0] = 100.0 * (double)s[0];
    xy[1] = s[0] == 1 ? 190.0 : 140.0;
}
static void shadow(const size_t *s, double *xy)
{
    xy[0] = 100.0 + (1.0 - (double)s[0]) * (30.0 + 20.0 * (double)s[1]);
    xy[1] = 120.0;
}

typedef struct beach {
    scm_scene *sc;
    size_t sun_m, refl_m, shadow_m, sun_p, refl_p, shadow_p;
} beach;

static void beach_open(beach *b)
{
    scm_complex *sky = make_complex("east noon west", "east noon|noon west");
    scm_complex *castle = make_complex("small big", "small big");
    const char *sun_f[] = {"sun"}, *shadow_f[] = {"sun", "castle"};
    expect_ok(scm_scene_create(NULL, &b->sc, NULL));
    expect_ok(scm_scene_add_factor(b->sc, "sun", sky, NULL, NULL));
    expect_ok(scm_scene_add_factor(b->sc, "castle", castle, NULL, NULL));
    scm_complex_destroy(sky);
    scm_complex_destroy(castle);
    b->sun_m = add_dot_model(b->sc, "sun", sun_f, 1, sun, &b->sun_p);
    b->refl_m = add_dot_model(b->sc, "reflection", sun_f, 1, reflection, &b->refl_p);
    b->shadow_m = add_dot_model(b->sc, "shadow", shadow_f, 2, shadow, &b->shadow_p);
}

static void model_xy(const scm_scene *sc, size_t m, double *xy)
{
    expect_ok(scm_scene_model_eval(sc, m, xy, 2, NULL));
}

static void factor_synchronisation(void **unused)
{
    beach b;
    double goal[2], xy[2];
    scm_tug_report rep = scm_tug_report_init();
    (void)unused;
    beach_open(&b);
    /* Tug the sun to the middle of its morning arc: the reflection and the
     * castle's shadow follow. */
    goal[0] = 50;
    goal[1] = 35;
    expect_ok(scm_scene_tug(b.sc, b.sun_p, goal, NULL, 0, NULL, &rep, NULL));
    assert_true(rep.residual_after < 1e-9);
    model_xy(b.sc, b.refl_m, xy);
    assert_near(xy[0], 50, 1e-9);
    assert_near(xy[1], 165, 1e-9);
    model_xy(b.sc, b.shadow_m, xy);
    assert_near(xy[0], 100 + 0.5 * 30, 1e-9);
    /* Tug the shadow: the sun (a shared factor) and its reflection follow. */
    goal[0] = 100 - 0.25 * 30; /* sun a quarter past noon, westward */
    goal[1] = 120;
    {
        const char *lock[] = {"castle"};
        size_t castle;
        expect_ok(scm_scene_factor_index(b.sc, lock[0], &castle, NULL));
        expect_ok(scm_scene_tug(b.sc, b.shadow_p, goal, &castle, 1, NULL, &rep, NULL));
    }
    assert_true(rep.residual_after < 1e-9);
    model_xy(b.sc, b.sun_m, xy);
    assert_near(xy[0], 125, 1e-9);
    model_xy(b.sc, b.refl_m, xy);
    assert_near(xy[0], 125, 1e-9);
    /* The tug point in scene coordinates follows a placement. */
    expect_ok(scm_scene_set_placement(b.sc, b.sun_m, 1000, 0, 0, NULL));
    expect_ok(scm_scene_tug_point_position(b.sc, b.sun_p, xy, NULL));
    assert_near(xy[0], 1125, 1e-9);
    goal[0] = 1150;
    goal[1] = 35;
    expect_ok(scm_scene_tug(b.sc, b.sun_p, goal, NULL, 0, NULL, &rep, NULL));
    model_xy(b.sc, b.sun_m, xy);
    assert_near(xy[0], 150, 1e-9);
    {
        scm_display_list *dl = NULL;
        double box[4];
        expect_ok(scm_display_list_create(NULL, &dl, NULL));
        expect_ok(scm_scene_render(b.sc, dl, NULL));
        assert_int_equal(scm_display_list_count(dl), 3);
        expect_ok(scm_display_list_bounds(dl, box, NULL));
        assert_near(box[2], 1152, 1e-9); /* the sun, placed */
        scm_display_list_destroy(dl);
    }
    scm_scene_destroy(b.sc);
}

/* ---- clips ------------------------------------------------------------- */

static scm_clip *sweep_clip(void)
{
    /* a -> c along the chain a - b - c and back, over 2 seconds. */
    scm_clip *clip = NULL;
    scm_complex *c = make_complex("a b c", "a b|b c");
    const double at_a[] = {1, 0}, at_c[] = {0, 1};
    size_t t;
    expect_ok(scm_clip_create(NULL, &clip, NULL));
    expect_ok(scm_clip_add_track(clip, "sweep", c, &t, NULL));
    expect_ok(scm_clip_add_key(clip, t, 0.0, 0, at_a, 2, NULL));
    expect_ok(scm_clip_add_key(clip, t, 1.0, 1, at_c, 2, NULL));
    expect_ok(scm_clip_add_key(clip, t, 2.0, 0, at_a, 2, NULL));
    scm_complex_destroy(c);
    return clip;
}

static void clip_travels_along_the_complex(void **unused)
{
    scm_clip *clip = sweep_clip();
    double w[3];
    size_t simplex;
    int i;
    (void)unused;
    assert_near(scm_clip_duration(clip), 2.0, 0);
    /* From a (in {a,b}) to c (in {b,c}): through b, at half time. */
    expect_ok(scm_clip_sample(clip, 0, 0.5, &simplex, w, 3, NULL));
    assert_int_equal(simplex, 0);
    assert_near(w[1], 1.0, 1e-12);
    expect_ok(scm_clip_sample(clip, 0, 0.75, &simplex, w, 3, NULL));
    assert_int_equal(simplex, 1);
    assert_near(w[1], 0.5, 1e-12);
    assert_near(w[2], 0.5, 1e-12);
    for (i = 0; i <= 40; i++) { /* never off the complex: a and c never together */
        expect_ok(scm_clip_sample(clip, 0, i * 0.05, &simplex, w, 3, NULL));
        assert_true(w[0] == 0 || w[2] == 0);
        assert_near(w[0] + w[1] + w[2], 1.0, 1e-12);
    }
    expect_ok(scm_clip_sample(clip, 0, -5, &simplex, w, 3, NULL)); /* clamped */
    assert_near(w[0], 1, 0);
    scm_clip_destroy(clip);
}

/* Two keys in one simplex, for every simplex of several complexes: half
 * way in time is half way in weights (not the first key held, then a jump). */
/* The clip's queries, and every refusal of its functions naming the
 * culprit; keys in simplices nothing connects jump at the second key. */
static void clip_queries_and_refusals(void **unused)
{
    scm_clip *clip = sweep_clip();
    scm_complex *two = make_complex("a b c d", "a b|c d");
    scm_complex *renamed = make_complex("x y z", "x y|y z");
    scm_complex *bigger = make_complex("p q r s", "p q|q r|r s");
    scm_complex *tri = make_complex("u v w", "u v w");
    const double first[] = {1, 0}, second[] = {0, 1}, over[] = {1.5, -0.5},
                 short_sum[] = {0.5, 0.3};
    double w[4], t;
    size_t simplex, jump, empty, map[3];
    int iso;
    scm_error err;
    (void)unused;
    assert_int_equal(scm_clip_track_count(clip), 1);
    assert_string_equal(scm_clip_track_name(clip, 0), "sweep");
    assert_null(scm_clip_track_name(clip, 1));
    assert_null(scm_clip_track_complex(clip, 1));
    assert_int_equal(scm_clip_key_count(clip, 0), 3);
    assert_int_equal(scm_clip_key_count(clip, 1), 0);
    assert_near(scm_clip_duration(NULL), 0, 0);
    expect_ok(scm_clip_get_key(clip, 0, 1, &t, &simplex, w, 3, NULL));
    assert_near(t, 1, 0);
    assert_int_equal(simplex, 1);
    assert_near(w[2], 1, 0);
    expect_error(&err, scm_clip_get_key(clip, 0, 3, &t, NULL, NULL, 0, &err),
                 SCM_ERR_OUT_OF_RANGE, "scm_clip_get_key", "track 0, key 3");
    expect_error(&err, scm_clip_get_key(clip, 0, 0, NULL, NULL, w, 2, &err), SCM_ERR_SIZE,
                 "3 symbols, buffer holds 2");
    /* Keys that cannot be: each refused, the track unchanged. */
    expect_error(&err, scm_clip_add_key(clip, 4, 3.0, 0, first, 2, &err),
                 SCM_ERR_OUT_OF_RANGE, "track 4");
    expect_error(&err, scm_clip_add_key(clip, 0, NAN, 0, first, 2, &err), SCM_ERR_NOT_FINITE,
                 "time");
    expect_error(&err, scm_clip_add_key(clip, 0, 3.0, 9, first, 2, &err),
                 SCM_ERR_OUT_OF_RANGE, "track 'sweep' has no simplex 9");
    expect_error(&err, scm_clip_add_key(clip, 0, 3.0, 0, over, 2, &err),
                 SCM_ERR_NOT_IN_COMPLEX, "weight 0 is 1.5");
    expect_error(&err, scm_clip_add_key(clip, 0, 3.0, 0, short_sum, 2, &err),
                 SCM_ERR_NOT_IN_COMPLEX, "weights sum to 0.8");
    assert_int_equal(scm_clip_key_count(clip, 0), 3);
    /* Sampling: before the first key and after the last hold them. */
    expect_ok(scm_clip_sample(clip, 0, -5.0, &simplex, w, 3, NULL));
    assert_near(w[0], 1, 0);
    expect_ok(scm_clip_sample(clip, 0, 99.0, &simplex, w, 3, NULL));
    assert_near(w[0], 1, 0);
    expect_error(&err, scm_clip_sample(clip, 2, 0.0, &simplex, w, 3, &err),
                 SCM_ERR_OUT_OF_RANGE, "track 2");
    expect_error(&err, scm_clip_sample(clip, 0, 0.0, &simplex, w, 4, &err), SCM_ERR_SIZE,
                 "buffer holds 4");
    expect_error(&err, scm_clip_sample(clip, 0, INFINITY, &simplex, w, 3, &err),
                 SCM_ERR_NOT_FINITE, "time");
    expect_ok(scm_clip_add_track(clip, "empty", tri, &empty, NULL));
    expect_error(&err, scm_clip_sample(clip, empty, 0.0, &simplex, w, 3, &err), SCM_ERR_SIZE,
                 "track 'empty' has no keys");
    /* Two edges nothing connects: the state jumps at the second key. */
    expect_ok(scm_clip_add_track(clip, "jump", two, &jump, NULL));
    expect_ok(scm_clip_add_key(clip, jump, 0.0, 0, first, 2, NULL));
    expect_ok(scm_clip_add_key(clip, jump, 1.0, 1, second, 2, NULL));
    expect_ok(scm_clip_sample(clip, jump, 0.5, &simplex, w, 4, NULL));
    assert_int_equal(simplex, 0);
    assert_near(w[0], 1, 0);
    expect_ok(scm_clip_sample(clip, jump, 1.0, &simplex, w, 4, NULL));
    assert_int_equal(simplex, 1);
    assert_near(w[3], 1, 0);
    /* Symbol maps: an isomorphism, an embedding, none. */
    expect_ok(scm_complex_match(scm_clip_track_complex(clip, 0), renamed, map, 3, &iso, NULL));
    assert_int_equal(iso, 1);
    expect_ok(scm_complex_match(scm_clip_track_complex(clip, 0), bigger, map, 3, &iso, NULL));
    assert_int_equal(iso, 0);
    assert_true(map[1] == 1 || map[1] == 2); /* the middle of the chain goes inside */
    expect_error(&err, scm_complex_match(tri, renamed, map, 3, &iso, &err), SCM_ERR_MISMATCH,
                 "scm_complex_match", "no map");
    expect_error(&err, scm_complex_match(tri, renamed, map, 2, &iso, &err), SCM_ERR_SIZE,
                 "3 symbols, map holds 2");
    /* Playing: an unknown factor, a symbol map naming no symbol, a start
     * that is not a number; stopping what plays and what does not. */
    {
        scm_scene *sc = NULL;
        size_t player;
        const char *factors[] = {"nope"}, *mapped[] = {"a", "b", "zz"};
        const char *const *maps[] = {mapped};
        scm_complex *c = make_complex("a b c", "a b|b c");
        scm_clip *sweep = sweep_clip();
        expect_ok(scm_scene_create(NULL, &sc, NULL));
        expect_ok(scm_scene_add_factor(sc, "sweep", c, NULL, NULL));
        expect_error(&err, scm_scene_play_clip(sc, sweep, factors, NULL, 0, 0, NULL, &err),
                     SCM_ERR_UNKNOWN_NAME, "track 'sweep': no scene factor named 'nope'");
        expect_error(&err, scm_scene_play_clip(sc, sweep, NULL, maps, 0, 0, NULL, &err),
                     SCM_ERR_UNKNOWN_NAME, "symbol map entry 2: no symbol 'zz'");
        expect_error(&err, scm_scene_play_clip(sc, sweep, NULL, NULL, NAN, 0, NULL, &err),
                     SCM_ERR_NOT_FINITE, "start");
        expect_ok(scm_scene_play_clip(sc, sweep, NULL, NULL, 1.0, 1, &player, NULL));
        expect_ok(scm_scene_stop_clip(sc, player, NULL));
        expect_error(&err, scm_scene_stop_clip(sc, player + 1, &err), SCM_ERR_OUT_OF_RANGE,
                     "scm_scene_stop_clip", "out of range");
        scm_complex_destroy(c);
        scm_clip_destroy(sweep);
        scm_scene_destroy(sc);
    }
    scm_complex_destroy(two);
    scm_complex_destroy(renamed);
    scm_complex_destroy(bigger);
    scm_complex_destroy(tri);
    scm_clip_destroy(clip);
}

static void clip_keys_in_one_simplex_interpolate(void **unused)
{
    static const char *const shapes[][2] = {
        {"e f g", "e f|f g"},
        {"a b c d", "a b c|c d|b d"},
        {"p q r s t", "p q|q r|r s|s t|t p"},
    };
    size_t k;
    (void)unused;
    for (k = 0; k < sizeof shapes / sizeof shapes[0]; k++) {
        scm_complex *cx = make_complex(shapes[k][0], shapes[k][1]);
        size_t n = scm_complex_symbol_count(cx), s;
        for (s = 0; s < scm_complex_simplex_count(cx); s++) {
            scm_clip *clip = NULL;
            size_t size, t, got, j;
            const size_t *syms = scm_complex_simplex_symbols(cx, s, &size);
            double w0[4], w1[4], w[8];
            for (j = 0; j < size; j++) { /* distinct interior weights */
                w0[j] = j == 0 ? 0.9 : 0.1 / (double)(size - 1);
                w1[j] = j == size - 1 ? 0.9 : 0.1 / (double)(size - 1);
            }
            expect_ok(scm_clip_create(NULL, &clip, NULL));
            expect_ok(scm_clip_add_track(clip, "in", cx, &t, NULL));
            expect_ok(scm_clip_add_key(clip, t, 0.0, s, w0, size, NULL));
            expect_ok(scm_clip_add_key(clip, t, 1.0, s, w1, size, NULL));
            expect_ok(scm_clip_sample(clip, t, 0.5, &got, w, n, NULL));
            assert_int_equal(got, s);
            for (j = 0; j < size; j++)
                assert_near(w[syms[j]], 0.5 * (w0[j] + w1[j]), 1e-12);
            expect_ok(scm_clip_sample(clip, t, 0.25, &got, w, n, NULL));
            for (j = 0; j < size; j++)
                assert_near(w[syms[j]], 0.75 * w0[j] + 0.25 * w1[j], 1e-12);
            scm_clip_destroy(clip);
        }
        scm_complex_destroy(cx);
    }
}

static void one_clip_two_unrelated_models(void **unused)
{
    /* The same clip drives a chain named x - y - z (isomorphic, found by
     * structure) and a longer chain p - q - r - s (a superset). */
    scm_clip *clip = sweep_clip();
    scm_scene *sc = NULL;
    scm_complex *iso = make_complex("x y z", "y z|x y");
    scm_complex *sup = make_complex("p q r s", "p q|q r|r s");
    size_t map[3], fi, fs;
    int isomorphic = 0;
    double w3[3], w4[4];
    (void)unused;
    expect_ok(scm_complex_match(scm_clip_track_complex(clip, 0), iso, map, 3, &isomorphic,
                                NULL));
    assert_true(isomorphic);
    expect_ok(scm_complex_match(scm_clip_track_complex(clip, 0), sup, map, 3, &isomorphic,
                                NULL));
    assert_false(isomorphic);
    expect_ok(scm_scene_create(NULL, &sc, NULL));
    expect_ok(scm_scene_add_factor(sc, "wave", iso, &fi, NULL));
    expect_ok(scm_scene_add_factor(sc, "tide", sup, &fs, NULL));
    {
        const char *factors_a[] = {"wave"}, *factors_b[] = {"tide"};
        expect_ok(scm_scene_play_clip(sc, clip, factors_a, NULL, 0.0, 1, NULL, NULL));
        expect_ok(scm_scene_play_clip(sc, clip, factors_b, NULL, 0.0, 1, NULL, NULL));
    }
    expect_ok(scm_scene_step(sc, 0.75, NULL));
    expect_ok(scm_scene_get_factor(sc, fi, NULL, w3, 3, NULL));
    expect_ok(scm_scene_get_factor(sc, fs, NULL, w4, 4, NULL));
    /* Both half way from the middle symbol to the far end. */
    assert_near(w3[0] + w3[1] + w3[2], 1, 1e-12);
    assert_true(fabs(w3[1] - 0.5) < 1e-12 || fabs(w3[0] - 0.5) < 1e-12 ||
                fabs(w3[2] - 0.5) < 1e-12);
    {
        int halves = 0, k;
        for (k = 0; k < 4; k++)
            halves += fabs(w4[k] - 0.5) < 1e-12;
        assert_int_equal(halves, 2);
    }
    {
        /* A given symbol map, and a wrong one. */
        scm_error err;
        const char *map_ok[] = {"s", "r", "q"}, *map_bad[] = {"p", "r", "s"};
        const char *const *maps_ok[] = {map_ok}, *const *maps_bad[] = {map_bad};
        const char *factors_b[] = {"tide"};
        expect_ok(scm_scene_play_clip(sc, clip, factors_b, maps_ok, 0.0, 0, NULL, NULL));
        expect_error(&err, scm_scene_play_clip(sc, clip, factors_b, maps_bad, 0.0, 0, NULL,
                                               &err),
                     SCM_ERR_MISMATCH, "simplex 0 outside");
    }
    {
        /* A track that fits no map: the track and the factor are named. */
        scm_error err;
        scm_complex *pair = make_complex("m n", "m n");
        const char *factors_c[] = {"pair"};
        expect_ok(scm_scene_add_factor(sc, "pair", pair, NULL, NULL));
        expect_error(&err, scm_scene_play_clip(sc, clip, factors_c, NULL, 0.0, 0, NULL, &err),
                     SCM_ERR_MISMATCH, "track 0 'sweep'", "factor 'pair'",
                     "3 symbols do not fit into 2");
        scm_complex_destroy(pair);
    }
    scm_complex_destroy(iso);
    scm_complex_destroy(sup);
    scm_scene_destroy(sc);
    scm_clip_destroy(clip);
}

static void record_and_replay(void **unused)
{
    /* A dragged sun, recorded; the recording played on a fresh beach gives
     * the same states at the same times, exactly. */
    beach a, b;
    scm_clip *clip = NULL;
    double states[21][5];
    int i;
    (void)unused;
    beach_open(&a);
    expect_ok(scm_clip_create(NULL, &clip, NULL));
    expect_ok(scm_scene_record(a.sc, clip, NULL));
    for (i = 0; i < 20; i++) {
        double goal[2];
        goal[0] = 10.0 * i;
        goal[1] = 60 - (i < 10 ? 5.0 * i : 5.0 * (20 - i));
        expect_ok(scm_scene_request_tug(a.sc, a.sun_p, goal, NULL));
        expect_ok(scm_scene_step(a.sc, 0.1, NULL));
        expect_ok(scm_scene_get_factor(a.sc, 0, NULL, states[i], 3, NULL));
        expect_ok(scm_scene_get_factor(a.sc, 1, NULL, states[i] + 3, 2, NULL));
    }
    expect_ok(scm_scene_stop_recording(a.sc, NULL));
    assert_int_equal(scm_clip_key_count(clip, 0), 21);
    beach_open(&b);
    expect_ok(scm_scene_play_clip(b.sc, clip, NULL, NULL, 0.0, 0, NULL, NULL));
    for (i = 0; i < 20; i++) {
        double w[5];
        expect_ok(scm_scene_step(b.sc, 0.1, NULL));
        expect_ok(scm_scene_get_factor(b.sc, 0, NULL, w, 3, NULL));
        expect_ok(scm_scene_get_factor(b.sc, 1, NULL, w + 3, 2, NULL));
        /* Times 0.1 i accumulate the same way in both scenes. */
        assert_memory_equal(w, states[i], sizeof w);
    }
    scm_scene_destroy(a.sc);
    scm_scene_destroy(b.sc);
    scm_clip_destroy(clip);
}

/* ---- behaviours -------------------------------------------------------- */

/* A paused clip's clock stands still and it drives nothing; resumed, it
 * goes on from where it stood. A behaviour turned off does nothing. */
static void pausing_clips_and_behaviours(void **unused)
{
    scm_scene *sc = NULL;
    scm_clip *clip = sweep_clip();
    scm_complex *c = make_complex("a b c", "a b|b c");
    scm_complex *ring = make_complex("r0 r1 r2 r3", "r0 r1|r1 r2|r2 r3|r3 r0");
    size_t f, fr, player, osc;
    double w[4], held[4];
    scm_error err;
    (void)unused;
    expect_ok(scm_scene_create(NULL, &sc, NULL));
    expect_ok(scm_scene_add_factor(sc, "sweep", c, &f, NULL));
    expect_ok(scm_scene_add_factor(sc, "ring", ring, &fr, NULL));
    expect_ok(scm_scene_play_clip(sc, clip, NULL, NULL, 0.0, 0, &player, NULL));
    expect_ok(scm_scene_step(sc, 0.25, NULL));
    expect_ok(scm_scene_pause_clip(sc, player, 1, NULL));
    expect_ok(scm_scene_get_factor(sc, f, NULL, held, 3, NULL));
    expect_ok(scm_scene_step(sc, 1.0, NULL));
    expect_ok(scm_scene_get_factor(sc, f, NULL, w, 3, NULL));
    assert_memory_equal(w, held, 3 * sizeof *w); /* held */
    expect_ok(scm_scene_pause_clip(sc, player, 0, NULL));
    expect_ok(scm_scene_step(sc, 0.25, NULL)); /* local time 0.5: at b */
    expect_ok(scm_scene_get_factor(sc, f, NULL, w, 3, NULL));
    assert_near(w[1], 1, 1e-12);
    expect_error(&err, scm_scene_pause_clip(sc, 7, 1, &err), SCM_ERR_OUT_OF_RANGE,
                 "player 7 is out of range");
    expect_ok(scm_scene_add_oscillator(sc, fr, NULL, &osc, NULL));
    expect_ok(scm_scene_enable_behavior(sc, osc, 0, NULL));
    expect_ok(scm_scene_get_factor(sc, fr, NULL, held, 4, NULL));
    expect_ok(scm_scene_step(sc, 0.5, NULL));
    expect_ok(scm_scene_get_factor(sc, fr, NULL, w, 4, NULL));
    assert_memory_equal(w, held, 4 * sizeof *w);
    expect_ok(scm_scene_enable_behavior(sc, osc, 1, NULL));
    expect_ok(scm_scene_step(sc, 0.5, NULL));
    expect_ok(scm_scene_get_factor(sc, fr, NULL, w, 4, NULL));
    assert_true(memcmp(w, held, 4 * sizeof *w) != 0);
    expect_error(&err, scm_scene_enable_behavior(sc, 3, 1, &err), SCM_ERR_OUT_OF_RANGE,
                 "behaviour 3 is out of range (1 behaviours)");
    scm_complex_destroy(c);
    scm_complex_destroy(ring);
    scm_clip_destroy(clip);
    scm_scene_destroy(sc);
}

static void oscillator_goes_round_and_back(void **unused)
{
    scm_scene *sc = NULL;
    scm_complex *ring = make_complex("r0 r1 r2 r3", "r0 r1|r1 r2|r2 r3|r3 r0");
    scm_complex *chain = make_complex("c0 c1 c2", "c0 c1|c1 c2");
    scm_oscillator_def d = scm_oscillator_default_def();
    size_t fr, fc;
    double w[4];
    (void)unused;
    expect_ok(scm_scene_create(NULL, &sc, NULL));
    expect_ok(scm_scene_add_factor(sc, "ring", ring, &fr, NULL));
    expect_ok(scm_scene_add_factor(sc, "chain", chain, &fc, NULL));
    d.period = 4.0;
    expect_ok(scm_scene_add_oscillator(sc, fr, &d, NULL, NULL));
    expect_ok(scm_scene_add_oscillator(sc, fc, &d, NULL, NULL));
    expect_ok(scm_scene_step(sc, 1.0, NULL)); /* a quarter: ring at r1, chain at c1 */
    expect_ok(scm_scene_get_factor(sc, fr, NULL, w, 4, NULL));
    assert_near(w[1], 1, 1e-12);
    expect_ok(scm_scene_get_factor(sc, fc, NULL, w, 3, NULL));
    assert_near(w[1], 1, 1e-12);
    expect_ok(scm_scene_step(sc, 1.0, NULL)); /* half: ring r2, chain at its end c2 */
    expect_ok(scm_scene_get_factor(sc, fc, NULL, w, 3, NULL));
    assert_near(w[2], 1, 1e-12);
    expect_ok(scm_scene_step(sc, 0.75, NULL));
    expect_ok(scm_scene_step(sc, 0.75, NULL)); /* 7/8: ring between r3 and r0 */
    expect_ok(scm_scene_get_factor(sc, fr, NULL, w, 4, NULL));
    assert_near(w[3], 0.5, 1e-12);
    assert_near(w[0], 0.5, 1e-12);
    expect_ok(scm_scene_get_factor(sc, fc, NULL, w, 3, NULL)); /* chain back near c0 */
    assert_near(w[0], 0.5, 1e-12);
    {
        scm_error err;
        scm_complex *tri = make_complex("a b c", "a b c");
        size_t ft;
        const char *path[] = {"a", "b", "c", "a"};
        expect_ok(scm_scene_add_factor(sc, "tri", tri, &ft, NULL));
        expect_error(&err, scm_scene_add_oscillator(sc, ft, NULL, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "neither a ring nor a chain");
        d.path = path; /* round the triangle's edges */
        d.n_path = 4;
        expect_ok(scm_scene_add_oscillator(sc, ft, &d, NULL, NULL));
        d.period = -1;
        expect_error(&err, scm_scene_add_oscillator(sc, ft, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "period");
        scm_complex_destroy(tri);
    }
    scm_complex_destroy(ring);
    scm_complex_destroy(chain);
    scm_scene_destroy(sc);
}

/* The trapeze guy, reduced: a ring of 8 (rotation about the bar) x a chain
 * of 5 (how far the feet hang); the feet tug point is the model's. */
static void trapeze(const size_t *s, double *xy)
{
    double a = M_PI / 2 + 2 * M_PI * (double)s[0] / 8, r = 40 + 10 * (double)s[1];
    xy[0] = r * cos(a);
    xy[1] = r * sin(a); /* y down: at s0 = 0 the feet hang below the bar */
}

static void open_trapeze(scm_scene **sc, size_t *model, size_t *point)
{
    scm_complex *ring = make_complex("a0 a1 a2 a3 a4 a5 a6 a7",
                                     "a0 a1|a1 a2|a2 a3|a3 a4|a4 a5|a5 a6|a6 a7|a7 a0");
    scm_complex *reach = make_complex("d0 d1 d2 d3 d4", "d0 d1|d1 d2|d2 d3|d3 d4");
    const char *factors[] = {"turn", "reach"};
    expect_ok(scm_scene_create(NULL, sc, NULL));
    expect_ok(scm_scene_add_factor(*sc, "turn", ring, NULL, NULL));
    expect_ok(scm_scene_add_factor(*sc, "reach", reach, NULL, NULL));
    scm_complex_destroy(ring);
    scm_complex_destroy(reach);
    *model = add_dot_model(*sc, "guy", factors, 2, trapeze, point);
}

static double energy(const scm_scene *sc, size_t ms, const double *anchor)
{
    double p[2], v[2];
    scm_mass_spring_def d = scm_mass_spring_default_def();
    expect_ok(scm_scene_get_mass(sc, ms, p, v, NULL));
    return 0.5 * d.mass * (v[0] * v[0] + v[1] * v[1]) +
           0.5 * d.stiffness * ((p[0] - anchor[0]) * (p[0] - anchor[0]) +
                                (p[1] - anchor[1]) * (p[1] - anchor[1]));
}

static void mass_spring_decays_and_follows(void **unused)
{
    scm_scene *sc;
    size_t model, point, ms;
    double anchor[2], e0, e, feet[2];
    int i;
    (void)unused;
    open_trapeze(&sc, &model, &point);
    expect_ok(scm_scene_add_mass_spring(sc, point, NULL, &ms, NULL));
    /* Pull the anchor aside: the feet swing toward it. */
    anchor[0] = 30;
    anchor[1] = 45;
    expect_ok(scm_scene_set_anchor(sc, ms, anchor[0], anchor[1], NULL));
    for (i = 0; i < 60; i++)
        expect_ok(scm_scene_step(sc, 1.0 / 60, NULL));
    expect_ok(scm_scene_tug_point_position(sc, point, feet, NULL));
    assert_true(feet[0] > 10); /* the body turned toward the pull */
    /* Without further input the energy only goes down. */
    e0 = energy(sc, ms, anchor);
    for (i = 0; i < 600; i++) {
        expect_ok(scm_scene_step(sc, 1.0 / 60, NULL));
        e = energy(sc, ms, anchor);
        assert_true(e <= e0 * (1 + 1e-9) + 1e-9);
        e0 = e;
    }
    assert_true(e < 1.0); /* near rest */
    /* The trapeze moves (placement and anchor together): the guy follows. */
    for (i = 0; i < 240; i++) {
        double x = 2.0 * i;
        expect_ok(scm_scene_set_placement(sc, model, x, 0, 0, NULL));
        expect_ok(scm_scene_set_anchor(sc, ms, x, 45, NULL));
        expect_ok(scm_scene_step(sc, 1.0 / 60, NULL));
    }
    for (i = 0; i < 600; i++)
        expect_ok(scm_scene_step(sc, 1.0 / 60, NULL));
    expect_ok(scm_scene_tug_point_position(sc, point, feet, NULL));
    assert_near(feet[0], 478, 2.0 / 478); /* hanging under the bar again */
    {
        scm_error err;
        scm_mass_spring_def d = scm_mass_spring_default_def();
        d.mass = 0;
        expect_error(&err, scm_scene_add_mass_spring(sc, point, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "mass 0");
        expect_error(&err, scm_scene_set_anchor(sc, ms, NAN, 0, &err), SCM_ERR_NOT_FINITE,
                     "anchor");
    }
    scm_scene_destroy(sc);
}

/* A squash - neutral - stretch chain drives a ball's shape: height scale
 * 0.6 squashed, 1 neutral, 1.4 stretched; the block's only by a little. */
static void ball(const size_t *s, double *xy)
{
    xy[0] = 0;
    xy[1] = s[0] == 0 ? 0.6 : (s[0] == 1 ? 1.0 : 1.4);
}
static void block(const size_t *s, double *xy)
{
    xy[0] = 0;
    xy[1] = s[0] == 0 ? 0.95 : (s[0] == 1 ? 1.0 : 1.05);
}

static void squash_and_stretch(void **unused)
{
    vertex_fn shapes[] = {ball, block};
    int which;
    (void)unused;
    for (which = 0; which < 2; which++) {
        scm_scene *sc = NULL;
        scm_complex *c = make_complex("squash neutral stretch", "squash neutral|neutral stretch");
        scm_squash_def d = scm_squash_default_def();
        const char *factors[] = {"shape"};
        size_t model, point, f;
        double xy[2], placement[3], peak_stretch = 1, least = 1;
        int i, impacts = 0, oriented = 0;
        expect_ok(scm_scene_create(NULL, &sc, NULL));
        expect_ok(scm_scene_add_factor(sc, "shape", c, &f, NULL));
        scm_complex_destroy(c);
        model = add_dot_model(sc, "thing", factors, 1, shapes[which], &point);
        d.ballistic = 1;
        d.ground = 300;
        d.velocity[0] = 50;
        expect_ok(scm_scene_add_squash_stretch(sc, model, f, &d, NULL, NULL));
        for (i = 0; i < 240; i++) {
            double before = least, was[3];
            expect_ok(scm_scene_get_placement(sc, model, was, NULL));
            expect_ok(scm_scene_step(sc, 1.0 / 60, NULL));
            expect_ok(scm_scene_get_placement(sc, model, placement, NULL));
            if (placement[2] != 0) { /* in flight: the y axis along the motion */
                double dx = placement[0] - was[0], dy = placement[1] - was[1];
                double along = atan2(dy, dx) - M_PI / 2 - placement[2];
                along = fabs(atan2(sin(along), cos(along)));
                if (along > 0.2)
                    fail_msg("step %d: turned %g rad away from the flight", i, along);
                oriented++;
            }
            model_xy(sc, model, xy);
            peak_stretch = xy[1] > peak_stretch ? xy[1] : peak_stretch;
            least = xy[1] < least ? xy[1] : least;
            if (least < before)
                impacts++;
        }
        expect_ok(scm_scene_get_placement(sc, model, placement, NULL));
        assert_true(placement[1] <= 300); /* never through the ground */
        {
            size_t stretched = 2;
            double full[2];
            shapes[which](&stretched, full);
            assert_true(peak_stretch > 1.0 + 0.5 * (full[1] - 1)); /* stretched in flight */
        }
        assert_true(least < 1.0);         /* squashed at an impact */
        assert_true(impacts > 0);
        assert_true(oriented > 100);      /* most steps are in flight */
        scm_scene_destroy(sc);
    }
}

/* A ballistic ball dropped with restitution below 1 bounces lower and
 * lower, then rests on the ground neutral: gravity pulling it into the
 * ground every substep at rest is not an impact (it stayed squashed for
 * good before, which an unattended player showed for hours). */
static void a_ball_at_rest_is_not_squashed(void **unused)
{
    scm_scene *sc = NULL;
    scm_complex *c = make_complex("squash neutral stretch", "squash neutral|neutral stretch");
    scm_squash_def d = scm_squash_default_def();
    const char *factors[] = {"shape"};
    size_t model, point, f;
    double w[3], placement[3];
    int i, squashed_early = 0;
    (void)unused;
    expect_ok(scm_scene_create(NULL, &sc, NULL));
    expect_ok(scm_scene_add_factor(sc, "shape", c, &f, NULL));
    scm_complex_destroy(c);
    model = add_dot_model(sc, "ball", factors, 1, ball, &point);
    d.ballistic = 1;
    d.ground = 300;
    d.restitution = 0.8;
    expect_ok(scm_scene_add_squash_stretch(sc, model, f, &d, NULL, NULL));
    for (i = 0; i < 60 * 30; i++) {
        expect_ok(scm_scene_step(sc, 1.0 / 60, NULL));
        expect_ok(scm_scene_get_factor(sc, f, NULL, w, 3, NULL));
        if (i < 120 && w[0] > 0.5)
            squashed_early = 1; /* its first bounces still squash it */
    }
    assert_true(squashed_early);
    expect_ok(scm_scene_get_factor(sc, f, NULL, w, 3, NULL));
    expect_ok(scm_scene_get_placement(sc, model, placement, NULL));
    assert_near(placement[1], 300, 1e-9); /* on the ground */
    assert_true(w[0] == 0 && w[2] == 0);  /* neither squashed nor stretched */
    scm_scene_destroy(sc);
}

/* Squash and stretch on a flight the host moves (not ballistic): the ball
 * falls (y grows down) to the ground line and rises again. It stretches
 * while it falls fast, is squashed at the turn, and eases back to neutral
 * over impact_time. */
static void squash_follows_a_host_moved_flight(void **unused)
{
    scm_scene *sc = NULL;
    scm_complex *c = make_complex("squash neutral stretch", "squash neutral|neutral stretch");
    scm_squash_def d = scm_squash_default_def();
    const char *factors[] = {"shape"};
    size_t model, point, f, i, b;
    double w[3], most_stretch = 0, squash_at_turn = 0, placement[3];
    const double dt = 1.0 / 60;
    (void)unused;
    expect_ok(scm_scene_create(NULL, &sc, NULL));
    expect_ok(scm_scene_add_factor(sc, "shape", c, &f, NULL));
    scm_complex_destroy(c);
    model = add_dot_model(sc, "ball", factors, 1, ball, &point);
    d.ground = 100;
    d.full_speed = 300;
    d.impact_time = 0.25;
    expect_ok(scm_scene_add_squash_stretch(sc, model, f, &d, &b, NULL));
    /* 30 steps down at 300 units/s to y = 100, then up at 150 units/s. */
    for (i = 1; i <= 60; i++) {
        double y = i <= 30 ? 300 * dt * (double)i : 100 - 150 * dt * (double)(i - 30);
        expect_ok(scm_scene_set_placement(sc, model, 10, y, 0, NULL));
        expect_ok(scm_scene_step(sc, dt, NULL));
        expect_ok(scm_scene_get_factor(sc, f, NULL, w, 3, NULL));
        assert_near(w[0] + w[1] + w[2], 1, 1e-12);
        if (i < 30)
            most_stretch = w[2] > most_stretch ? w[2] : most_stretch;
        if (i == 31) { /* the first step up: the turn at the ground */
            squash_at_turn = w[0];
            expect_ok(scm_scene_get_placement(sc, model, placement, NULL));
            assert_near(placement[2], 0, 1e-12); /* flat against the ground */
        }
        if (i == 31 + 15) /* past impact_time: no squash left */
            assert_near(w[0], 0, 1e-12);
    }
    assert_near(most_stretch, 1, 1e-9); /* falling at full speed */
    assert_true(squash_at_turn > 0.9);
    /* Rising at half the full speed: half stretched, the y axis up. */
    expect_ok(scm_scene_get_factor(sc, f, NULL, w, 3, NULL));
    assert_near(w[2], 0.5, 1e-9);
    expect_ok(scm_scene_get_placement(sc, model, placement, NULL));
    assert_near(fabs(placement[2]), M_PI, 1e-9);
    scm_scene_destroy(sc);
}

/* A mass-spring switched off and on again starts from where its tug point
 * is then, at rest, rather than from where the mass was left. */
static void mass_spring_reenabled_starts_at_rest(void **unused)
{
    scm_scene *sc;
    size_t model, point, ms, i;
    double p[2], v[2], feet[2];
    (void)unused;
    open_trapeze(&sc, &model, &point);
    expect_ok(scm_scene_add_mass_spring(sc, point, NULL, &ms, NULL));
    expect_ok(scm_scene_set_anchor(sc, ms, 30, 45, NULL));
    for (i = 0; i < 20; i++)
        expect_ok(scm_scene_step(sc, 1.0 / 60, NULL));
    expect_ok(scm_scene_enable_behavior(sc, ms, 0, NULL));
    expect_ok(scm_scene_set_factor_weights(sc, 0, (const double[]){1, 0, 0, 0, 0, 0, 0, 0},
                                           8, NULL));
    expect_ok(scm_scene_enable_behavior(sc, ms, 1, NULL));
    expect_ok(scm_scene_get_mass(sc, ms, p, v, NULL));
    expect_ok(scm_scene_tug_point_position(sc, point, feet, NULL));
    assert_near(p[0], feet[0], 1e-12);
    assert_near(p[1], feet[1], 1e-12);
    assert_near(v[0], 0, 1e-12);
    assert_near(v[1], 0, 1e-12);
    scm_scene_destroy(sc);
}

/* A parameter past what the integration holds is refused by name, and
 * only the bad one is named (the mass is not blamed for a bad stiffness). */
static void behaviour_bounds_name_the_bad_value(void **unused)
{
    scm_scene *sc;
    size_t model, point;
    scm_error err;
    scm_mass_spring_def d;
    scm_oscillator_def o = scm_oscillator_default_def();
    (void)unused;
    open_trapeze(&sc, &model, &point);
    d = scm_mass_spring_default_def();
    d.stiffness = -30;
    expect_error(&err, scm_scene_add_mass_spring(sc, point, &d, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "stiffness -30 is not in [0, 1e+09]");
    assert_null(strstr(err.message, "mass 1"));
    d = scm_mass_spring_default_def();
    d.mass = 1e-300; /* valid one by one before, unstable together */
    d.stiffness = 1e300;
    expect_error(&err, scm_scene_add_mass_spring(sc, point, &d, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "mass 1e-300 is not in [1e-09, 1e+09]");
    d.mass = 1e-3;
    d.stiffness = 1e6; /* each fine, together too stiff for 1/240 s */
    expect_error(&err, scm_scene_add_mass_spring(sc, point, &d, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "stiffness 1e+06 is too stiff for mass 0.001");
    d = scm_mass_spring_default_def();
    d.mass = 1e-3;
    d.damping = 10;
    expect_error(&err, scm_scene_add_mass_spring(sc, point, &d, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "damping 10 plus viscosity 0.5 is too much");
    o.period = 1e-300;
    expect_error(&err, scm_scene_add_oscillator(sc, 0, &o, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "period 1e-300 is not in [0.001, 1e+09]");
    assert_int_equal(scm_scene_behavior_count(sc), 0);
    scm_scene_destroy(sc);
}

/* An anchor thrown to 1e308 sends the mass's state past what doubles hold:
 * the behaviour stops itself and says why, and the scene steps on (a kiosk
 * keeps running); turned on again it runs, and the fault is gone. */
static void a_runaway_behaviour_stops_itself(void **unused)
{
    scm_scene *sc;
    size_t model, point, ms, i;
    double feet[2], p[2];
    const char *why;
    (void)unused;
    open_trapeze(&sc, &model, &point);
    expect_ok(scm_scene_add_mass_spring(sc, point, NULL, &ms, NULL));
    assert_null(scm_scene_behavior_fault(sc, ms));
    expect_ok(scm_scene_step(sc, 1.0 / 30, NULL));
    expect_ok(scm_scene_tug_point_position(sc, point, feet, NULL));
    expect_ok(scm_scene_set_anchor(sc, ms, 1e308, -1e308, NULL));
    for (i = 0; i < 30; i++)
        expect_ok(scm_scene_step(sc, 1.0 / 30, NULL));
    why = scm_scene_behavior_fault(sc, ms);
    assert_non_null(why);
    assert_non_null(strstr(why, "mass-spring stopped at"));
    assert_non_null(strstr(why, "non-finite"));
    expect_ok(scm_scene_get_mass(sc, ms, p, NULL, NULL));
    assert_true(isfinite(p[0]) && isfinite(p[1])); /* where it was, not inf */
    expect_ok(scm_scene_tug_point_position(sc, point, feet, NULL));
    assert_true(isfinite(feet[0]) && isfinite(feet[1]));
    assert_null(scm_scene_behavior_fault(sc, 7));
    assert_null(scm_scene_behavior_fault(NULL, 0));
    expect_ok(scm_scene_set_anchor(sc, ms, 30, 45, NULL));
    expect_ok(scm_scene_enable_behavior(sc, ms, 1, NULL));
    assert_null(scm_scene_behavior_fault(sc, ms));
    for (i = 0; i < 30; i++)
        expect_ok(scm_scene_step(sc, 1.0 / 30, NULL));
    assert_null(scm_scene_behavior_fault(sc, ms));
    scm_scene_destroy(sc);
}

/* Every refusal of the behaviour constructors names what is wrong and adds
 * nothing. */
static void behaviour_refusals(void **unused)
{
    scm_scene *sc;
    scm_error err;
    size_t model, point, f_tri, f_chain, osc;
    scm_complex *tri = make_complex("a b c", "a b c");
    scm_complex *chain = make_complex("squash neutral stretch", "squash neutral|neutral stretch");
    scm_complex *star = make_complex("hub x y z", "hub x|hub y|hub z");
    scm_complex *gap = make_complex("squash neutral stretch", "squash neutral|squash stretch");
    (void)unused;
    /* A scene with factors of every shape, and one model. */
    expect_ok(scm_scene_create(NULL, &sc, NULL));
    expect_ok(scm_scene_add_factor(sc, "tri", tri, &f_tri, NULL));
    expect_ok(scm_scene_add_factor(sc, "shape", chain, &f_chain, NULL));
    expect_ok(scm_scene_add_factor(sc, "star", star, NULL, NULL));
    expect_ok(scm_scene_add_factor(sc, "gap", gap, NULL, NULL));
    {
        const char *factors[] = {"shape"};
        model = add_dot_model(sc, "ball", factors, 1, ball, &point);
    }
    {
        scm_oscillator_def d = scm_oscillator_default_def();
        const char *far[] = {"a", "b", "c", "a", "b"}, *same[] = {"a", "a"};
        const char *unknown[] = {"a", "q"}, *open[] = {"squash", "neutral", "stretch"};
        expect_error(&err, scm_scene_add_oscillator(sc, 9, NULL, NULL, &err),
                     SCM_ERR_OUT_OF_RANGE, "scm_scene_add_oscillator", "factor 9");
        d.period = 0;
        expect_error(&err, scm_scene_add_oscillator(sc, f_tri, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "period 0");
        d = scm_oscillator_default_def();
        d.phase = NAN;
        expect_error(&err, scm_scene_add_oscillator(sc, f_tri, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "phase");
        d = scm_oscillator_default_def();
        expect_error(&err, scm_scene_add_oscillator(sc, 2, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "'star' is neither a ring nor a chain");
        d.path = far;
        d.n_path = 5;
        expect_error(&err, scm_scene_add_oscillator(sc, f_tri, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "a path of 5 symbols (2 to 4)");
        d.path = same;
        d.n_path = 2;
        expect_error(&err, scm_scene_add_oscillator(sc, f_tri, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "path symbols 0 and 1 share no simplex");
        d.path = unknown;
        expect_error(&err, scm_scene_add_oscillator(sc, f_tri, &d, NULL, &err),
                     SCM_ERR_UNKNOWN_NAME, "scm_scene_add_oscillator", "'q'");
        d.path = open; /* round a chain whose ends share no simplex */
        d.n_path = 3;
        d.ping_pong = 0;
        expect_error(&err, scm_scene_add_oscillator(sc, f_chain, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "ends share no simplex");
        assert_int_equal(scm_scene_behavior_count(sc), 0);
        /* Round a path over the triangle: its ends share the triangle. */
        d.path = far;
        d.n_path = 3;
        expect_ok(scm_scene_add_oscillator(sc, f_tri, &d, &osc, NULL));
        assert_int_equal(osc, 0);
    }
    {
        scm_mass_spring_def d = scm_mass_spring_default_def();
        expect_error(&err, scm_scene_add_mass_spring(sc, 5, NULL, NULL, &err),
                     SCM_ERR_OUT_OF_RANGE, "tug point 5");
        d.substep = 0.5;
        expect_error(&err, scm_scene_add_mass_spring(sc, point, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "scm_scene_add_mass_spring");
        d = scm_mass_spring_default_def();
        d.anchor_given = 1;
        d.anchor[1] = INFINITY;
        expect_error(&err, scm_scene_add_mass_spring(sc, point, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "scm_scene_add_mass_spring");
        d = scm_mass_spring_default_def();
        d.anchor_point = 7;
        expect_error(&err, scm_scene_add_mass_spring(sc, point, &d, NULL, &err),
                     SCM_ERR_OUT_OF_RANGE, "7");
        d.anchor_point = point; /* its own point cannot anchor it */
        expect_error(&err, scm_scene_add_mass_spring(sc, point, &d, NULL, &err),
                     SCM_ERR_OUT_OF_RANGE, "not another scene tug point");
        /* Mass-spring calls on a behaviour of another kind. */
        expect_error(&err, scm_scene_set_anchor(sc, osc, 0, 0, &err),
                     SCM_ERR_INVALID_ARGUMENT, "behaviour 0 is not a mass-spring");
        expect_error(&err, scm_scene_get_mass(sc, osc, NULL, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "behaviour 0 is not a mass-spring");
        expect_error(&err, scm_scene_get_mass(sc, 4, NULL, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "behaviour 4 is not a mass-spring");
    }
    {
        scm_squash_def d = scm_squash_default_def();
        expect_error(&err, scm_scene_add_squash_stretch(sc, 3, f_chain, NULL, NULL, &err),
                     SCM_ERR_OUT_OF_RANGE, "model 3");
        expect_error(&err, scm_scene_add_squash_stretch(sc, model, 8, NULL, NULL, &err),
                     SCM_ERR_OUT_OF_RANGE, "factor 8");
        d.restitution = 1.5;
        expect_error(&err, scm_scene_add_squash_stretch(sc, model, f_chain, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "scm_scene_add_squash_stretch");
        d = scm_squash_default_def();
        d.velocity[0] = NAN;
        expect_error(&err, scm_scene_add_squash_stretch(sc, model, f_chain, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "scm_scene_add_squash_stretch");
        d = scm_squash_default_def();
        expect_error(&err, scm_scene_add_squash_stretch(sc, model, f_tri, &d, NULL, &err),
                     SCM_ERR_UNKNOWN_NAME, "'tri' lacks the squash, neutral or stretch");
        expect_error(&err, scm_scene_add_squash_stretch(sc, model, 3, &d, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "'gap': neutral and");
        d.ground_point = 11;
        expect_error(&err, scm_scene_add_squash_stretch(sc, model, f_chain, &d, NULL, &err),
                     SCM_ERR_OUT_OF_RANGE, "ground_point 11");
        assert_int_equal(scm_scene_behavior_count(sc), 1);
    }
    scm_complex_destroy(tri);
    scm_complex_destroy(chain);
    scm_complex_destroy(star);
    scm_complex_destroy(gap);
    scm_scene_destroy(sc);
}

static void hybrid_driving_and_tugging(void **unused)
{
    /* The sun is driven by an oscillator; the user drags the shadow: the
     * castle (not driven) moves, the sun keeps the oscillator's state. */
    beach b;
    scm_oscillator_def d = scm_oscillator_default_def();
    double w_osc[3], w_after[3], c_before[2], c_after[2];
    int i;
    (void)unused;
    beach_open(&b);
    d.period = 10;
    expect_ok(scm_scene_add_oscillator(b.sc, 0, &d, NULL, NULL));
    expect_ok(scm_scene_step(b.sc, 1.0, NULL));
    expect_ok(scm_scene_get_factor(b.sc, 1, NULL, c_before, 2, NULL));
    for (i = 0; i < 10; i++) {
        double goal[2] = {160, 120};
        expect_ok(scm_scene_request_tug(b.sc, b.shadow_p, goal, NULL));
        expect_ok(scm_scene_step(b.sc, 0.1, NULL));
    }
    expect_ok(scm_scene_get_factor(b.sc, 0, NULL, w_after, 3, NULL));
    expect_ok(scm_scene_get_factor(b.sc, 1, NULL, c_after, 2, NULL));
    /* What the oscillator alone gives at t = 2: a fifth of the way round. */
    {
        beach ref;
        beach_open(&ref);
        expect_ok(scm_scene_add_oscillator(ref.sc, 0, &d, NULL, NULL));
        expect_ok(scm_scene_step(ref.sc, 1.0, NULL));
        for (i = 0; i < 10; i++)
            expect_ok(scm_scene_step(ref.sc, 0.1, NULL));
        expect_ok(scm_scene_get_factor(ref.sc, 0, NULL, w_osc, 3, NULL));
        scm_scene_destroy(ref.sc);
    }
    assert_memory_equal(w_after, w_osc, sizeof w_osc); /* the tug never moved it */
    assert_true(c_after[1] != c_before[1]);             /* the castle did */
    scm_scene_destroy(b.sc);
}

static void determinism(void **unused)
{
    /* The same inputs twice: bit-identical factors and masses. */
    double out[2][7];
    int run;
    (void)unused;
    for (run = 0; run < 2; run++) {
        scm_scene *sc;
        size_t model, point, ms;
        int i;
        open_trapeze(&sc, &model, &point);
        expect_ok(scm_scene_add_mass_spring(sc, point, NULL, &ms, NULL));
        for (i = 0; i < 300; i++) {
            expect_ok(scm_scene_set_anchor(sc, ms, 40 * sin(i * 0.05), 45, NULL));
            expect_ok(scm_scene_step(sc, 1.0 / 60, NULL));
        }
        {
            double w[8], r[5], p[2];
            expect_ok(scm_scene_get_factor(sc, 0, NULL, w, 8, NULL));
            expect_ok(scm_scene_get_factor(sc, 1, NULL, r, 5, NULL));
            expect_ok(scm_scene_get_mass(sc, ms, p, NULL, NULL));
            out[run][0] = w[0] + 2 * w[1] + 3 * w[2] + 5 * w[5];
            memcpy(out[run] + 1, r, 4 * sizeof(double));
            memcpy(out[run] + 5, p, 2 * sizeof(double));
        }
        scm_scene_destroy(sc);
    }
    assert_memory_equal(out[0], out[1], sizeof out[0]);
}

static void errors(void **unused)
{
    beach b;
    scm_error err;
    scm_model *m = NULL;
    scm_space *sp = NULL;
    scm_complex *other = make_complex("e n w", "e n|n w");
    const char *wrong[] = {"nope"}, *sunf[] = {"sun"};
    const double goal[] = {0, 0};
    (void)unused;
    beach_open(&b);
    expect_ok(scm_space_create(NULL, 1, &other, NULL, &sp, NULL));
    expect_ok(scm_model_create(NULL, sp, 2, xy_names, &m, NULL));
    expect_error(&err, scm_scene_add_model(b.sc, "m", m, wrong, 1, NULL, NULL, &err),
                 SCM_ERR_UNKNOWN_NAME, "'nope'");
    expect_error(&err, scm_scene_add_model(b.sc, "m", m, sunf, 1, NULL, NULL, &err),
                 SCM_ERR_MISMATCH, "differ");
    expect_error(&err, scm_scene_add_model(b.sc, "m", m, sunf, 2, NULL, NULL, &err),
                 SCM_ERR_SIZE, "1 factors");
    expect_error(&err, scm_scene_add_factor(b.sc, "late", other, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "before models");
    expect_error(&err, scm_scene_tug(b.sc, 9, goal, NULL, 0, NULL, NULL, &err),
                 SCM_ERR_OUT_OF_RANGE, "tug point 9");
    {
        /* Refused in the name of the function called, not of the tugger
         * inside it (once "scm_tugger_tug: goal[0] is nan"). */
        const double nan_goal[] = {NAN, 0}, inf_goal[] = {0, INFINITY};
        scm_tug_options o = scm_tug_default_options();
        expect_error(&err, scm_scene_tug(b.sc, 0, nan_goal, NULL, 0, NULL, NULL, &err),
                     SCM_ERR_NOT_FINITE, "goal[0] is ");
        assert_non_null(strstr(err.message, "nan")); /* "nan" or "-nan" */
        assert_ptr_equal(strstr(err.message, "scm_scene_tug: goal[0] is "), err.message);
        expect_error(&err, scm_scene_tug(b.sc, 0, inf_goal, NULL, 0, NULL, NULL, &err),
                     SCM_ERR_NOT_FINITE, "goal[1] is inf");
        assert_ptr_equal(strstr(err.message, "scm_scene_tug: "), err.message);
        o.tolerance = -1;
        expect_error(&err, scm_scene_tug(b.sc, 0, goal, NULL, 0, &o, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "tolerance -1");
        assert_ptr_equal(strstr(err.message, "scm_scene_tug: "), err.message);
    }
    expect_error(&err, scm_scene_step(b.sc, 0, &err), SCM_ERR_INVALID_ARGUMENT, "dt 0");
    expect_error(&err, scm_scene_step(b.sc, NAN, &err), SCM_ERR_INVALID_ARGUMENT, "dt");
    expect_error(&err, scm_scene_set_placement(b.sc, 0, INFINITY, 0, 0, &err),
                 SCM_ERR_NOT_FINITE, "'sun'");
    expect_error(&err, scm_scene_add_tug_point(b.sc, "sun-dot", 0, 0, NULL, 0, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "already has a tug point named 'sun-dot'");
    expect_error(&err, scm_scene_model_index(b.sc, "moon", NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "NULL");
    {
        size_t idx;
        expect_error(&err, scm_scene_model_index(b.sc, "moon", &idx, &err),
                     SCM_ERR_UNKNOWN_NAME, "'moon'");
    }
    {
        scm_clip *clip = NULL;
        scm_complex *c = make_complex("a b", "a b");
        const double w[] = {1, 0};
        size_t t;
        expect_ok(scm_clip_create(NULL, &clip, NULL));
        expect_ok(scm_clip_add_track(clip, "t", c, &t, NULL));
        expect_ok(scm_clip_add_key(clip, t, 1.0, 0, w, 2, NULL));
        expect_error(&err, scm_clip_add_key(clip, t, 1.0, 0, w, 2, &err),
                     SCM_ERR_INVALID_ARGUMENT, "not after");
        expect_error(&err, scm_clip_add_key(clip, t, 2.0, 0, w, 1, &err), SCM_ERR_SIZE,
                     "2 symbols");
        expect_error(&err, scm_clip_add_track(clip, "t", c, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "already has a track named 't'");
        expect_error(&err, scm_scene_record(b.sc, clip, &err), SCM_ERR_INVALID_ARGUMENT,
                     "must be empty");
        expect_error(&err, scm_scene_play_clip(b.sc, clip, NULL, NULL, 0, 0, NULL, &err),
                     SCM_ERR_UNKNOWN_NAME, "track 't'");
        scm_complex_destroy(c);
        scm_clip_destroy(clip);
    }
    scm_model_destroy(m);
    scm_space_destroy(sp);
    scm_complex_destroy(other);
    scm_scene_destroy(b.sc);
}

/* A function that makes its parts with other public functions refuses in
 * its own name when one of them fails (here: out of memory at each
 * allocation in turn), not in the part's ("scm_state_create: ..."). */
static void inner_refusals_in_the_callers_name(void **unused)
{
    scm_complex *c = make_complex("a b c", "a b|b c");
    scm_space *sp = NULL;
    scm_model *m = NULL;
    long k;
    size_t refused = 0;
    (void)unused;
    expect_ok(scm_space_create(NULL, 1, &c, NULL, &sp, NULL));
    expect_ok(scm_model_create(NULL, sp, 2, xy_names, &m, NULL));
    for (k = 0; k < 64; k++) {
        test_allocator ta;
        scm_scene_def sdef = scm_scene_default_def();
        scm_instance_def idef = scm_instance_default_def();
        scm_scene *sc = NULL;
        scm_instance *inst = NULL;
        scm_error err;
        scm_status st;
        test_allocator_init(&ta, k);
        sdef.allocator = &ta.hooks;
        st = scm_scene_create(&sdef, &sc, &err);
        if (st != SCM_OK) {
            assert_int_equal(st, SCM_ERR_NO_MEMORY);
            assert_ptr_equal(strstr(err.message, "scm_scene_create: "), err.message);
            refused++;
        }
        scm_scene_destroy(sc);
        test_allocator_init(&ta, k);
        idef.allocator = &ta.hooks;
        st = scm_instance_create(&idef, m, &inst, &err);
        if (st != SCM_OK) {
            assert_int_equal(st, SCM_ERR_NO_MEMORY);
            assert_ptr_equal(strstr(err.message, "scm_instance_create: "), err.message);
            refused++;
        }
        scm_instance_destroy(inst);
    }
    assert_true(refused > 4); /* both reached their parts' allocations */
    scm_model_destroy(m);
    scm_space_destroy(sp);
    scm_complex_destroy(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(factor_synchronisation),
        cmocka_unit_test(clip_travels_along_the_complex),
        cmocka_unit_test(clip_keys_in_one_simplex_interpolate),
        cmocka_unit_test(clip_queries_and_refusals),
        cmocka_unit_test(one_clip_two_unrelated_models),
        cmocka_unit_test(record_and_replay),
        cmocka_unit_test(pausing_clips_and_behaviours),
        cmocka_unit_test(oscillator_goes_round_and_back),
        cmocka_unit_test(mass_spring_decays_and_follows),
        cmocka_unit_test(squash_and_stretch),
        cmocka_unit_test(squash_follows_a_host_moved_flight),
        cmocka_unit_test(mass_spring_reenabled_starts_at_rest),
        cmocka_unit_test(behaviour_refusals),
        cmocka_unit_test(behaviour_bounds_name_the_bad_value),
        cmocka_unit_test(a_ball_at_rest_is_not_squashed),
        cmocka_unit_test(a_runaway_behaviour_stops_itself),
        cmocka_unit_test(hybrid_driving_and_tugging),
        cmocka_unit_test(determinism),
        cmocka_unit_test(errors),
        cmocka_unit_test(inner_refusals_in_the_callers_name),
    };
    return cmocka_run_group_tests_name("scene", tests, NULL, NULL);
}
