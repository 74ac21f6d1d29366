/* scenes.c: the rendering tests' scenes: every transform kind, fills,
 * strokes, joins and caps, opacity, groups, curves, z-order switching at a
 * zone boundary, nesting, and the arm. */
#include "scenes.h"

#include <math.h>
#include <string.h>

#include "arm_model.h"
#include "support.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const scm_path_op square_ops[] = {SCM_PATH_MOVE, SCM_PATH_LINE, SCM_PATH_LINE,
                                         SCM_PATH_LINE, SCM_PATH_CLOSE};

static void square(scm_graphic *g, size_t frame, double x, double y, double size,
                   const double *rgb, double opacity, size_t group)
{
    scm_binding pts[8];
    scm_path_def d = scm_path_def_init();
    const double xy[] = {x, y, x + size, y, x + size, y + size, x, y + size};
    size_t i;
    for (i = 0; i < 8; i++)
        pts[i] = scm_const(xy[i]);
    d.n_ops = 5;
    d.ops = square_ops;
    d.n_points = 4;
    d.points = pts;
    d.frame = frame;
    d.fill = 1;
    for (i = 0; i < 3; i++)
        d.fill_rgba[i] = scm_const(rgb[i]);
    d.opacity = scm_const(opacity);
    d.group = group;
    expect_ok(scm_graphic_add_path(g, &d, NULL, NULL));
}

static const double red[] = {0.85, 0.15, 0.1}, green[] = {0.1, 0.6, 0.2},
                    blue[] = {0.15, 0.3, 0.85}, gold[] = {0.9, 0.7, 0.1},
                    grey[] = {0.4, 0.4, 0.4}, purple[] = {0.55, 0.2, 0.65};

static void transforms(scene *s)
{
    scm_binding tr[] = {{-1, 60}, {-1, 0}};
    scm_binding rot[] = {scm_param(0), scm_const(20), scm_const(70)};
    scm_binding sc[] = {scm_const(1.5), scm_const(0.5), scm_const(70), scm_const(70)};
    scm_binding af[] = {scm_const(1), scm_const(0.3), scm_const(-0.4), scm_const(1),
                        scm_const(0), scm_const(35)};
    scm_binding rub[] = {scm_const(60), scm_const(60), scm_param(0), scm_param(1)};
    scm_binding rub2[] = {scm_const(20), scm_const(0), scm_const(M_PI / 2), scm_const(1.5)};
    size_t f;
    expect_ok(scm_graphic_create(NULL, 2, &s->graphic, NULL));
    square(s->graphic, 0, 0, 0, 20, grey, 1, SCM_NO_GROUP); /* the reference */
    expect_ok(scm_graphic_add_frame(s->graphic, 0, SCM_TRANSFORM_TRANSLATE, tr, 2, &f, NULL));
    square(s->graphic, f, 0, 0, 20, red, 1, SCM_NO_GROUP);
    expect_ok(scm_graphic_add_frame(s->graphic, 0, SCM_TRANSFORM_ROTATE, rot, 3, &f, NULL));
    square(s->graphic, f, 10, 60, 20, green, 1, SCM_NO_GROUP);
    expect_ok(scm_graphic_add_frame(s->graphic, 0, SCM_TRANSFORM_SCALE, sc, 4, &f, NULL));
    square(s->graphic, f, 60, 60, 20, blue, 1, SCM_NO_GROUP);
    expect_ok(scm_graphic_add_frame(s->graphic, 0, SCM_TRANSFORM_AFFINE, af, 6, &f, NULL));
    square(s->graphic, f, 0, 0, 20, gold, 1, SCM_NO_GROUP);
    expect_ok(scm_graphic_add_frame(s->graphic, 0, SCM_TRANSFORM_RUBBER, rub, 4, &f, NULL));
    square(s->graphic, f, 0, 0, 12, purple, 1, SCM_NO_GROUP);
    expect_ok(scm_graphic_add_frame(s->graphic, f, SCM_TRANSFORM_RUBBER, rub2, 4, &f, NULL));
    square(s->graphic, f, 0, 0, 8, grey, 0.8, SCM_NO_GROUP);
    s->config[0] = 0.5;
    s->config[1] = 2.0;
    s->n_config = 2;
}

static void paints(scene *s)
{
    const scm_path_op zig_ops[] = {SCM_PATH_MOVE, SCM_PATH_LINE, SCM_PATH_LINE};
    const scm_line_join joins[] = {SCM_JOIN_MITER, SCM_JOIN_ROUND, SCM_JOIN_BEVEL};
    const scm_line_cap caps[] = {SCM_CAP_BUTT, SCM_CAP_ROUND, SCM_CAP_SQUARE};
    size_t i, group;
    expect_ok(scm_graphic_create(NULL, 0, &s->graphic, NULL));
    for (i = 0; i < 3; i++) { /* thick open strokes: the joins and caps */
        scm_binding pts[6];
        scm_path_def d = scm_path_def_init();
        const double xy[] = {8, 12, 20, 2, 32, 12};
        size_t k;
        for (k = 0; k < 6; k++)
            pts[k] = scm_const(xy[k] + (k % 2 ? 18.0 * (double)i : 0.0));
        d.n_ops = 3;
        d.ops = zig_ops;
        d.n_points = 3;
        d.points = pts;
        d.stroke = 1;
        d.stroke_rgba[2] = scm_const(0.6);
        d.stroke_width = scm_const(6);
        d.join = joins[i];
        d.cap = caps[i];
        expect_ok(scm_graphic_add_path(s->graphic, &d, NULL, NULL));
    }
    /* Fill and stroke at half opacity: no darker ring inside the stroke. */
    {
        scm_binding pts[8];
        scm_path_def d = scm_path_def_init();
        const double xy[] = {50, 8, 80, 8, 80, 38, 50, 38};
        size_t k;
        for (k = 0; k < 8; k++)
            pts[k] = scm_const(xy[k]);
        d.n_ops = 5;
        d.ops = square_ops;
        d.n_points = 4;
        d.points = pts;
        d.fill = 1;
        d.fill_rgba[0] = scm_const(0.9);
        d.stroke = 1;
        d.stroke_width = scm_const(6);
        d.opacity = scm_const(0.5);
        expect_ok(scm_graphic_add_path(s->graphic, &d, NULL, NULL));
    }
    /* Two overlapping squares at opacity 0.5 each, and the same in a group
     * of opacity 0.5: only the first pair shows the overlap. */
    square(s->graphic, 0, 44, 50, 22, green, 0.5, SCM_NO_GROUP);
    square(s->graphic, 0, 56, 62, 22, green, 0.5, SCM_NO_GROUP);
    expect_ok(scm_graphic_add_group(s->graphic, scm_const(0.5), &group, NULL, NULL));
    square(s->graphic, 0, 4, 60, 22, blue, 1, group);
    square(s->graphic, 0, 16, 72, 22, blue, 1, group);
    s->n_config = 0;
}

static void curves(scene *s)
{
    const scm_path_op ops[] = {SCM_PATH_MOVE, SCM_PATH_CURVE, SCM_PATH_CURVE, SCM_PATH_CURVE,
                               SCM_PATH_CLOSE};
    const double xy[] = {10, 50, 10, 10, 60, 0, 70, 30, 80, 60, 90, 90, 50, 85,
                         30, 80, 10, 90, 10, 50};
    scm_binding pts[20];
    scm_path_def d = scm_path_def_init();
    size_t i;
    expect_ok(scm_graphic_create(NULL, 1, &s->graphic, NULL));
    for (i = 0; i < 20; i++)
        pts[i] = scm_const(xy[i]);
    pts[6] = scm_param(0); /* one control point bound to the configuration */
    d.n_ops = 5;
    d.ops = ops;
    d.n_points = 10;
    d.points = pts;
    d.fill = 1;
    d.fill_rgba[0] = scm_const(0.95);
    d.fill_rgba[1] = scm_const(0.75);
    d.fill_rgba[2] = scm_const(0.3);
    d.stroke = 1;
    d.stroke_width = scm_const(3);
    d.join = SCM_JOIN_ROUND;
    expect_ok(scm_graphic_add_path(s->graphic, &d, NULL, NULL));
    s->config[0] = 95;
    s->n_config = 1;
}

/* Two overlapping squares whose front-to-back order is a model's per-zone
 * discrete value: red on top in zone 0, blue on top in zone 1. */
static void zorder(scene *s, int zone)
{
    scm_complex *c = make_complex("a b c", "a b|b c");
    scm_space *sp = NULL;
    scm_model *m = NULL;
    scm_state *st = NULL;
    scm_model_def def = scm_model_default_def();
    static const char *const names[] = {"x"};
    const double configs[] = {0, 20, 40};
    const int32_t red_on_top[] = {0, 1}, blue_on_top[] = {1, 0}; /* first drawn first */
    const double w[] = {0.5, 0.5};
    scm_binding pts[8];
    scm_path_def d = scm_path_def_init();
    size_t i;
    expect_ok(scm_space_create(NULL, 1, &c, NULL, &sp, NULL));
    scm_complex_destroy(c);
    def.discrete_count = 2;
    expect_ok(scm_model_create(&def, sp, 1, names, &m, NULL));
    expect_ok(scm_model_set_vertices(m, configs, 3, NULL));
    expect_ok(scm_model_set_zone_discrete(m, 0, red_on_top, 2, NULL));
    expect_ok(scm_model_set_zone_discrete(m, 1, blue_on_top, 2, NULL));
    expect_ok(scm_state_create(NULL, sp, &st, NULL));
    expect_ok(scm_state_set_factor(st, 0, (size_t)zone, w, 2, NULL));
    expect_ok(scm_model_eval(m, st, s->config, 1, NULL));
    s->n_config = 1;
    expect_ok(scm_model_discrete(m, st, s->order, 2, NULL));
    s->n_order = 2;
    expect_ok(scm_graphic_create(NULL, 1, &s->graphic, NULL));
    square(s->graphic, 0, 10, 10, 50, blue, 1, SCM_NO_GROUP);
    for (i = 0; i < 8; i++) /* the red square slides with x */
        pts[i] = scm_const((double[]){0, 35, 50, 35, 50, 85, 0, 85}[i]);
    pts[0] = pts[6] = scm_param(0);
    d.n_ops = 5;
    d.ops = square_ops;
    d.n_points = 4;
    d.points = pts;
    d.fill = 1;
    for (i = 0; i < 3; i++)
        d.fill_rgba[i] = scm_const(red[i]);
    expect_ok(scm_graphic_add_path(s->graphic, &d, NULL, NULL));
    scm_state_destroy(st);
    scm_model_destroy(m);
    scm_space_destroy(sp);
}

/* An eye (a white square with a pupil turned by its parameter) placed twice
 * in a face, each looking its own way. */
static void nesting(scene *s)
{
    scm_graphic *eye = NULL;
    scm_binding rot[] = {scm_param(0), scm_const(10), scm_const(10)};
    scm_binding at_left[] = {scm_const(15), scm_const(20)};
    scm_binding at_right[] = {scm_const(55), scm_const(20)};
    scm_binding look0[] = {scm_param(0)}, look1[] = {scm_param(1)};
    const double white[] = {1, 1, 1}, black[] = {0.05, 0.05, 0.05};
    size_t f, fl, fr;
    expect_ok(scm_graphic_create(NULL, 1, &eye, NULL));
    square(eye, 0, 0, 0, 20, white, 1, SCM_NO_GROUP);
    expect_ok(scm_graphic_add_frame(eye, 0, SCM_TRANSFORM_ROTATE, rot, 3, &f, NULL));
    square(eye, f, 10, 6, 8, black, 1, SCM_NO_GROUP);
    expect_ok(scm_graphic_create(NULL, 2, &s->graphic, NULL));
    square(s->graphic, 0, 5, 5, 80, gold, 1, SCM_NO_GROUP);
    expect_ok(scm_graphic_add_frame(s->graphic, 0, SCM_TRANSFORM_TRANSLATE, at_left, 2, &fl,
                                    NULL));
    expect_ok(scm_graphic_add_frame(s->graphic, 0, SCM_TRANSFORM_TRANSLATE, at_right, 2, &fr,
                                    NULL));
    expect_ok(scm_graphic_add_instance(s->graphic, fl, eye, look0, 1, NULL, NULL));
    expect_ok(scm_graphic_add_instance(s->graphic, fr, eye, look1, 1, NULL, NULL));
    scm_graphic_destroy(eye);
    s->config[0] = 0.0;
    s->config[1] = 2.5;
    s->n_config = 2;
}

static void arm_scene(scene *s)
{
    arm a;
    scm_state *st = NULL;
    const double elbow[] = {0.2, 0.8, 0.0}, shoulder[] = {0.0, 0.7, 0.3};
    expect_ok(arm_build(&a, 1, NULL));
    expect_ok(scm_state_create(NULL, a.space, &st, NULL));
    expect_ok(scm_state_set_factor_weights(st, 0, elbow, 3, NULL));
    expect_ok(scm_state_set_factor_weights(st, 1, shoulder, 3, NULL));
    expect_ok(scm_model_eval(a.model, st, s->config, 30, NULL));
    s->n_config = 30;
    s->fit = 1;
    s->graphic = scm_graphic_reference(a.graphic);
    scm_state_destroy(st);
    arm_free(&a);
}

size_t scene_count(void) { return 7; }

void scene_build(size_t i, scene *s)
{
    memset(s, 0, sizeof *s);
    switch (i) {
    case 0: s->name = "transforms"; transforms(s); break;
    case 1: s->name = "paints"; paints(s); break;
    case 2: s->name = "curves"; curves(s); break;
    case 3: s->name = "zorder-zone0"; zorder(s, 0); break;
    case 4: s->name = "zorder-zone1"; zorder(s, 1); break;
    case 5: s->name = "nesting"; nesting(s); break;
    default: s->name = "arm"; arm_scene(s); break;
    }
}

void scene_free(scene *s)
{
    scm_graphic_destroy(s->graphic);
    s->graphic = NULL;
}
