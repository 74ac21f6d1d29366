/* view_map.h: window pixels <-> picture coordinates through a view, the six
 * numbers (a b c d e f) of scm_render_options.view and
 * scm_mesh_options.transform: window = (a x + c y + e, b x + d y + f).
 * Shared by scm-view and examples/gpu_host.c, which map the pointer back
 * into the picture to tug. Needs only the C library and scm.h (gpu_host
 * has no cairo). */
#ifndef SCM_CLI_VIEW_MAP_H
#define SCM_CLI_VIEW_MAP_H

#include <stdio.h>

#include <scm/scm.h>

/* Picture point p to window pixels w. */
static inline void affine_to_window(const double t[6], const double p[2], double w[2])
{
    w[0] = t[0] * p[0] + t[2] * p[1] + t[4];
    w[1] = t[1] * p[0] + t[3] * p[1] + t[5];
}

/* Window pixels (x, y) to the picture point p: the inverse of
 * affine_to_window. The renderers refuse a view that cannot be inverted
 * before anything is drawn, so a view that drew a picture has det != 0. */
static inline void affine_to_picture(const double t[6], double x, double y, double p[2])
{
    double det = t[0] * t[3] - t[1] * t[2];
    x -= t[4];
    y -= t[5];
    p[0] = (t[3] * x - t[2] * y) / det;
    p[1] = (-t[1] * x + t[0] * y) / det;
}

/* "point NAME X Y" (window pixels through view t) on stdout for every tug
 * point of sc: what both programs print at the start and the end, which
 * their tests read to know where to drag. */
static inline void print_window_points(const scm_scene *sc, const double t[6])
{
    size_t p;
    for (p = 0; p < scm_scene_tug_point_count(sc); p++) {
        double pos[2], w[2];
        if (scm_scene_tug_point_position(sc, p, pos, NULL) != SCM_OK)
            continue;
        affine_to_window(t, pos, w);
        printf("point %s %.0f %.0f\n", scm_scene_tug_point_name(sc, p), w[0], w[1]);
    }
    fflush(stdout);
}

#endif
