/* arm_model.c: the paper's arm; see arm_model.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "arm_model.h"

const double arm_elbow_angles[3] = {0.0, 1.0, 2.0};
const double arm_shoulder_angles[3] = {-0.6, 0.0, 0.6};

enum { ROOT = 0, UPPER = 1, FORE = 2, HAND = 3 };
enum { N_POINTS = 14, N_PARAMS = 2 + 2 * N_POINTS };

/* The straight arm's outline (y grows downward): shoulder -> elbow top ->
 * hand -> elbow bottom -> shoulder, each point with the frame it moves
 * with. The joints: shoulder (0, 0), elbow (100, 0), hand (200, 0). */
static const double outline[N_POINTS][2] = {
    {0, -18},                              /* shoulder top (absolute) */
    {85, -15},                             /* upper arm top */
    {95, -15}, {105, -12}, {115, -12},     /* elbow top: curve */
    {195, -12},                            /* forearm top */
    {205, -12}, {205, 12}, {195, 12},      /* the hand: curve */
    {115, 12},                             /* forearm bottom */
    {105, 12}, {95, 15}, {85, 15},         /* elbow bottom: curve */
    {0, 18},                               /* shoulder bottom (absolute) */
};
static const size_t frames[N_POINTS] = {ROOT, UPPER, UPPER, FORE, FORE, FORE, FORE,
                                        FORE, FORE, FORE, FORE, UPPER, UPPER, ROOT};
static const scm_path_op ops[] = {SCM_PATH_MOVE, SCM_PATH_LINE, SCM_PATH_CURVE,
                                  SCM_PATH_LINE, SCM_PATH_CURVE, SCM_PATH_LINE,
                                  SCM_PATH_CURVE, SCM_PATH_LINE, SCM_PATH_CLOSE};

/* One configuration: the angles, then the outline's coordinates, each in
 * its own frame. Bent, the inner elbow points meet at the crease, where the
 * upper arm's bottom edge (y = 15) crosses the forearm's (y' = 12). */
static void configuration(double elbow, double shoulder, int reparameterized, double *x)
{
    size_t i;
    x[0] = shoulder;
    x[1] = elbow;
    for (i = 0; i < N_POINTS; i++) {
        x[2 + 2 * i] = outline[i][0];
        x[2 + 2 * i + 1] = outline[i][1];
    }
    if (reparameterized && elbow > 0) {
        double c = cos(elbow), s = sin(elbow), u = (15 - 12 * c) / s;
        double crease_upper[2], crease_fore[2];
        crease_upper[0] = 100 + u * c - 12 * s;
        crease_upper[1] = 15;
        crease_fore[0] = 100 + u;
        crease_fore[1] = 12;
        for (i = 9; i <= 10; i++) { /* forearm bottom end, first control */
            x[2 + 2 * i] = crease_fore[0];
            x[2 + 2 * i + 1] = crease_fore[1];
        }
        for (i = 11; i <= 12; i++) { /* second control, upper arm bottom end */
            x[2 + 2 * i] = crease_upper[0];
            x[2 + 2 * i + 1] = crease_upper[1];
        }
    }
}

static scm_status build_graphic(arm *a, scm_error *err)
{
    scm_binding upper[] = {scm_param(0), scm_const(0), scm_const(0)};
    scm_binding fore[] = {scm_param(1), scm_const(100), scm_const(0)};
    scm_binding hand[] = {scm_const(200), scm_const(0)};
    scm_binding points[2 * N_POINTS];
    scm_path_def d = scm_path_def_init();
    size_t i, f;
    scm_status st = scm_graphic_create(NULL, N_PARAMS, &a->graphic, err);
    if (st == SCM_OK)
        st = scm_graphic_add_frame(a->graphic, ROOT, SCM_TRANSFORM_ROTATE, upper, 3, &f, err);
    if (st == SCM_OK)
        st = scm_graphic_add_frame(a->graphic, UPPER, SCM_TRANSFORM_ROTATE, fore, 3, &f, err);
    if (st == SCM_OK)
        st = scm_graphic_add_frame(a->graphic, FORE, SCM_TRANSFORM_TRANSLATE, hand, 2, &f,
                                   err);
    if (st != SCM_OK)
        return st;
    for (i = 0; i < 2 * N_POINTS; i++)
        points[i] = scm_param(2 + i);
    d.n_ops = sizeof ops / sizeof ops[0];
    d.ops = ops;
    d.n_points = N_POINTS;
    d.points = points;
    d.frames = frames;
    d.fill = 1;
    d.fill_rgba[0] = scm_const(0.96);
    d.fill_rgba[1] = scm_const(0.80);
    d.fill_rgba[2] = scm_const(0.66);
    d.stroke = 1;
    d.stroke_rgba[0] = d.stroke_rgba[1] = d.stroke_rgba[2] = scm_const(0.2);
    d.stroke_width = scm_const(2.5);
    d.join = SCM_JOIN_ROUND;
    a->outline = 0;
    st = scm_graphic_add_path(a->graphic, &d, NULL, err);
    if (st == SCM_OK)
        st = scm_graphic_add_tug_frame(a->graphic, "hand", HAND, &a->hand, err);
    return st;
}

scm_status arm_build(arm *a, int reparameterized, scm_error *err)
{
    static const char *const elbow_syms[] = {"e1", "e2", "e3"};
    static const char *const shoulder_syms[] = {"s1", "s2", "s3"};
    static const char *const chain_members[] = {"e1", "e2", "e2", "e3"};
    static const char *const shoulder_members[] = {"s1", "s2", "s2", "s3"};
    static const size_t sizes[] = {2, 2};
    static const char *const factor_names[] = {"elbow", "shoulder"};
    const char *param_names[N_PARAMS];
    char name_buf[N_PARAMS][12];
    scm_complex *f[2] = {NULL, NULL};
    double configs[9 * N_PARAMS];
    size_t i, e, s;
    scm_status st;
    memset(a, 0, sizeof *a);
    st = scm_complex_create_named(NULL, 3, elbow_syms, 2, sizes, chain_members, &f[0], err);
    if (st == SCM_OK)
        st = scm_complex_create_named(NULL, 3, shoulder_syms, 2, sizes, shoulder_members,
                                      &f[1], err);
    if (st == SCM_OK)
        st = scm_space_create(NULL, 2, f, factor_names, &a->space, err);
    scm_complex_destroy(f[0]);
    scm_complex_destroy(f[1]);
    if (st != SCM_OK)
        return st;
    param_names[0] = "shoulder";
    param_names[1] = "elbow";
    for (i = 0; i < N_POINTS; i++) {
        snprintf(name_buf[2 + 2 * i], sizeof name_buf[0], "p%zu.x", i);
        snprintf(name_buf[3 + 2 * i], sizeof name_buf[0], "p%zu.y", i);
        param_names[2 + 2 * i] = name_buf[2 + 2 * i];
        param_names[3 + 2 * i] = name_buf[3 + 2 * i];
    }
    st = scm_model_create(NULL, a->space, N_PARAMS, param_names, &a->model, err);
    for (e = 0; e < 3 && st == SCM_OK; e++)
        for (s = 0; s < 3; s++) /* vertex (e, s) is e * 3 + s */
            configuration(arm_elbow_angles[e], arm_shoulder_angles[s], reparameterized,
                          configs + (e * 3 + s) * N_PARAMS);
    if (st == SCM_OK)
        st = scm_model_set_vertices(a->model, configs, 9 * N_PARAMS, err);
    if (st == SCM_OK)
        st = build_graphic(a, err);
    if (st != SCM_OK)
        arm_free(a);
    return st;
}

void arm_free(arm *a)
{
    scm_graphic_destroy(a->graphic);
    scm_model_destroy(a->model);
    scm_space_destroy(a->space);
    memset(a, 0, sizeof *a);
}
