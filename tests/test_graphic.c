/* test_graphic.c: the rendering map without cairo: frames of every kind,
 * paths, paints, groups, draw order, nesting, display lists, and tug points
 * (positions and Jacobians against finite differences). */
#include "support.h"

#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const scm_path_op square_ops[] = {SCM_PATH_MOVE, SCM_PATH_LINE, SCM_PATH_LINE,
                                         SCM_PATH_LINE, SCM_PATH_CLOSE};

/* A unit square's corners, (0,0) (1,0) (1,1) (0,1), as constants. */
static void unit_square(scm_binding *pts)
{
    static const double xy[] = {0, 0, 1, 0, 1, 1, 0, 1};
    size_t i;
    for (i = 0; i < 8; i++)
        pts[i] = scm_const(xy[i]);
}

static size_t add_square(scm_graphic *g, size_t frame, size_t group)
{
    scm_binding pts[8];
    scm_path_def d = scm_path_def_init();
    size_t item;
    unit_square(pts);
    d.n_ops = 5;
    d.ops = square_ops;
    d.n_points = 4;
    d.points = pts;
    d.frame = frame;
    d.fill = 1;
    d.group = group;
    expect_ok(scm_graphic_add_path(g, &d, &item, NULL));
    return item;
}

static void point_of(const scm_display_list *dl, size_t item, size_t point, double *xy)
{
    scm_display_item it = scm_display_item_init();
    expect_ok(scm_display_list_item(dl, item, &it, NULL));
    xy[0] = it.points[2 * point];
    xy[1] = it.points[2 * point + 1];
}

static void each_transform_kind(void **unused)
{
    /* Parameters: 0 angle, 1 stretch. One square per frame kind. */
    scm_graphic *g = NULL;
    scm_display_list *dl = NULL;
    size_t f_t, f_r, f_s, f_a, f_rub, f_rub2, f_rot_parent, f_under_rot;
    const double config[] = {M_PI / 2, 2.0};
    double xy[2];
    scm_binding tr[] = {{-1, 10}, {-1, 20}};
    scm_binding rot[] = {scm_param(0), scm_const(1), scm_const(0)};
    scm_binding sc[] = {scm_const(3), scm_const(2), scm_const(1), scm_const(1)};
    scm_binding af[] = {scm_const(1), scm_const(0.5), scm_const(0), scm_const(1),
                        scm_const(5), scm_const(6)};
    scm_binding rub[] = {scm_const(2), scm_const(3), scm_const(0), scm_param(1)};
    scm_binding rub2[] = {scm_const(1), scm_const(0), scm_const(M_PI / 2), scm_param(1)};
    (void)unused;
    expect_ok(scm_graphic_create(NULL, 2, &g, NULL));
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_graphic_add_frame(g, 0, SCM_TRANSFORM_TRANSLATE, tr, 2, &f_t, NULL));
    expect_ok(scm_graphic_add_frame(g, 0, SCM_TRANSFORM_ROTATE, rot, 3, &f_r, NULL));
    expect_ok(scm_graphic_add_frame(g, 0, SCM_TRANSFORM_SCALE, sc, 4, &f_s, NULL));
    expect_ok(scm_graphic_add_frame(g, 0, SCM_TRANSFORM_AFFINE, af, 6, &f_a, NULL));
    expect_ok(scm_graphic_add_frame(g, f_t, SCM_TRANSFORM_RUBBER, rub, 4, &f_rub, NULL));
    expect_ok(scm_graphic_add_frame(g, f_rub, SCM_TRANSFORM_RUBBER, rub2, 4, &f_rub2, NULL));
    /* A rubber sheet under a rotation: its origin turns, its axis does not. */
    expect_ok(scm_graphic_add_frame(g, 0, SCM_TRANSFORM_ROTATE, rot, 3, &f_rot_parent,
                                    NULL));
    expect_ok(scm_graphic_add_frame(g, f_rot_parent, SCM_TRANSFORM_RUBBER, rub, 4,
                                    &f_under_rot, NULL));
    add_square(g, f_t, SCM_NO_GROUP);
    add_square(g, f_r, SCM_NO_GROUP);
    add_square(g, f_s, SCM_NO_GROUP);
    add_square(g, f_a, SCM_NO_GROUP);
    add_square(g, f_rub, SCM_NO_GROUP);
    add_square(g, f_rub2, SCM_NO_GROUP);
    add_square(g, f_under_rot, SCM_NO_GROUP);
    expect_ok(scm_graphic_render(g, config, 2, NULL, 0, dl, NULL));
    assert_int_equal(scm_display_list_count(dl), 7);
    point_of(dl, 0, 2, xy); /* translate: (1,1) + (10,20) */
    assert_near(xy[0], 11, 1e-12);
    assert_near(xy[1], 21, 1e-12);
    point_of(dl, 1, 0, xy); /* rotate 90 degrees about (1,0): (0,0) -> (1,-1) */
    assert_near(xy[0], 1, 1e-12);
    assert_near(xy[1], -1, 1e-12);
    point_of(dl, 2, 2, xy); /* scale (3,2) about (1,1): (1,1) stays */
    assert_near(xy[0], 1, 1e-12);
    assert_near(xy[1], 1, 1e-12);
    point_of(dl, 2, 0, xy); /* (0,0) -> (1 - 3, 1 - 2) */
    assert_near(xy[0], -2, 1e-12);
    assert_near(xy[1], -1, 1e-12);
    point_of(dl, 3, 1, xy); /* affine: (1,0) -> (1 + 5, 0.5 + 6) */
    assert_near(xy[0], 6, 1e-12);
    assert_near(xy[1], 6.5, 1e-12);
    point_of(dl, 4, 1, xy); /* rubber: origin (2,3) in the translated frame, x doubled */
    assert_near(xy[0], 12 + 2, 1e-12);
    assert_near(xy[1], 23, 1e-12);
    /* Chained rubber: origin (1,0) in the first sheet's coordinates, which
     * stretch x by 2: at (14, 23); its own axis (vertical, absolute)
     * doubles y. */
    point_of(dl, 5, 0, xy);
    assert_near(xy[0], 14, 1e-12);
    assert_near(xy[1], 23, 1e-12);
    point_of(dl, 5, 3, xy); /* (0,1) -> (14, 23 + 2) */
    assert_near(xy[0], 14, 1e-12);
    assert_near(xy[1], 25, 1e-12);
    /* Under a 90-degree rotation about (1,0) the origin (2,3) lands at
     * (1 - 3, 2 - 1) = (-2, 1); the stretch stays along absolute x. */
    point_of(dl, 6, 0, xy);
    assert_near(xy[0], -2, 1e-12);
    assert_near(xy[1], 1, 1e-12);
    point_of(dl, 6, 1, xy);
    assert_near(xy[0], 0, 1e-12);
    assert_near(xy[1], 1, 1e-12);
    scm_display_list_destroy(dl);
    scm_graphic_destroy(g);
}

static void paints_groups_order_and_bounds(void **unused)
{
    /* Params: 0 red, 1 opacity. */
    scm_graphic *g = NULL;
    scm_display_list *dl = NULL;
    scm_binding pts[8];
    scm_path_def d = scm_path_def_init();
    scm_display_item it = scm_display_item_init();
    const double config[] = {0.25, 0.5};
    size_t group, gitem, a, b;
    const int32_t reverse[] = {2, 1, 0}, bad_dup[] = {0, 0, 1}, bad_range[] = {0, 1, 3};
    double box[4];
    scm_error err;
    (void)unused;
    expect_ok(scm_graphic_create(NULL, 2, &g, NULL));
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    unit_square(pts);
    d.n_ops = 5;
    d.ops = square_ops;
    d.n_points = 4;
    d.points = pts;
    d.fill = 1;
    d.fill_rgba[0] = scm_param(0);
    d.stroke = 1;
    d.stroke_width = scm_const(4);
    d.join = SCM_JOIN_ROUND;
    d.cap = SCM_CAP_SQUARE;
    d.opacity = scm_param(1);
    expect_ok(scm_graphic_add_path(g, &d, &a, NULL));
    expect_ok(scm_graphic_add_group(g, scm_const(0.75), &group, &gitem, NULL));
    b = add_square(g, 0, group);
    assert_int_equal(b, SCM_NO_GROUP);
    add_square(g, 0, group);
    add_square(g, 0, SCM_NO_GROUP);
    assert_int_equal(scm_graphic_item_count(g), 3);

    expect_ok(scm_graphic_render(g, config, 2, NULL, 0, dl, NULL));
    assert_int_equal(scm_display_list_count(dl), 6); /* path, begin, 2, end, path */
    expect_ok(scm_display_list_item(dl, 0, &it, NULL));
    assert_int_equal(it.kind, SCM_ITEM_PATH);
    assert_true(it.fill && it.stroke);
    assert_near(it.fill_rgba[0], 0.25, 0);
    assert_near(it.opacity, 0.5, 0);
    assert_int_equal(it.join, SCM_JOIN_ROUND);
    assert_int_equal(it.cap, SCM_CAP_SQUARE);
    assert_near(it.stroke_width, 4, 0);
    expect_ok(scm_display_list_item(dl, 1, &it, NULL));
    assert_int_equal(it.kind, SCM_ITEM_GROUP_BEGIN);
    assert_near(it.opacity, 0.75, 0);
    expect_ok(scm_display_list_item(dl, 4, &it, NULL));
    assert_int_equal(it.kind, SCM_ITEM_GROUP_END);
    expect_ok(scm_display_list_bounds(dl, box, NULL));
    assert_near(box[0], -2, 0); /* the stroked square, grown by width / 2 */
    assert_near(box[3], 3, 0);

    /* A draw order reverses the items; the group's content stays together. */
    expect_ok(scm_graphic_render(g, config, 2, reverse, 3, dl, NULL));
    expect_ok(scm_display_list_item(dl, 0, &it, NULL));
    assert_int_equal(it.path, 3);
    expect_ok(scm_display_list_item(dl, 1, &it, NULL));
    assert_int_equal(it.kind, SCM_ITEM_GROUP_BEGIN);
    expect_ok(scm_display_list_item(dl, 5, &it, NULL));
    assert_int_equal(it.path, 0);
    expect_error(&err, scm_graphic_render(g, config, 2, bad_dup, 3, dl, &err),
                 SCM_ERR_INVALID_ARGUMENT, "item 0 appears twice");
    expect_error(&err, scm_graphic_render(g, config, 2, bad_range, 3, dl, &err),
                 SCM_ERR_INVALID_ARGUMENT, "order[2] = 3");
    expect_error(&err, scm_graphic_render(g, config, 2, reverse, 2, dl, &err),
                 SCM_ERR_INVALID_ARGUMENT, "2 entries", "3 items");
    {
        const double nan_config[] = {NAN, 0};
        expect_error(&err, scm_graphic_render(g, nan_config, 2, NULL, 0, dl, &err),
                     SCM_ERR_NOT_FINITE, "config[0]");
        assert_int_equal(scm_display_list_count(dl), 6); /* unchanged by the refusal */
    }
    {
        scm_graphic *empty = NULL;
        expect_ok(scm_graphic_create(NULL, 0, &empty, NULL));
        expect_ok(scm_graphic_render(empty, NULL, 0, NULL, 0, dl, NULL));
        expect_error(&err, scm_display_list_bounds(dl, box, &err), SCM_ERR_SIZE, "no points");
        scm_graphic_destroy(empty);
    }
    {
        /* An older, shorter item struct gets only its fields. */
        scm_display_item small;
        memset(&small, 0x33, sizeof small);
        small.struct_size = offsetof(scm_display_item, n_points);
        expect_ok(scm_graphic_render(g, config, 2, NULL, 0, dl, NULL));
        expect_ok(scm_display_list_item(dl, 0, &small, NULL));
        assert_int_equal(small.n_ops, 5);
        assert_true(small.fill == 0x33333333);
    }
    scm_display_list_destroy(dl);
    scm_graphic_destroy(g);
}

static void building_errors(void **unused)
{
    scm_graphic *g = NULL, *h = NULL;
    scm_binding pts[8], tr[2] = {{-1, 0}, {-1, 0}}, bad_tr[2] = {{5, 0}, {-1, 0}};
    scm_binding nan_tr[2] = {{-1, NAN}, {-1, 0}};
    scm_path_def d = scm_path_def_init();
    const scm_path_op starts_with_line[] = {SCM_PATH_LINE};
    const scm_path_op curve[] = {SCM_PATH_MOVE, SCM_PATH_CURVE};
    const size_t bad_frames[] = {0, 700, 0, 0};
    size_t f, item;
    scm_error err;
    (void)unused;
    expect_ok(scm_graphic_create(NULL, 2, &g, NULL));
    expect_error(&err, scm_graphic_add_frame(g, 0, SCM_TRANSFORM_ROTATE, tr, 2, &f, &err),
                 SCM_ERR_SIZE, "takes 3 parameters");
    expect_error(&err, scm_graphic_add_frame(g, 3, SCM_TRANSFORM_TRANSLATE, tr, 2, &f, &err),
                 SCM_ERR_OUT_OF_RANGE, "parent frame 3");
    expect_error(&err, scm_graphic_add_frame(g, 0, SCM_TRANSFORM_TRANSLATE, bad_tr, 2, &f,
                                             &err),
                 SCM_ERR_OUT_OF_RANGE, "parameter 5", "reads 2");
    expect_error(&err, scm_graphic_add_frame(g, 0, SCM_TRANSFORM_TRANSLATE, nan_tr, 2, &f,
                                             &err),
                 SCM_ERR_NOT_FINITE, "constant nan");
    expect_error(&err, scm_graphic_add_frame(g, 0, (scm_transform_kind)9, tr, 2, &f, &err),
                 SCM_ERR_INVALID_ARGUMENT, "unknown transform kind 9");
    {
        size_t depth, parent = 0;
        for (depth = 0; depth < SCM_MAX_FRAME_DEPTH; depth++)
            expect_ok(scm_graphic_add_frame(g, parent, SCM_TRANSFORM_TRANSLATE, tr, 2,
                                            &parent, NULL));
        expect_error(&err, scm_graphic_add_frame(g, parent, SCM_TRANSFORM_TRANSLATE, tr, 2,
                                                 &f, &err),
                     SCM_ERR_LIMIT, "64 deep");
    }
    unit_square(pts);
    d.n_ops = 1;
    d.ops = starts_with_line;
    d.n_points = 1;
    d.points = pts;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_INVALID_ARGUMENT,
                 "start with a move");
    d.ops = curve;
    d.n_ops = 2;
    d.n_points = 3;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_SIZE,
                 "take 4 points", "3 given");
    d.ops = square_ops;
    d.n_ops = 5;
    d.n_points = 4;
    d.frames = bad_frames;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_OUT_OF_RANGE,
                 "point 1 is in frame 700");
    d.frames = NULL;
    d.group = 4;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_OUT_OF_RANGE,
                 "group 4");
    d.group = SCM_NO_GROUP;
    d.fill_rgba[2] = scm_param(9);
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_OUT_OF_RANGE,
                 "fill channel 2");
    d.fill_rgba[2] = scm_const(0);
    d.struct_size = 8;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_INVALID_ARGUMENT,
                 "struct_size");
    assert_int_equal(scm_graphic_item_count(g), 0);

    /* Nesting: sizes, and no cycles. */
    expect_ok(scm_graphic_create(NULL, 1, &h, NULL));
    expect_error(&err, scm_graphic_add_instance(g, 0, h, tr, 2, &item, &err), SCM_ERR_SIZE,
                 "reads 1 parameters, 2 bindings");
    expect_ok(scm_graphic_add_instance(g, 0, h, tr, 1, &item, NULL));
    expect_error(&err, scm_graphic_add_instance(h, 0, g, tr, 2, &item, &err),
                 SCM_ERR_INVALID_ARGUMENT, "cannot contain itself");
    expect_error(&err, scm_graphic_add_tug_nested(g, "p", 0, 0, &f, &err),
                 SCM_ERR_OUT_OF_RANGE, "0 tug points");
    expect_error(&err, scm_graphic_add_tug_point(g, "p", 0, 0, &f, &err),
                 SCM_ERR_OUT_OF_RANGE, "path 0 does not exist");
    expect_ok(scm_graphic_add_tug_frame(g, "origin", 1, &f, NULL));
    expect_error(&err, scm_graphic_add_tug_frame(g, "origin", 1, &f, &err),
                 SCM_ERR_INVALID_ARGUMENT, "already a tug point named 'origin'");
    expect_error(&err, scm_graphic_add_tug_frame(g, "bad name", 1, &f, &err),
                 SCM_ERR_INVALID_ARGUMENT, "forbidden");
    expect_error(&err, scm_graphic_tug_point_index(g, "nope", &f, &err),
                 SCM_ERR_UNKNOWN_NAME, "'nope'");
    expect_ok(scm_graphic_tug_point_index(g, "origin", &f, NULL));
    assert_int_equal(f, 0);
    scm_graphic_destroy(h); /* g keeps its reference */
    scm_graphic_destroy(g);
}

/* The rest of the building refusals, each naming the culprit and adding
 * nothing; and what drawing clamps when bindings go out of range. */
static void more_building_errors_and_clamps(void **unused)
{
    scm_graphic *g = NULL, *chain[17];
    scm_binding pts[8], none[1];
    scm_path_def d = scm_path_def_init();
    const scm_path_op odd[] = {SCM_PATH_MOVE, (scm_path_op)42};
    size_t f, item, i, items;
    scm_error err;
    (void)unused;
    expect_ok(scm_graphic_create(NULL, 3, &g, NULL));
    unit_square(pts);
    d.n_ops = 2;
    d.ops = odd;
    d.n_points = 1;
    d.points = pts;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_INVALID_ARGUMENT,
                 "segment 1 has unknown operation 42");
    d.n_ops = 5;
    d.ops = square_ops;
    d.n_points = 4;
    d.points = NULL;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_INVALID_ARGUMENT,
                 "points is NULL");
    d.points = pts;
    d.join = (scm_line_join)7;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_INVALID_ARGUMENT,
                 "unknown join 7");
    d.join = SCM_JOIN_MITER;
    d.fill_rule = (scm_fill_rule)5;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_INVALID_ARGUMENT,
                 "scm_graphic_add_path");
    d.fill_rule = SCM_FILL_NONZERO;
    d.n_dashes = 2;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_INVALID_ARGUMENT,
                 "dashes is NULL");
    d.n_dashes = 0;
    d.n_ops = 0;
    expect_error(&err, scm_graphic_add_path(g, &d, &item, &err), SCM_ERR_INVALID_ARGUMENT,
                 "no segments");
    assert_int_equal(scm_graphic_item_count(g), 0);
    /* Tug points and frame names. */
    item = add_square(g, 0, SCM_NO_GROUP);
    expect_error(&err, scm_graphic_add_tug_point(g, "corner", 0, 4, &f, &err),
                 SCM_ERR_OUT_OF_RANGE, "path 0 has 4 points, not 5");
    expect_error(&err, scm_graphic_add_tug_frame(g, "far", 3, &f, &err), SCM_ERR_OUT_OF_RANGE,
                 "frame 3 does not exist");
    expect_error(&err, scm_graphic_add_tug_nested(g, "eye", item, 0, &f, &err),
                 SCM_ERR_INVALID_ARGUMENT, "item 0 is not a nested instance");
    expect_error(&err, scm_graphic_name_frame(g, 0, "root2", &err), SCM_ERR_OUT_OF_RANGE,
                 "frame 0 is not an added frame");
    {
        scm_binding tr[2] = {{0, 0}, {1, 0}};
        size_t a, b;
        expect_ok(scm_graphic_add_frame(g, 0, SCM_TRANSFORM_TRANSLATE, tr, 2, &a, NULL));
        expect_ok(scm_graphic_add_frame(g, 0, SCM_TRANSFORM_TRANSLATE, tr, 2, &b, NULL));
        expect_ok(scm_graphic_name_frame(g, a, "arm", NULL));
        expect_error(&err, scm_graphic_name_frame(g, b, "arm", &err), SCM_ERR_INVALID_ARGUMENT,
                     "already named");
        assert_string_equal(scm_graphic_frame_name(g, a), "arm");
        assert_null(scm_graphic_frame_name(g, b));
        assert_null(scm_graphic_frame_name(g, 99));
    }
    /* Instances: in a frame that exists, 16 graphics deep at most. */
    expect_ok(scm_graphic_create(NULL, 0, &chain[0], NULL));
    expect_error(&err, scm_graphic_add_instance(g, 9, chain[0], none, 0, &item, &err),
                 SCM_ERR_OUT_OF_RANGE, "frame 9 does not exist");
    for (i = 1; i < 17; i++) {
        scm_status st;
        expect_ok(scm_graphic_create(NULL, 0, &chain[i], NULL));
        st = scm_graphic_add_instance(chain[i], 0, chain[i - 1], none, 0, &item, &err);
        if (i < 16)
            assert_int_equal(st, SCM_OK);
        else
            expect_error(&err, st, SCM_ERR_LIMIT, "nest more than 16 deep");
    }
    for (i = 0; i < 17; i++)
        scm_graphic_destroy(chain[i]);
    scm_graphic_destroy(g);

    /* Drawn out of range: a negative width draws none, a miter limit below
     * 1 draws as 1, gradient offsets that decrease hold at the last. */
    {
        scm_gradient_def gd = scm_gradient_def_init();
        scm_display_list *dl = NULL;
        scm_display_item it = scm_display_item_init();
        const double config[3] = {-2.0, 0.25, 0.5};
        expect_ok(scm_graphic_create(NULL, 3, &g, NULL));
        d = scm_path_def_init();
        d.n_ops = 5;
        d.ops = square_ops;
        d.n_points = 4;
        d.points = pts;
        d.stroke = 1;
        d.stroke_width = scm_param(0);
        d.miter_limit = scm_param(1);
        gd.kind = SCM_GRADIENT_LINEAR;
        gd.points[2] = scm_const(1);
        gd.n_stops = 2;
        gd.stops[0][0] = scm_param(2); /* 0.5, then 0.25: decreasing */
        gd.stops[1][0] = scm_param(1);
        for (i = 1; i < 5; i++)
            gd.stops[0][i] = gd.stops[1][i] = scm_const(1);
        d.fill = 1;
        d.fill_gradient = &gd;
        expect_ok(scm_graphic_add_path(g, &d, &items, NULL));
        expect_ok(scm_display_list_create(NULL, &dl, NULL));
        expect_ok(scm_graphic_render(g, config, 3, NULL, 0, dl, NULL));
        expect_ok(scm_display_list_item(dl, 0, &it, NULL));
        assert_near(it.stroke_width, 0, 0);
        assert_near(it.miter_limit, 1, 0);
        assert_non_null(it.fill_gradient);
        assert_near(it.fill_gradient->stops[0][0], 0.5, 0);
        assert_near(it.fill_gradient->stops[1][0], 0.5, 0);
        scm_display_list_destroy(dl);
        scm_graphic_destroy(g);
    }
}

/* ---- tug points against finite differences ----------------------------- */

/* A random chain of frames of random kinds, every transform number bound
 * to its own parameter, a path point in the last frame and a tug point on
 * it and on the frame's origin; nested once more through an instance. */
static scm_graphic *random_chain(test_rng *rng, size_t n_params, size_t depth,
                                 size_t *next_param, size_t *tug_point, size_t *tug_frame)
{
    static const size_t counts[] = {2, 3, 4, 6, 4};
    scm_graphic *g = NULL;
    scm_binding pts[2];
    const scm_path_op ops[] = {SCM_PATH_MOVE};
    scm_path_def d = scm_path_def_init();
    size_t f = 0, i, k;
    expect_ok(scm_graphic_create(NULL, n_params, &g, NULL));
    for (i = 0; i < depth; i++) {
        scm_transform_kind kind = (scm_transform_kind)rng_below(rng, 5);
        scm_binding b[6];
        for (k = 0; k < counts[kind]; k++)
            b[k] = rng_below(rng, 5) == 0 ? scm_const(rng_uniform(rng))
                                          : scm_param((*next_param)++ % n_params);
        expect_ok(scm_graphic_add_frame(g, f, kind, b, counts[kind], &f, NULL));
    }
    pts[0] = scm_param((*next_param)++ % n_params);
    pts[1] = scm_const(0.3);
    d.n_ops = 1;
    d.ops = ops;
    d.n_points = 1;
    d.points = pts;
    d.frame = f;
    expect_ok(scm_graphic_add_path(g, &d, NULL, NULL));
    expect_ok(scm_graphic_add_tug_point(g, "tip", 0, 0, tug_point, NULL));
    expect_ok(scm_graphic_add_tug_frame(g, "frame", f, tug_frame, NULL));
    return g;
}

static void check_jacobian(const scm_graphic *g, size_t point, double *config, size_t n)
{
    double jac[2 * 40], xy[2], plus[2], minus[2];
    size_t p;
    const double h = 1e-6;
    expect_ok(scm_graphic_tug_point_position(g, point, config, n, xy, jac, 2 * n, NULL));
    for (p = 0; p < n; p++) {
        double saved = config[p];
        config[p] = saved + h;
        expect_ok(scm_graphic_tug_point_position(g, point, config, n, plus, NULL, 0, NULL));
        config[p] = saved - h;
        expect_ok(scm_graphic_tug_point_position(g, point, config, n, minus, NULL, 0, NULL));
        config[p] = saved;
        assert_near(jac[p], (plus[0] - minus[0]) / (2 * h), 1e-6);
        assert_near(jac[n + p], (plus[1] - minus[1]) / (2 * h), 1e-6);
    }
}

static void tug_point_jacobians_match_finite_differences(void **unused)
{
    test_rng rng = {31};
    int round;
    (void)unused;
    for (round = 0; round < 300; round++) {
        size_t n = 12 + rng_below(&rng, 20), next = 0, tp, tf, i, item, ctp, ctf, np, nf;
        size_t depth = 1 + rng_below(&rng, 5);
        double config[40];
        scm_graphic *child = random_chain(&rng, 6, 1 + rng_below(&rng, 3), &next, &ctp, &ctf);
        scm_graphic *g;
        scm_binding bind[6];
        size_t gnext = 0;
        g = random_chain(&rng, n, depth, &gnext, &tp, &tf);
        /* The child, in the parent's deepest frame, its parameters bound to
         * the parent's (some shared with the chain's, some constants). */
        for (i = 0; i < 6; i++)
            bind[i] = rng_below(&rng, 4) == 0 ? scm_const(0.5) : scm_param(rng_below(&rng, n));
        expect_ok(scm_graphic_add_instance(g, scm_graphic_frame_count(g) - 1, child, bind, 6,
                                           &item, NULL));
        expect_ok(scm_graphic_add_tug_nested(g, "child-tip", item, ctp, &np, NULL));
        expect_ok(scm_graphic_add_tug_nested(g, "child-frame", item, ctf, &nf, NULL));
        for (i = 0; i < n; i++)
            config[i] = rng_uniform(&rng) * 2 - 0.5;
        check_jacobian(g, tp, config, n);
        check_jacobian(g, tf, config, n);
        check_jacobian(g, np, config, n);
        check_jacobian(g, nf, config, n);
        scm_graphic_destroy(child);
        scm_graphic_destroy(g);
    }
}

static void nested_positions_match_the_display_list(void **unused)
{
    /* An "eye" graphic (a square in a rotated frame, its angle a child
     * parameter) placed twice in a face, with the two instances' angles
     * bound to different face parameters. */
    scm_graphic *eye = NULL, *face = NULL;
    scm_display_list *dl = NULL;
    scm_binding rot[] = {scm_param(0), scm_const(0.5), scm_const(0.5)};
    scm_binding left[] = {scm_const(-3), scm_const(0)}, right[] = {scm_const(3), scm_const(0)};
    scm_binding bind0[] = {scm_param(0)}, bind1[] = {scm_param(1)};
    size_t f, fl, fr, il, ir, pl, pr, eye_tip;
    const double config[] = {0.3, -1.1};
    double xy[2], listed[2];
    (void)unused;
    expect_ok(scm_graphic_create(NULL, 1, &eye, NULL));
    expect_ok(scm_graphic_add_frame(eye, 0, SCM_TRANSFORM_ROTATE, rot, 3, &f, NULL));
    add_square(eye, f, SCM_NO_GROUP);
    expect_ok(scm_graphic_add_tug_point(eye, "corner", 0, 2, &eye_tip, NULL));
    expect_ok(scm_graphic_create(NULL, 2, &face, NULL));
    expect_ok(scm_graphic_add_frame(face, 0, SCM_TRANSFORM_TRANSLATE, left, 2, &fl, NULL));
    expect_ok(scm_graphic_add_frame(face, 0, SCM_TRANSFORM_TRANSLATE, right, 2, &fr, NULL));
    expect_ok(scm_graphic_add_instance(face, fl, eye, bind0, 1, &il, NULL));
    expect_ok(scm_graphic_add_instance(face, fr, eye, bind1, 1, &ir, NULL));
    expect_ok(scm_graphic_add_tug_nested(face, "left-corner", il, eye_tip, &pl, NULL));
    expect_ok(scm_graphic_add_tug_nested(face, "right-corner", ir, eye_tip, &pr, NULL));
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_graphic_render(face, config, 2, NULL, 0, dl, NULL));
    assert_int_equal(scm_display_list_count(dl), 2);
    expect_ok(scm_graphic_tug_point_position(face, pl, config, 2, xy, NULL, 0, NULL));
    point_of(dl, 0, 2, listed);
    assert_near(xy[0], listed[0], 1e-12);
    assert_near(xy[1], listed[1], 1e-12);
    expect_ok(scm_graphic_tug_point_position(face, pr, config, 2, xy, NULL, 0, NULL));
    point_of(dl, 1, 2, listed);
    assert_near(xy[0], listed[0], 1e-12);
    assert_near(xy[1], listed[1], 1e-12);
    /* (1,1) about (0.5,0.5) by 0.3 rad, then 3 to the left. */
    assert_near(listed[0], 3 + 0.5 + 0.5 * cos(-1.1) - 0.5 * sin(-1.1), 1e-12);
    scm_display_list_destroy(dl);
    scm_graphic_destroy(face);
    scm_graphic_destroy(eye);
}

static void instance_render_takes_the_zone_order(void **unused)
{
    /* Two items; the model's per-zone value reverses them in zone 1. */
    scm_complex *c = make_complex("a b c", "a b|b c");
    scm_space *sp = NULL;
    scm_model_def def = scm_model_default_def();
    scm_model *m = NULL;
    scm_instance *inst = NULL;
    scm_state *s = NULL;
    scm_graphic *g = NULL;
    scm_display_list *dl = NULL;
    scm_display_item it = scm_display_item_init();
    static const char *const names[] = {"x"};
    const int32_t back[] = {1, 0};
    const double configs[] = {1, 2, 3};
    double box[4];
    (void)unused;
    expect_ok(scm_space_create(NULL, 1, &c, NULL, &sp, NULL));
    scm_complex_destroy(c);
    def.discrete_count = 2;
    expect_ok(scm_model_create(&def, sp, 1, names, &m, NULL));
    expect_ok(scm_model_set_vertices(m, configs, 3, NULL));
    {
        const int32_t forward[] = {0, 1};
        expect_ok(scm_model_set_discrete_default(m, forward, 2, NULL));
    }
    expect_ok(scm_model_set_zone_discrete(m, 1, back, 2, NULL));
    expect_ok(scm_instance_create(NULL, m, &inst, NULL));
    expect_ok(scm_graphic_create(NULL, 1, &g, NULL));
    {
        scm_binding tr[] = {scm_param(0), scm_const(0)};
        size_t f;
        expect_ok(scm_graphic_add_frame(g, 0, SCM_TRANSFORM_TRANSLATE, tr, 2, &f, NULL));
        add_square(g, f, SCM_NO_GROUP);
        add_square(g, 0, SCM_NO_GROUP);
    }
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_instance_render(inst, g, dl, NULL));
    expect_ok(scm_display_list_item(dl, 0, &it, NULL));
    assert_int_equal(it.path, 0);
    expect_ok(scm_display_list_bounds(dl, box, NULL));
    assert_near(box[2], 2.0, 0); /* x = 1 at vertex a: the square spans 1..2 */
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    expect_ok(scm_state_set_vertex_index(s, 2, NULL)); /* c: zone 1 */
    expect_ok(scm_instance_move(inst, s, NULL));
    expect_ok(scm_instance_render(inst, g, dl, NULL));
    expect_ok(scm_display_list_item(dl, 0, &it, NULL));
    assert_int_equal(it.path, 1);
    scm_display_list_destroy(dl);
    scm_graphic_destroy(g);
    scm_state_destroy(s);
    scm_instance_destroy(inst);
    scm_model_destroy(m);
    scm_space_destroy(sp);
}

static void rendering_allocates_only_to_grow(void **unused)
{
    test_allocator t;
    scm_graphic *g = NULL;
    scm_display_list *dl = NULL;
    size_t i;
    long before;
    (void)unused;
    test_allocator_init(&t, -1);
    expect_ok(scm_graphic_create(NULL, 0, &g, NULL));
    for (i = 0; i < 20; i++)
        add_square(g, 0, SCM_NO_GROUP);
    expect_ok(scm_display_list_create(&t.hooks, &dl, NULL));
    expect_ok(scm_graphic_render(g, NULL, 0, NULL, 0, dl, NULL));
    before = t.allocs;
    for (i = 0; i < 10; i++)
        expect_ok(scm_graphic_render(g, NULL, 0, NULL, 0, dl, NULL));
    assert_int_equal(t.allocs, before); /* steady rendering allocates nothing */
    scm_display_list_destroy(dl);
    assert_int_equal(t.allocs, t.frees);
    scm_graphic_destroy(g);
}

static void allocation_failures(void **unused)
{
    long fail_at;
    int done = 0;
    (void)unused;
    for (fail_at = 0; !done; fail_at++) {
        test_allocator t;
        scm_graphic_def def = scm_graphic_default_def();
        scm_graphic *g = NULL;
        scm_display_list *dl = NULL;
        scm_binding tr[2] = {{0, 0}, {-1, 1}};
        scm_error err;
        scm_status st;
        size_t f, grp;
        const double config[] = {2};
        test_allocator_init(&t, fail_at);
        def.allocator = &t.hooks;
        st = scm_graphic_create(&def, 1, &g, &err);
        if (st == SCM_OK)
            st = scm_graphic_add_frame(g, 0, SCM_TRANSFORM_TRANSLATE, tr, 2, &f, &err);
        if (st == SCM_OK)
            st = scm_graphic_add_group(g, scm_const(1), &grp, NULL, &err);
        if (st == SCM_OK) {
            scm_binding pts[8];
            scm_path_def d = scm_path_def_init();
            unit_square(pts);
            d.n_ops = 5;
            d.ops = square_ops;
            d.n_points = 4;
            d.points = pts;
            d.group = grp;
            st = scm_graphic_add_path(g, &d, NULL, &err);
        }
        if (st == SCM_OK)
            st = scm_graphic_add_tug_frame(g, "f", f, NULL, &err);
        if (st == SCM_OK)
            st = scm_display_list_create(&t.hooks, &dl, &err);
        if (st == SCM_OK)
            st = scm_graphic_render(g, config, 1, NULL, 0, dl, &err);
        if (st == SCM_OK)
            done = 1;
        else
            expect_error(&err, st, SCM_ERR_NO_MEMORY, "out of memory");
        scm_display_list_destroy(dl);
        scm_graphic_destroy(g);
        assert_int_equal(t.allocs, t.frees);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(each_transform_kind),
        cmocka_unit_test(paints_groups_order_and_bounds),
        cmocka_unit_test(building_errors),
        cmocka_unit_test(more_building_errors_and_clamps),
        cmocka_unit_test(tug_point_jacobians_match_finite_differences),
        cmocka_unit_test(nested_positions_match_the_display_list),
        cmocka_unit_test(instance_render_takes_the_zone_order),
        cmocka_unit_test(rendering_allocates_only_to_grow),
        cmocka_unit_test(allocation_failures),
    };
    return cmocka_run_group_tests_name("graphic", tests, NULL, NULL);
}
