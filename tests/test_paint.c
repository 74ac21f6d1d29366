/* test_paint.c: the paint model of the rendering map: fill rules, miter
 * limits, dashes and gradients (linear and radial, with bindable stops),
 * in the display list and as cairo draws them (pixels read back), their
 * errors, and older callers' path structs. */
#include "support.h"

#include <math.h>
#include <string.h>

#include <scm/scm_cairo.h>

#define W 100
#define H 60

static unsigned char pixels[W * H * 4];

/* RGBA of pixel (x, y) after rendering dl one unit a pixel on white. */
static void render(const scm_display_list *dl)
{
    scm_render_options ro = scm_render_default_options();
    ro.width = W;
    ro.height = H;
    ro.fit = 0;
    ro.background[0] = ro.background[1] = ro.background[2] = ro.background[3] = 1;
    expect_ok(scm_cairo_render_rgba(dl, &ro, pixels, sizeof pixels, NULL));
}

static const unsigned char *px(int x, int y) { return pixels + 4 * (y * W + x); }

static scm_graphic *graphic(size_t n_params)
{
    scm_graphic *g = NULL;
    expect_ok(scm_graphic_create(NULL, n_params, &g, NULL));
    return g;
}

/* A closed polygon of n points (x, y pairs) with the def's paint. */
static scm_status polygon(scm_graphic *g, const double *xy, size_t n, scm_path_def *d,
                          scm_error *err)
{
    scm_path_op ops[32];
    scm_binding pts[64];
    size_t i;
    for (i = 0; i < n; i++) {
        ops[i] = i == 0 ? SCM_PATH_MOVE : SCM_PATH_LINE;
        pts[2 * i] = scm_const(xy[2 * i]);
        pts[2 * i + 1] = scm_const(xy[2 * i + 1]);
    }
    ops[n] = SCM_PATH_CLOSE;
    d->n_ops = n + 1;
    d->ops = ops;
    d->n_points = n;
    d->points = pts;
    return scm_graphic_add_path(g, d, NULL, err);
}

static void even_odd_makes_holes(void **unused)
{
    /* Two squares one way round, the second inside the first: one path. */
    static const scm_path_op ops[] = {SCM_PATH_MOVE, SCM_PATH_LINE, SCM_PATH_LINE,
                                      SCM_PATH_LINE, SCM_PATH_CLOSE, SCM_PATH_MOVE,
                                      SCM_PATH_LINE, SCM_PATH_LINE, SCM_PATH_LINE,
                                      SCM_PATH_CLOSE};
    static const double xy[] = {5, 5, 55, 5, 55, 55, 5, 55, 20, 20, 40, 20, 40, 40, 20, 40};
    int rule;
    (void)unused;
    for (rule = 0; rule < 2; rule++) {
        scm_graphic *g = graphic(0);
        scm_display_list *dl = NULL;
        scm_display_item it = scm_display_item_init();
        scm_path_def d = scm_path_def_init();
        scm_binding pts[16];
        size_t i;
        for (i = 0; i < 16; i++)
            pts[i] = scm_const(xy[i]);
        d.n_ops = 10;
        d.ops = ops;
        d.n_points = 8;
        d.points = pts;
        d.fill = 1;
        d.fill_rule = rule ? SCM_FILL_EVEN_ODD : SCM_FILL_NONZERO;
        expect_ok(scm_graphic_add_path(g, &d, NULL, NULL));
        expect_ok(scm_display_list_create(NULL, &dl, NULL));
        expect_ok(scm_graphic_render(g, NULL, 0, NULL, 0, dl, NULL));
        expect_ok(scm_display_list_item(dl, 0, &it, NULL));
        assert_int_equal(it.fill_rule, d.fill_rule);
        render(dl);
        assert_true(px(10, 10)[0] < 30);           /* the ring: filled either way */
        if (rule)
            assert_true(px(30, 30)[0] > 225);      /* even-odd: a hole */
        else
            assert_true(px(30, 30)[0] < 30);       /* nonzero: filled */
        scm_display_list_destroy(dl);
        scm_graphic_destroy(g);
    }
}

static void dashes_and_miter_limits(void **unused)
{
    scm_graphic *g = graphic(2);
    scm_display_list *dl = NULL;
    scm_display_item it = scm_display_item_init();
    scm_path_def d = scm_path_def_init();
    const scm_binding dashes[] = {scm_const(10), scm_param(0)};
    static const double line[] = {0, 10, 100, 10};
    static const double vee[] = {20, 20, 40, 45, 60, 20};
    scm_path_op ops[] = {SCM_PATH_MOVE, SCM_PATH_LINE};
    scm_binding pts[4];
    double config[2] = {10, 1}; /* the dashes' gap, the V's miter limit */
    size_t i;
    (void)unused;
    for (i = 0; i < 4; i++)
        pts[i] = scm_const(line[i]);
    d.n_ops = 2;
    d.ops = ops;
    d.n_points = 2;
    d.points = pts;
    d.stroke = 1;
    d.stroke_width = scm_const(4);
    d.n_dashes = 2;
    d.dashes = dashes;
    expect_ok(scm_graphic_add_path(g, &d, NULL, NULL));
    /* An open V with a sharp miter: at limit 1 it is bevelled. */
    d = scm_path_def_init();
    {
        scm_path_op vops[] = {SCM_PATH_MOVE, SCM_PATH_LINE, SCM_PATH_LINE};
        scm_binding vpts[6];
        for (i = 0; i < 6; i++)
            vpts[i] = scm_const(vee[i]);
        d.n_ops = 3;
        d.ops = vops;
        d.n_points = 3;
        d.points = vpts;
        d.stroke = 1;
        d.stroke_width = scm_const(6);
        d.miter_limit = scm_param(1);
        expect_ok(scm_graphic_add_path(g, &d, NULL, NULL));
    }
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_graphic_render(g, config, 2, NULL, 0, dl, NULL));
    expect_ok(scm_display_list_item(dl, 0, &it, NULL));
    assert_int_equal(it.n_dashes, 2);
    assert_near(it.dashes[0], 10, 0);
    assert_near(it.dashes[1], 10, 0);
    render(dl);
    assert_true(px(5, 10)[0] < 60);    /* a dash */
    assert_true(px(15, 10)[0] > 200);  /* a gap */
    assert_true(px(25, 10)[0] < 60);
    expect_ok(scm_display_list_item(dl, 1, &it, NULL));
    assert_near(it.miter_limit, 1, 0);
    assert_true(px(40, 48)[0] > 200);  /* bevelled: nothing below the V's tip */
    config[0] = 0;  /* a bound gap of 0: one long dash, every pixel drawn */
    config[1] = 10; /* and the miter comes to its point */
    expect_ok(scm_graphic_render(g, config, 2, NULL, 0, dl, NULL));
    render(dl);
    assert_true(px(15, 10)[0] < 60);
    assert_true(px(40, 48)[0] < 100);
    scm_display_list_destroy(dl);
    scm_graphic_destroy(g);
}

static void gradients_interpolate_with_the_pose(void **unused)
{
    /* A linear gradient from red to a bound colour across a rectangle, in a
     * frame moved right by a parameter; and a radial one. */
    scm_graphic *g = graphic(2);
    scm_display_list *dl = NULL, *moved = NULL;
    scm_display_item it = scm_display_item_init();
    scm_path_def d = scm_path_def_init();
    scm_gradient_def lin = scm_gradient_def_init(), rad = scm_gradient_def_init();
    static const double rect[] = {0, 0, 60, 0, 60, 28, 0, 28};
    static const double disc[] = {70, 30, 98, 30, 98, 58, 70, 58};
    const scm_binding shift[] = {scm_param(1), scm_const(0)};
    const double t[6] = {1, 0, 0, 1, 5, 0};
    double config[2] = {0, 0};
    size_t frame;
    (void)unused;
    expect_ok(scm_graphic_add_frame(g, 0, SCM_TRANSFORM_TRANSLATE, shift, 2, &frame, NULL));
    lin.kind = SCM_GRADIENT_LINEAR;
    lin.frame = frame;
    lin.points[0] = scm_const(0), lin.points[1] = scm_const(0);
    lin.points[2] = scm_const(60), lin.points[3] = scm_const(0);
    lin.n_stops = 2;
    lin.stops[0][0] = scm_const(0);
    lin.stops[0][1] = scm_const(1); /* red */
    lin.stops[1][0] = scm_const(1);
    lin.stops[1][2] = scm_param(0); /* green, by parameter 0 */
    lin.stops[1][3] = scm_const(1);  /* blue */
    d.fill = 1;
    d.fill_gradient = &lin;
    expect_ok(polygon(g, rect, 4, &d, NULL));
    rad.kind = SCM_GRADIENT_RADIAL;
    rad.points[0] = scm_const(84), rad.points[1] = scm_const(44), rad.points[2] = scm_const(14);
    rad.points[3] = scm_const(84), rad.points[4] = scm_const(44), rad.points[5] = scm_const(0);
    rad.n_stops = 2;
    rad.stops[0][0] = scm_const(0); /* black in the middle */
    rad.stops[1][0] = scm_const(1);
    rad.stops[1][1] = rad.stops[1][2] = rad.stops[1][3] = scm_const(1); /* white out */
    d = scm_path_def_init();
    d.fill = 1;
    d.fill_gradient = &rad;
    expect_ok(polygon(g, disc, 4, &d, NULL));
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_graphic_render(g, config, 2, NULL, 0, dl, NULL));
    render(dl);
    assert_true(px(1, 14)[0] > 230 && px(1, 14)[2] < 30);   /* red at the left */
    assert_true(px(58, 14)[2] > 220 && px(58, 14)[0] < 40); /* blue at the right */
    assert_true(px(84, 44)[0] < 30 && px(97, 31)[0] > 200); /* black inside, white out */
    config[0] = 1; /* the end stop turns cyan */
    expect_ok(scm_graphic_render(g, config, 2, NULL, 0, dl, NULL));
    render(dl);
    assert_true(px(58, 14)[1] > 220);
    config[1] = 30; /* the gradient's frame moves: its points go with it */
    expect_ok(scm_graphic_render(g, config, 2, NULL, 0, dl, NULL));
    expect_ok(scm_display_list_item(dl, 0, &it, NULL));
    assert_non_null(it.fill_gradient);
    assert_int_equal(it.fill_gradient->kind, SCM_GRADIENT_LINEAR);
    assert_near(it.fill_gradient->points[0], 30, 0);
    assert_near(it.fill_gradient->points[2], 90, 0);
    assert_near(it.fill_gradient->stops[1][2], 1, 0);
    assert_null(it.stroke_gradient);
    /* Appended through a transform, the gradient's points move too. */
    expect_ok(scm_display_list_create(NULL, &moved, NULL));
    expect_ok(scm_display_list_append(moved, dl, t, NULL));
    expect_ok(scm_display_list_item(moved, 0, &it, NULL));
    assert_near(it.fill_gradient->points[0], 35, 0);
    expect_ok(scm_display_list_item(moved, 1, &it, NULL));
    assert_int_equal(it.fill_gradient->kind, SCM_GRADIENT_RADIAL);
    assert_near(it.fill_gradient->points[0], 89, 0);
    assert_near(it.fill_gradient->points[2], 14, 0);
    scm_display_list_destroy(moved);
    scm_display_list_destroy(dl);
    scm_graphic_destroy(g);
}

static void paint_errors_name_the_problem(void **unused)
{
    scm_graphic *g = graphic(1);
    scm_gradient_def gd = scm_gradient_def_init();
    scm_binding dashes[SCM_MAX_DASHES + 1];
    static const double tri[] = {0, 0, 10, 0, 0, 10};
    scm_error err;
    size_t i;
    (void)unused;
    for (i = 0; i <= SCM_MAX_DASHES; i++)
        dashes[i] = scm_const(2);
    {
        scm_path_def d = scm_path_def_init();
        d.n_dashes = SCM_MAX_DASHES + 1;
        d.dashes = dashes;
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_LIMIT, "17 dashes, at most 16");
        d.n_dashes = 2;
        dashes[1] = scm_const(-1);
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_INVALID_ARGUMENT,
                     "dash 1 is -1");
        dashes[0] = dashes[1] = scm_const(0);
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_INVALID_ARGUMENT,
                     "the dashes are all 0");
        d.n_dashes = 0;
        d.miter_limit = scm_const(0.5);
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_INVALID_ARGUMENT,
                     "miter limit 0.5 is below 1");
        d.miter_limit = scm_const(4);
        d.fill_rule = (scm_fill_rule)7;
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_INVALID_ARGUMENT,
                     "unknown fill rule 7");
    }
    {
        scm_path_def d = scm_path_def_init();
        d.fill_gradient = &gd;
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_LIMIT,
                     "fill gradient: 0 stops (1 to 16)");
        gd.n_stops = 2;
        gd.stops[0][0] = scm_const(0.6);
        gd.stops[1][0] = scm_const(0.2);
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_INVALID_ARGUMENT,
                     "stop 1's offset 0.2 is before the previous one's 0.6");
        gd.stops[1][0] = scm_const(0.8);
        gd.frame = 3;
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_OUT_OF_RANGE,
                     "fill gradient: frame 3 does not exist");
        gd.frame = 0;
        gd.stops[1][2] = scm_param(5);
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_OUT_OF_RANGE, "gradient stop");
        gd.stops[1][2] = scm_const(0);
        gd.kind = (scm_gradient_kind)9;
        d.fill_gradient = NULL;
        d.stroke_gradient = &gd;
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_INVALID_ARGUMENT,
                     "stroke gradient: unknown kind 9");
        gd.kind = SCM_GRADIENT_RADIAL;
        gd.struct_size = 8;
        expect_error(&err, polygon(g, tri, 3, &d, &err), SCM_ERR_INVALID_ARGUMENT,
                     "struct_size");
    }
    assert_int_equal(scm_graphic_item_count(g), 0); /* nothing was added */
    {
        /* A caller built against 0.1's path struct (up to `group`) keeps
         * the paint defaults. */
        scm_path_def d = scm_path_def_init();
        scm_display_list *dl = NULL;
        scm_display_item it = scm_display_item_init();
        d.struct_size = offsetof(scm_path_def, fill_rule);
        d.fill = 1;
        expect_ok(polygon(g, tri, 3, &d, NULL));
        expect_ok(scm_display_list_create(NULL, &dl, NULL));
        expect_ok(scm_graphic_render(g, (double[]){0}, 1, NULL, 0, dl, NULL));
        expect_ok(scm_display_list_item(dl, 0, &it, NULL));
        assert_int_equal(it.fill_rule, SCM_FILL_NONZERO);
        assert_near(it.miter_limit, SCM_MITER_LIMIT, 0);
        assert_int_equal(it.n_dashes, 0);
        assert_null(it.fill_gradient);
        scm_display_list_destroy(dl);
    }
    scm_graphic_destroy(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(even_odd_makes_holes),
        cmocka_unit_test(dashes_and_miter_limits),
        cmocka_unit_test(gradients_interpolate_with_the_pose),
        cmocka_unit_test(paint_errors_name_the_problem),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
