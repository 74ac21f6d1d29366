/* test_mesh.c: display lists as triangle meshes (scm_mesh.h).
 *
 * The reference is the cairo backend: every sample's mesh, rasterised by
 * cairo one triangle at a time (Gouraud where vertex colours differ), must
 * give the pixels scm_cairo_draw gives for the same list through the same
 * view, both without anti-aliasing, up to a budget of pixels along the
 * outlines (where the two flatten curves differently by less than their
 * tolerances). Then the parts on their own: Wang's bound on flattening
 * measured against the exact curves, fill rules on holes and
 * self-intersections, joins, caps and dashes against cairo, layers, the
 * transform, steady frames allocating nothing, and every error. Set
 * SCM_MESH_DUMP=DIR to write each comparison's two pictures as PNGs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "mesh.h"
#include "support.h"
#if SCM_HAS_CAIRO
#include "scm_cairo.h"
#endif

static const char *examples;

/* ---- pictures made for the test ------------------------------------------ */

/* A display list of the given graphic items (the "items" of a scene
 * file's graphic), through a one-vertex model. */
static scm_display_list *list_of(const char *items)
{
    static const char head[] =
        "{\"format\": \"scm-scene\", \"version\": 1, \"factors\": [{\"name\": \"F\", "
        "\"symbols\": [\"a\"], \"simplices\": [[\"a\"]]}], \"models\": [{\"name\": \"m\", "
        "\"factors\": [\"F\"], \"parameters\": [\"x\"], \"vertices\": [[0]], \"graphic\": "
        "{\"items\": [";
    size_t n = strlen(head) + strlen(items) + 16;
    char *text = malloc(n);
    scm_file *f;
    scm_display_list *list;
    scm_error err;
    snprintf(text, n, "%s%s]}}]}", head, items);
    if (scm_file_load_buffer(NULL, text, strlen(text), "test", &f, &err) != SCM_OK)
        fail_msg("%s", err.message);
    free(text);
    expect_ok(scm_display_list_create(NULL, &list, NULL));
    expect_ok(scm_scene_render(scm_file_scene(f), list, NULL));
    scm_file_destroy(f);
    return list;
}

#if SCM_HAS_CAIRO && SCM_HAS_GLU
/* ---- the mesh through cairo ------------------------------------------- */

static void triangle(cairo_t *cr, const float *xy, const uint8_t *rgba, const uint32_t *t)
{
    const uint8_t *c0 = rgba + 4 * t[0], *c1 = rgba + 4 * t[1], *c2 = rgba + 4 * t[2];
    if (memcmp(c0, c1, 4) == 0 && memcmp(c0, c2, 4) == 0) {
        cairo_set_source_rgba(cr, c0[0] / 255.0, c0[1] / 255.0, c0[2] / 255.0, c0[3] / 255.0);
        cairo_move_to(cr, xy[2 * t[0]], xy[2 * t[0] + 1]);
        cairo_line_to(cr, xy[2 * t[1]], xy[2 * t[1] + 1]);
        cairo_line_to(cr, xy[2 * t[2]], xy[2 * t[2] + 1]);
        cairo_close_path(cr);
        cairo_fill(cr);
    } else {
        cairo_pattern_t *p = cairo_pattern_create_mesh();
        int k;
        cairo_mesh_pattern_begin_patch(p);
        cairo_mesh_pattern_move_to(p, xy[2 * t[0]], xy[2 * t[0] + 1]);
        cairo_mesh_pattern_line_to(p, xy[2 * t[1]], xy[2 * t[1] + 1]);
        cairo_mesh_pattern_line_to(p, xy[2 * t[2]], xy[2 * t[2] + 1]);
        for (k = 0; k < 3; k++) {
            const uint8_t *c = rgba + 4 * t[k];
            cairo_mesh_pattern_set_corner_color_rgba(p, (unsigned)k, c[0] / 255.0,
                                                     c[1] / 255.0, c[2] / 255.0, c[3] / 255.0);
        }
        cairo_mesh_pattern_end_patch(p);
        cairo_set_source(cr, p);
        cairo_move_to(cr, xy[2 * t[0]], xy[2 * t[0] + 1]);
        cairo_line_to(cr, xy[2 * t[1]], xy[2 * t[1] + 1]);
        cairo_line_to(cr, xy[2 * t[2]], xy[2 * t[2] + 1]);
        cairo_close_path(cr);
        cairo_fill(cr);
        cairo_pattern_destroy(p);
    }
}

/* Draws the mesh as a host would: batches in order, layers offscreen. */
static void draw_mesh(cairo_t *cr, const scm_mesh *m)
{
    const float *xy = scm_mesh_xy(m);
    const uint8_t *rgba = scm_mesh_rgba(m);
    const uint32_t *idx = scm_mesh_indices(m);
    size_t i, j;
    for (i = 0; i < scm_mesh_batch_count(m); i++) {
        scm_mesh_batch b = scm_mesh_batch_init();
        expect_ok(scm_mesh_batch_get(m, i, &b, NULL));
        if (b.kind == SCM_MESH_TRIANGLES) {
            for (j = 0; j < b.n_indices; j += 3) {
                const uint32_t *t = idx + b.first_index + j;
                assert_true(t[0] >= b.first_vertex && t[0] < b.first_vertex + b.n_vertices);
                assert_true(t[1] >= b.first_vertex && t[1] < b.first_vertex + b.n_vertices);
                assert_true(t[2] >= b.first_vertex && t[2] < b.first_vertex + b.n_vertices);
                triangle(cr, xy, rgba, t);
            }
        } else if (b.kind == SCM_MESH_LAYER_BEGIN && b.offscreen) {
            cairo_push_group(cr);
        } else if (b.kind == SCM_MESH_LAYER_END && b.offscreen) {
            cairo_pop_group_to_source(cr);
            cairo_paint_with_alpha(cr, b.opacity);
        }
    }
}

typedef struct picture {
    cairo_surface_t *surface;
    cairo_t *cr;
} picture;

static picture picture_open(int w, int h)
{
    picture p;
    p.surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    p.cr = cairo_create(p.surface);
    cairo_set_antialias(p.cr, CAIRO_ANTIALIAS_NONE);
    return p;
}

static void picture_close(picture *p)
{
    cairo_destroy(p->cr);
    cairo_surface_destroy(p->surface);
}

/* Pixels whose premultiplied channels differ by more than 64 of 255. */
static size_t pixels_apart(cairo_surface_t *a, cairo_surface_t *b)
{
    int w = cairo_image_surface_get_width(a), h = cairo_image_surface_get_height(a), x, y;
    int stride = cairo_image_surface_get_stride(a);
    const unsigned char *pa, *pb;
    size_t n = 0;
    cairo_surface_flush(a);
    cairo_surface_flush(b);
    pa = cairo_image_surface_get_data(a);
    pb = cairo_image_surface_get_data(b);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int k, far = 0;
            for (k = 0; k < 4; k++)
                far |= abs(pa[y * stride + 4 * x + k] - pb[y * stride + 4 * x + k]) > 64;
            n += (size_t)far;
        }
    return n;
}

/* Pixels the list covers at all (alpha > 0): the budget's scale. */
static size_t pixels_inked(cairo_surface_t *a)
{
    int w = cairo_image_surface_get_width(a), h = cairo_image_surface_get_height(a), x, y;
    int stride = cairo_image_surface_get_stride(a);
    const unsigned char *p = cairo_image_surface_get_data(a);
    size_t n = 0;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            n += p[y * stride + 4 * x + 3] > 0;
    return n;
}

static void dump(const char *name, const char *what, cairo_surface_t *s)
{
    const char *dir = getenv("SCM_MESH_DUMP");
    char path[1024];
    if (dir == NULL)
        return;
    snprintf(path, sizeof path, "%s/%s-%s.png", dir, name, what);
    cairo_surface_write_to_png(s, path);
}

/* Builds the list's mesh at w x h (fitted) and compares it with cairo:
 * returns the pixels apart; *inked: the reference's covered pixels. */
static size_t compare(const char *name, const scm_display_list *list, int w, int h,
                      double tolerance, scm_mesh_report *report, size_t *inked)
{
    picture ref = picture_open(w, h), got = picture_open(w, h);
    scm_mesh_options o = scm_mesh_default_options();
    scm_mesh *m;
    size_t apart;
    scm_mesh_report r = scm_mesh_report_init();
    assert_int_equal(r.struct_size, sizeof r); /* and nothing else set */
    assert_int_equal(r.n_vertices + r.n_triangles + r.n_batches + r.n_curves, 0);
    expect_ok(scm_display_list_fit(list, w, h, 8, o.transform, NULL));
    o.tolerance = tolerance;
    expect_ok(scm_mesh_create(NULL, &m, NULL));
    expect_ok(scm_mesh_build(m, list, &o, &r, NULL));
    assert_int_equal(r.n_vertices, scm_mesh_vertex_count(m));
    assert_int_equal(3 * r.n_triangles, scm_mesh_index_count(m));
    assert_int_equal(r.n_batches, scm_mesh_batch_count(m));
    assert_int_equal(r.n_limited, 0);
    cairo_matrix_t view;
    cairo_matrix_init(&view, o.transform[0], o.transform[1], o.transform[2], o.transform[3],
                      o.transform[4], o.transform[5]);
    cairo_set_matrix(ref.cr, &view);
    cairo_set_tolerance(ref.cr, tolerance);
    expect_ok(scm_cairo_draw(list, ref.cr, NULL));
    draw_mesh(got.cr, m);
    apart = pixels_apart(ref.surface, got.surface);
    *inked = pixels_inked(ref.surface);
    dump(name, "cairo", ref.surface);
    dump(name, "mesh", got.surface);
    if (report != NULL)
        *report = r;
    scm_mesh_destroy(m);
    picture_close(&ref);
    picture_close(&got);
    return apart;
}

/* ---- the samples --------------------------------------------------------- */

static void samples_match_cairo(void **state)
{
    static const char *names[] = {"fern.json",   "cartoon.json", "trapeze.json",
                                  "beach.json",  "bounce.json",  "walker.json",
                                  "wheel.json",  "arm.json",     "s1xs2.json"};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof names / sizeof *names; i++) {
        scm_file *f = load_example_file(examples, names[i]);
        scm_display_list *list;
        scm_mesh_report r;
        size_t inked, apart;
        expect_ok(scm_display_list_create(NULL, &list, NULL));
        expect_ok(scm_scene_render(scm_file_scene(f), list, NULL));
        apart = compare(names[i], list, 512, 512, 0.1, &r, &inked);
        printf("# %-13s %6zu triangles %6zu vertices %3zu batches %2zu layers: %zu of %zu "
               "inked pixels apart\n", names[i], r.n_triangles, r.n_vertices, r.n_batches,
               r.n_layers, apart, inked);
        assert_true(inked > 1000);
        assert_true(apart * 100 <= inked);
        scm_display_list_destroy(list);
        scm_file_destroy(f);
    }
}

/* items' mesh against cairo at 256 x 256: at most `budget` percent of the
 * inked pixels apart. */
static void check_against_cairo(const char *name, const char *items, double budget)
{
    scm_display_list *list = list_of(items);
    size_t inked, apart = compare(name, list, 256, 256, 0.1, NULL, &inked);
    printf("# %-24s %zu of %zu inked pixels apart\n", name, apart, inked);
    assert_true(inked > 100);
    assert_true((double)apart <= budget / 100 * (double)inked);
    scm_display_list_destroy(list);
}

#define SQUARE(x0, y0, x1, y1)                                                \
    "[" #x0 "," #y0 "], [" #x1 "," #y0 "], [" #x1 "," #y1 "], [" #x0 "," #y1 "]"

/* Holes and self-intersections by both rules. */
static void fill_rules(void **state)
{
    static const char *rules[] = {"nonzero", "evenodd"};
    char items[2048], name[64];
    int r;
    (void)state;
    for (r = 0; r < 2; r++) {
        /* two squares the same way round, and a pentagram */
        snprintf(items, sizeof items,
                 "{\"path\": {\"ops\": \"M L L L Z M L L L Z\", \"points\": [" SQUARE(0, 0, 100, 100)
                 ", " SQUARE(30, 30, 70, 70) "], \"fill\": [0.2, 0.4, 0.8, 1], \"fill_rule\": \"%s\"}},"
                 "{\"path\": {\"ops\": \"M L L L L Z\", \"points\": [[150, 0], [180, 95], [100, 35], "
                 "[200, 35], [120, 95]], \"fill\": [0.8, 0.2, 0.2, 1], \"fill_rule\": \"%s\"}},"
                 "{\"path\": {\"ops\": \"M C C Z M L L L Z\", \"points\": [[0, 150], [0, 110], [100, 110], "
                 "[100, 150], [100, 190], [0, 190], [0, 150], [40, 140], [60, 140], [60, 160], [40, 160]], "
                 "\"fill\": [0.1, 0.6, 0.2, 0.6], \"fill_rule\": \"%s\"}}",
                 rules[r], rules[r], rules[r]);
        snprintf(name, sizeof name, "fill-%s", rules[r]);
        check_against_cairo(name, items, 0.5);
    }
}

/* Every join and cap, closed and open, widths in picture units. */
static void joins_and_caps(void **state)
{
    static const char *joins[] = {"miter", "round", "bevel"};
    static const char *caps[] = {"butt", "round", "square"};
    static const double limits[] = {10, 1.5};
    char items[2048], name[64];
    int j, c, l;
    (void)state;
    for (j = 0; j < 3; j++)
        for (c = 0; c < 3; c++)
            for (l = 0; l < 2; l++) {
                snprintf(items, sizeof items,
                         "{\"path\": {\"ops\": \"M L L L L\", \"points\": [[0, 100], [40, 0], [80, 100], "
                         "[120, 10], [200, 60]], \"stroke\": [0, 0, 0, 1], \"width\": 14, "
                         "\"join\": \"%s\", \"cap\": \"%s\", \"miter_limit\": %g}},"
                         "{\"path\": {\"ops\": \"M L L Z\", \"points\": [[20, 150], [180, 140], [60, 190]], "
                         "\"stroke\": [0.6, 0.1, 0.1, 1], \"width\": 10, \"join\": \"%s\", "
                         "\"miter_limit\": %g}},"
                         "{\"path\": {\"ops\": \"M C\", \"points\": [[10, 220], [60, 140], [140, 300], [190, 220]], "
                         "\"stroke\": [0.1, 0.1, 0.6, 1], \"width\": 9, \"cap\": \"%s\"}},"
                         "{\"path\": {\"ops\": \"M L\", \"points\": [[220, 40], [220, 40]], "
                         "\"stroke\": [0, 0.5, 0, 1], \"width\": 16, \"cap\": \"%s\"}}",
                         joins[j], caps[c], limits[l], joins[j], limits[l], caps[c], caps[c]);
                snprintf(name, sizeof name, "stroke-%s-%s-%g", joins[j], caps[c], limits[l]);
                check_against_cairo(name, items, 1.0);
            }
}

/* Dash patterns: even and odd counts, an offset, a closed outline whose
 * pattern is on at both ends, zero-length dashes (dots). */
static void dashes(void **state)
{
    (void)state;
    check_against_cairo("dashes",
                        "{\"path\": {\"ops\": \"M L L\", \"points\": [[10, 20], [200, 20], [120, 90]], "
                        "\"stroke\": [0, 0, 0, 1], \"width\": 6, \"dashes\": [20, 10], \"dash_offset\": 5}},"
                        "{\"path\": {\"ops\": \"M L\", \"points\": [[10, 120], [240, 120]], "
                        "\"stroke\": [0.5, 0, 0, 1], \"width\": 8, \"cap\": \"round\", \"dashes\": [0, 16, 30]}},"
                        "{\"path\": {\"ops\": \"M C C Z\", \"points\": [[20, 200], [20, 150], [120, 150], "
                        "[120, 200], [120, 250], [20, 250], [20, 200]], \"stroke\": [0, 0, 0.6, 1], "
                        "\"width\": 7, \"join\": \"round\", \"dashes\": [25, 12], \"dash_offset\": -8}},"
                        "{\"path\": {\"ops\": \"M L\", \"points\": [[130, 160], [240, 240]], "
                        "\"stroke\": [0, 0.4, 0, 1], \"width\": 8, \"cap\": \"square\", \"dashes\": [0, 20]}}",
                        1.0);
}

/* Opacity: translucent strokes, fill and stroke under one opacity, groups. */
static void layers(void **state)
{
    scm_display_list *list = list_of(
        "{\"path\": {\"ops\": \"M L L L\", \"points\": [[10, 10], [200, 40], [30, 80], [220, 110]], "
        "\"stroke\": [0, 0, 0, 0.5], \"width\": 20, \"join\": \"round\"}},"
        "{\"path\": {\"ops\": \"M L L L Z\", \"points\": [" SQUARE(20, 130, 120, 230) "], "
        "\"fill\": [1, 0, 0, 1], \"stroke\": [0, 0, 1, 1], \"width\": 16, \"opacity\": 0.5}},"
        "{\"group\": {\"opacity\": 0.4, \"paths\": ["
        "{\"ops\": \"M L L L Z\", \"points\": [" SQUARE(140, 130, 220, 210) "], \"fill\": [0, 0.6, 0, 1]},"
        "{\"ops\": \"M L L L Z\", \"points\": [" SQUARE(170, 160, 250, 240) "], \"fill\": [0, 0, 0.6, 1]}]}}");
    scm_mesh *m;
    size_t i, n_begin = 0, n_end = 0, inked, apart;
    int depth = 0;
    (void)state;
    expect_ok(scm_mesh_create(NULL, &m, NULL));
    expect_ok(scm_mesh_build(m, list, NULL, NULL, NULL));
    for (i = 0; i < scm_mesh_batch_count(m); i++) {
        scm_mesh_batch b = scm_mesh_batch_init();
        expect_ok(scm_mesh_batch_get(m, i, &b, NULL));
        if (b.kind == SCM_MESH_LAYER_BEGIN) {
            n_begin++;
            depth++;
            assert_true(b.offscreen); /* all three need one */
        } else if (b.kind == SCM_MESH_LAYER_END) {
            n_end++;
            assert_true(--depth >= 0);
        } else {
            /* inside a layer the stroke is opaque: the layer carries alpha */
            if (b.item == 0)
                assert_near(b.rgba[3], 1, 0);
        }
    }
    assert_int_equal(depth, 0);
    assert_int_equal(n_begin, 3);
    assert_int_equal(n_end, 3);
    scm_mesh_destroy(m);
    apart = compare("layers", list, 256, 256, 0.1, NULL, &inked);
    printf("# %-24s %zu of %zu inked pixels apart\n", "layers", apart, inked);
    assert_true(apart * 100 <= inked);
    scm_display_list_destroy(list);
}

/* Gradients: a two-stop linear one is exact at every pixel (linear in
 * position); a radial one is right at its vertices. */
static void gradients(void **state)
{
    scm_display_list *list;
    scm_mesh *m;
    size_t i;
    (void)state;
    check_against_cairo("gradient-linear",
                        "{\"path\": {\"ops\": \"M L L L Z\", \"points\": [" SQUARE(0, 0, 200, 100) "], "
                        "\"fill\": {\"linear\": [0, 0, 200, 0], \"stops\": [[0, 1, 0, 0, 1], [1, 0, 0, 1, 1]]}}}",
                        0.5);
    list = list_of("{\"path\": {\"ops\": \"M L L L Z\", \"points\": [" SQUARE(-50, -50, 50, 50) "], "
                   "\"fill\": {\"radial\": [0, 0, 50, 10, 0, 0], \"stops\": [[0, 1, 1, 1, 1], "
                   "[0.5, 1, 0, 0, 1], [1, 0, 0, 0, 1]], \"extend\": \"reflect\"}}}");
    expect_ok(scm_mesh_create(NULL, &m, NULL));
    expect_ok(scm_mesh_build(m, list, NULL, NULL, NULL));
    {
        /* each vertex against cairo's own colour at that point */
        cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
        cairo_t *cr = cairo_create(s);
        scm_display_item it = scm_display_item_init();
        expect_ok(scm_display_list_item(list, 0, &it, NULL));
        for (i = 0; i < scm_mesh_vertex_count(m); i++) {
            const float *xy = scm_mesh_xy(m) + 2 * i;
            const uint8_t *c = scm_mesh_rgba(m) + 4 * i;
            const unsigned char *px;
            cairo_pattern_t *p = cairo_pattern_create_radial(10, 0, 0, 0, 0, 50);
            cairo_pattern_add_color_stop_rgba(p, 0, 1, 1, 1, 1);
            cairo_pattern_add_color_stop_rgba(p, 0.5, 1, 0, 0, 1);
            cairo_pattern_add_color_stop_rgba(p, 1, 0, 0, 0, 1);
            cairo_pattern_set_extend(p, CAIRO_EXTEND_REFLECT);
            cairo_identity_matrix(cr);
            cairo_translate(cr, 0.5 - xy[0], 0.5 - xy[1]);
            cairo_set_source(cr, p);
            cairo_paint(cr);
            cairo_pattern_destroy(p);
            cairo_surface_flush(s);
            px = cairo_image_surface_get_data(s); /* B, G, R, A on little-endian */
            assert_true(abs((int)c[0] - px[2]) <= 8);
            assert_true(abs((int)c[1] - px[1]) <= 8);
            assert_true(abs((int)c[2] - px[0]) <= 8);
        }
        cairo_destroy(cr);
        cairo_surface_destroy(s);
    }
    scm_mesh_destroy(m);
    scm_display_list_destroy(list);
}

#endif

/* Wang's bound, measured: every point of every cubic within the tolerance
 * of its polyline, over random curves and tolerances. */
static double distance_to_polyline(const double *xy, size_t n, double x, double y)
{
    double best = INFINITY;
    size_t i;
    for (i = 0; i + 1 < n; i++) {
        const double *a = xy + 2 * i, *b = a + 2;
        double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
        double t = len2 > 0 ? ((x - a[0]) * dx + (y - a[1]) * dy) / len2 : 0;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        best = fmin(best, hypot(x - a[0] - t * dx, y - a[1] - t * dy));
    }
    return best;
}

static void flattening_meets_its_bound(void **state)
{
    static const scm_path_op ops[] = {SCM_PATH_MOVE, SCM_PATH_CURVE};
    test_rng rng = {42};
    scm__polyline p;
    size_t trial, curves = 0, limited = 0, segments = 0;
    double worst = 0;
    scm_allocator malloc_free;
    (void)state;
    expect_ok(scm__allocator_init(&malloc_free, NULL, "test", NULL));
    memset(&p, 0, sizeof p);
    p.alloc = &malloc_free;
    for (trial = 0; trial < 120; trial++) {
        double pts[8], tol = pow(10, -3 + 3 * rng_uniform(&rng)), scale = 10 + 500 * rng_uniform(&rng);
        scm_display_item it = scm_display_item_init();
        size_t k;
        for (k = 0; k < 8; k++)
            pts[k] = scale * (rng_uniform(&rng) - 0.5);
        it.kind = SCM_ITEM_PATH;
        it.n_ops = 2;
        it.ops = ops;
        it.n_points = 4;
        it.points = pts;
        assert_true(scm__flatten(&p, &it, tol, &curves, &limited));
        assert_int_equal(p.n_sub, 1);
        assert_near(p.xy[0], pts[0], 0);
        assert_near(p.xy[2 * p.n_points - 1], pts[7], 0);
        segments += p.n_points - 1;
        for (k = 0; k <= 600; k++) {
            double t = k / 600.0, s = 1 - t;
            double x = s * s * s * pts[0] + 3 * s * s * t * pts[2] + 3 * s * t * t * pts[4] + t * t * t * pts[6];
            double y = s * s * s * pts[1] + 3 * s * s * t * pts[3] + 3 * s * t * t * pts[5] + t * t * t * pts[7];
            double d = distance_to_polyline(p.xy, p.n_points, x, y) / tol;
            worst = fmax(worst, d);
        }
    }
    printf("# 120 cubics: the farthest curve point at %.3f of the tolerance, %zu segments\n",
           worst, segments);
    assert_true(worst <= 1.0);
    assert_true(worst > 0.2); /* the bound is not wildly loose either */
    assert_int_equal(curves, 120);
    assert_int_equal(limited, 0);
    scm__polyline_free(&p);
}

/* Polylines into caller memory: first asked how much room, then filled,
 * in device pixels, every curve point within the tolerance. */
static void polylines_into_caller_memory(void **state)
{
    scm_display_list *list = list_of(
        "{\"path\": {\"ops\": \"M C Z M L\", \"points\": [[0, 0], [10, 20], [30, -20], [40, 0], "
        "[50, 50], [60, 50]], \"stroke\": [0, 0, 0, 1]}},"
        "{\"group\": {\"opacity\": 0.5, \"paths\": [{\"ops\": \"M L\", \"points\": [[0, 0], [1, 1]], "
        "\"stroke\": [0, 0, 0, 1]}]}}");
    scm_mesh_options o = scm_mesh_default_options();
    scm_polyline pl;
    scm_error err;
    double *xy;
    size_t ends[2], k;
    unsigned char closed[2];
    double worst = 0;
    (void)state;
    o.transform[0] = o.transform[3] = 4; /* 4 pixels a unit */
    o.transform[4] = 100;
    o.tolerance = 0.05;
    memset(&pl, 0, sizeof pl);
    pl.struct_size = sizeof pl;
    expect_error(&err, scm_display_list_flatten(list, 0, &o, &pl, &err), SCM_ERR_SIZE,
                 "scm_display_list_flatten", "item 0 needs");
    assert_int_equal(pl.n_subpaths, 2);
    assert_int_equal(pl.n_curves, 1);
    assert_int_equal(pl.n_limited, 0);
    assert_true(pl.n_points > 10);
    xy = calloc(2 * pl.n_points, sizeof *xy);
    pl.xy = xy;
    pl.cap_points = pl.n_points;
    pl.ends = ends;
    pl.closed = closed;
    pl.cap_subpaths = 2;
    expect_ok(scm_display_list_flatten(list, 0, &o, &pl, NULL));
    assert_int_equal(ends[1], pl.n_points);
    assert_int_equal(closed[0], 1);
    assert_int_equal(closed[1], 0);
    assert_near(xy[0], 100, 1e-12);
    assert_near(xy[2 * ends[0] - 2], 100 + 4 * 40, 1e-12);
    assert_near(xy[2 * ends[0]], 100 + 4 * 50, 1e-12);
    for (k = 0; k <= 1000; k++) { /* the curve in device pixels, against its polyline */
        double t = k / 1000.0, s = 1 - t;
        double x = 100 + 4 * (3 * s * s * t * 10 + 3 * s * t * t * 30 + t * t * t * 40);
        double y = 4 * (3 * s * s * t * 20 + 3 * s * t * t * -20);
        worst = fmax(worst, distance_to_polyline(xy, ends[0], x, y));
    }
    assert_true(worst <= o.tolerance);
    expect_error(&err, scm_display_list_flatten(list, 1, &o, &pl, &err),
                 SCM_ERR_INVALID_ARGUMENT, "item 1 is a group begin");
    expect_error(&err, scm_display_list_flatten(list, 9, &o, &pl, &err), SCM_ERR_OUT_OF_RANGE,
                 "scm_display_list_flatten");
    pl.xy = NULL;
    expect_error(&err, scm_display_list_flatten(list, 0, &o, &pl, &err),
                 SCM_ERR_INVALID_ARGUMENT, "xy is NULL");
    free(xy);
    scm_display_list_destroy(list);
}

#if SCM_HAS_GLU
/* ---- memory, transforms, limits, errors --------------------------------- */

static const char busy_items[] =
    "{\"path\": {\"ops\": \"M C C Z M L L L Z\", \"points\": [[0, 50], [0, 10], [100, 10], "
    "[100, 50], [100, 90], [0, 90], [0, 50], [40, 40], [60, 40], [60, 60], [40, 60]], "
    "\"fill\": [0.1, 0.6, 0.2, 1], \"fill_rule\": \"evenodd\", \"stroke\": [0, 0, 0, 0.5], "
    "\"width\": 4, \"join\": \"round\", \"cap\": \"round\", \"dashes\": [9, 3], \"opacity\": 0.7}},"
    "{\"group\": {\"opacity\": 0.5, \"paths\": [{\"ops\": \"M L L Z\", \"points\": [[0, 0], "
    "[50, 0], [25, 40]], \"fill\": {\"linear\": [0, 0, 50, 0], \"stops\": [[0, 1, 0, 0, 1], "
    "[1, 0, 0, 1, 1]]}, \"stroke\": [0, 0, 0, 1], \"width\": 2}]}}";

/* Every allocation of a first build fails in turn: SCM_ERR_NO_MEMORY, an
 * empty mesh, nothing leaked; a second build of the same list allocates
 * nothing (steady frames). */
static void allocation_failures_and_steady_frames(void **state)
{
    scm_display_list *list = list_of(busy_items);
    long at;
    (void)state;
    for (at = 0;; at++) {
        test_allocator t;
        scm_mesh *m = NULL;
        scm_error err;
        scm_status st;
        test_allocator_init(&t, at);
        st = scm_mesh_create(&t.hooks, &m, &err);
        if (st != SCM_OK) {
            expect_error(&err, st, SCM_ERR_NO_MEMORY, "scm_mesh_create");
            assert_null(m);
            continue;
        }
        st = scm_mesh_build(m, list, NULL, NULL, &err);
        if (st == SCM_OK) {
            long before;
            assert_int_equal(t.failures, 0);
            assert_true(scm_mesh_index_count(m) > 0);
            before = t.allocs;
            expect_ok(scm_mesh_build(m, list, NULL, NULL, NULL));
            assert_int_equal(t.allocs, before); /* the second frame allocates nothing */
            scm_mesh_destroy(m);
            assert_int_equal(t.allocs, t.frees);
            printf("# a first build makes %ld allocations, each failed in turn\n", at);
            break;
        }
        expect_error(&err, st, SCM_ERR_NO_MEMORY, "scm_mesh_build", "out of memory");
        assert_int_equal(scm_mesh_vertex_count(m), 0);
        assert_int_equal(scm_mesh_index_count(m), 0);
        assert_int_equal(scm_mesh_batch_count(m), 0);
        assert_null(scm_mesh_xy(m));
        t.fail_at = -1; /* the mesh still works */
        expect_ok(scm_mesh_build(m, list, NULL, NULL, NULL));
        assert_true(scm_mesh_index_count(m) > 0);
        scm_mesh_destroy(m);
        assert_int_equal(t.allocs, t.frees);
    }
    scm_display_list_destroy(list);
}

/* Through a transform: the vertices move as the transform says (curves
 * are cut finer as they grow on the device). */
static void transform_moves_vertices(void **state)
{
    scm_display_list *list = list_of(
        "{\"path\": {\"ops\": \"M L L Z\", \"points\": [[0, 0], [10, 0], [0, 10]], \"fill\": [1, 0, 0, 1]}},"
        "{\"path\": {\"ops\": \"M C\", \"points\": [[0, 0], [5, 10], [10, -10], [15, 0]], "
        "\"stroke\": [0, 0, 0, 1], \"width\": 1}}");
    scm_mesh *m;
    scm_mesh_options o = scm_mesh_default_options();
    scm_mesh_report small, big;
    const float *xy;
    size_t i;
    (void)state;
    small.struct_size = big.struct_size = sizeof small;
    expect_ok(scm_mesh_create(NULL, &m, NULL));
    expect_ok(scm_mesh_build(m, list, NULL, &small, NULL));
    o.transform[0] = 0; /* a quarter turn, scaled by 3, moved */
    o.transform[1] = 3;
    o.transform[2] = -3;
    o.transform[3] = 0;
    o.transform[4] = 100;
    o.transform[5] = 50;
    expect_ok(scm_mesh_build(m, list, &o, &big, NULL));
    assert_true(big.n_vertices > small.n_vertices);
    xy = scm_mesh_xy(m);
    /* the fill's outline comes first: (0, 0) (10, 0) (0, 10) */
    assert_near(xy[0], 100, 1e-6);
    assert_near(xy[1], 50, 1e-6);
    assert_near(xy[2], 100, 1e-6);
    assert_near(xy[3], 80, 1e-6);
    assert_near(xy[4], 70, 1e-6);
    assert_near(xy[5], 50, 1e-6);
    for (i = 0; i < 2 * scm_mesh_vertex_count(m); i++)
        assert_true(isfinite(xy[i]));
    scm_mesh_destroy(m);
    scm_display_list_destroy(list);
}

/* What cannot be met is said: curves cut at the segment limit, dash
 * patterns past 2^22 dashes, coordinates GLU refuses. */
static void limits_are_reported(void **state)
{
    scm_display_list *list = list_of(
        "{\"path\": {\"ops\": \"M C\", \"points\": [[0, 0], [1e9, 1e9], [-1e9, 1e9], [1, 0]], "
        "\"stroke\": [0, 0, 0, 1], \"width\": 1}}");
    scm_mesh *m;
    scm_mesh_options o = scm_mesh_default_options();
    scm_mesh_report r = scm_mesh_report_init();
    scm_error err;
    (void)state;
    o.tolerance = 1e-4;
    expect_ok(scm_mesh_create(NULL, &m, NULL));
    expect_ok(scm_mesh_build(m, list, &o, &r, NULL));
    assert_int_equal(r.n_curves, 1);
    assert_true(r.n_limited >= 1);
    scm_display_list_destroy(list);

    list = list_of("{\"path\": {\"ops\": \"M L\", \"points\": [[0, 0], [1e6, 0]], "
                   "\"stroke\": [0, 0, 0, 1], \"width\": 1, \"dashes\": [1, 1]}}");
    expect_error(&err, scm_mesh_build(m, list, NULL, NULL, &err), SCM_ERR_LIMIT,
                 "scm_mesh_build", "item 0", "2^16 dashes");
    assert_int_equal(scm_mesh_batch_count(m), 0);
    scm_display_list_destroy(list);

    list = list_of("{\"path\": {\"ops\": \"M L L Z\", \"points\": [[0, 0], [1e200, 0], [0, 1e200]], "
                   "\"fill\": [0, 0, 0, 1]}}");
    expect_error(&err, scm_mesh_build(m, list, NULL, NULL, &err), SCM_ERR_NUMERIC,
                 "scm_mesh_build", "item 0", "GLU");
    assert_int_equal(scm_mesh_vertex_count(m), 0);
    scm_display_list_destroy(list);

    /* a bound on the memory a file can ask for */
    list = list_of(busy_items);
    o = scm_mesh_default_options();
    o.max_vertices = 50;
    expect_error(&err, scm_mesh_build(m, list, &o, NULL, &err), SCM_ERR_LIMIT,
                 "scm_mesh_build", "item 0", "max_vertices (50)");
    assert_int_equal(scm_mesh_vertex_count(m), 0);
    o.max_vertices = (size_t)UINT32_MAX + 1;
    expect_error(&err, scm_mesh_build(m, list, &o, NULL, &err), SCM_ERR_INVALID_ARGUMENT,
                 "max_vertices");
    scm_display_list_destroy(list);
    scm_mesh_destroy(m);
}

static void errors_name_what_is_wrong(void **state)
{
    scm_display_list *list = list_of(busy_items);
    scm_mesh *m;
    scm_mesh_options o;
    scm_mesh_report r;
    scm_mesh_batch b = scm_mesh_batch_init();
    scm_error err;
    double view[6];
    (void)state;
    expect_ok(scm_mesh_create(NULL, &m, NULL));
    expect_ok(scm_mesh_build(m, list, NULL, NULL, NULL));
    o = scm_mesh_default_options();
    o.tolerance = 0;
    expect_error(&err, scm_mesh_build(m, list, &o, NULL, &err), SCM_ERR_INVALID_ARGUMENT,
                 "scm_mesh_build", "tolerance 0");
    o.tolerance = NAN;
    expect_error(&err, scm_mesh_build(m, list, &o, NULL, &err), SCM_ERR_INVALID_ARGUMENT,
                 "tolerance nan");
    /* a refused option leaves the last mesh as it was */
    assert_true(scm_mesh_index_count(m) > 0);
    o = scm_mesh_default_options();
    o.transform[4] = INFINITY;
    expect_error(&err, scm_mesh_build(m, list, &o, NULL, &err), SCM_ERR_INVALID_ARGUMENT,
                 "transform[4]", "not finite");
    o = scm_mesh_default_options();
    o.transform[0] = 2, o.transform[1] = 1, o.transform[2] = 4, o.transform[3] = 2;
    expect_error(&err, scm_mesh_build(m, list, &o, NULL, &err), SCM_ERR_INVALID_ARGUMENT,
                 "not invertible");
    o = scm_mesh_default_options();
    o.struct_size = sizeof o + 8;
    expect_error(&err, scm_mesh_build(m, list, &o, NULL, &err), SCM_ERR_INVALID_ARGUMENT,
                 "scm_mesh_build");
    r.struct_size = 0;
    expect_error(&err, scm_mesh_build(m, list, NULL, &r, &err), SCM_ERR_INVALID_ARGUMENT,
                 "scm_mesh_build");
    expect_error(&err, scm_mesh_batch_get(m, scm_mesh_batch_count(m), &b, &err),
                 SCM_ERR_OUT_OF_RANGE, "scm_mesh_batch_get", "out of range");
    b.struct_size = 0;
    expect_error(&err, scm_mesh_batch_get(m, 0, &b, &err), SCM_ERR_INVALID_ARGUMENT,
                 "scm_mesh_batch_get");
    assert_int_equal(scm_mesh_vertex_count(NULL), 0);
    assert_null(scm_mesh_indices(NULL));
    expect_error(&err, scm_display_list_fit(list, 100, 100, 60, view, &err),
                 SCM_ERR_INVALID_ARGUMENT, "scm_display_list_fit", "margin 60");
    expect_error(&err, scm_display_list_fit(list, NAN, 100, 0, view, &err),
                 SCM_ERR_INVALID_ARGUMENT, "scm_display_list_fit", "size nan");
    scm_mesh_destroy(m);
    scm_display_list_destroy(list);
    expect_ok(scm_display_list_create(NULL, &list, NULL));
    expect_error(&err, scm_display_list_fit(list, 100, 100, 0, view, &err), SCM_ERR_SIZE,
                 "scm_display_list_fit", "no points");
    scm_display_list_destroy(list);
}

#else
/* Without GLU a fill is refused, naming the path; strokes still mesh. */
static void fills_need_glu(void **state)
{
    scm_display_list *list = list_of(
        "{\"path\": {\"ops\": \"M L L Z\", \"points\": [[0, 0], [10, 0], [0, 10]], \"stroke\": [0, 0, 0, 1], \"width\": 2}},"
        "{\"path\": {\"ops\": \"M L L Z\", \"points\": [[0, 0], [10, 0], [0, 10]], \"fill\": [1, 0, 0, 1]}}");
    scm_mesh *m;
    scm_error err;
    (void)state;
    expect_ok(scm_mesh_create(NULL, &m, NULL));
    expect_error(&err, scm_mesh_build(m, list, NULL, NULL, &err), SCM_ERR_UNSUPPORTED,
                 "scm_mesh_build", "item 1", "GLU", "-Dglu=disabled");
    assert_int_equal(scm_mesh_batch_count(m), 0);
    scm_display_list_destroy(list);
    list = list_of("{\"path\": {\"ops\": \"M L L Z\", \"points\": [[0, 0], [10, 0], [0, 10]], "
                   "\"stroke\": [0, 0, 0, 1], \"width\": 2}}");
    expect_ok(scm_mesh_build(m, list, NULL, NULL, NULL));
    assert_int_equal(scm_mesh_batch_count(m), 1);
    assert_true(scm_mesh_index_count(m) >= 3 * 8);
    scm_display_list_destroy(list);
    scm_mesh_destroy(m);
}
#endif

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
#if SCM_HAS_CAIRO && SCM_HAS_GLU
        cmocka_unit_test(samples_match_cairo),
        cmocka_unit_test(fill_rules),
        cmocka_unit_test(joins_and_caps),
        cmocka_unit_test(dashes),
        cmocka_unit_test(layers),
        cmocka_unit_test(gradients),
#endif
        cmocka_unit_test(flattening_meets_its_bound),
        cmocka_unit_test(polylines_into_caller_memory),
#if SCM_HAS_GLU
        cmocka_unit_test(allocation_failures_and_steady_frames),
        cmocka_unit_test(transform_moves_vertices),
        cmocka_unit_test(limits_are_reported),
        cmocka_unit_test(errors_name_what_is_wrong),
#else
        cmocka_unit_test(fills_need_glu),
#endif
    };
    examples = argc > 1 ? argv[1] : "examples";
    return cmocka_run_group_tests(tests, NULL, NULL);
}
