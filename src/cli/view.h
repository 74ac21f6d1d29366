/* view.h: the fixed view of an animation, shared by scm and scm-play: the
 * first frame's bounds, grown by half, centred, so the picture does not
 * zoom from frame to frame. */
#ifndef SCM_CLI_VIEW_H
#define SCM_CLI_VIEW_H

#include <math.h>

#include <scm/scm_cairo.h>

/* Grows box (x0, y0, x1, y1) to hold other; while *any is 0 it becomes
 * other. */
static inline void join_box(double box[4], const double other[4], int *any)
{
    box[0] = *any ? fmin(box[0], other[0]) : other[0];
    box[1] = *any ? fmin(box[1], other[1]) : other[1];
    box[2] = *any ? fmax(box[2], other[2]) : other[2];
    box[3] = *any ? fmax(box[3], other[3]) : other[3];
    *any = 1;
}

/* A fixed picture -> output view that holds box (x0, y0, x1, y1) grown
 * `room` times about its centre, within the options' margin. */
static inline void fixed_view_box(const double box[4], double room, scm_render_options *ro)
{
    double bw = box[2] - box[0] > 0 ? box[2] - box[0] : 1;
    double bh = box[3] - box[1] > 0 ? box[3] - box[1] : 1;
    double s = fmin((ro->width - 2 * ro->margin) / (room * bw),
                    (ro->height - 2 * ro->margin) / (room * bh));
    ro->fit = 0;
    ro->view[0] = ro->view[3] = s;
    ro->view[4] = ro->width / 2.0 - s * (box[0] + box[2]) / 2;
    ro->view[5] = ro->height / 2.0 - s * (box[1] + box[3]) / 2;
}

/* A view for pictures that will move: dl's bounds with room to spare. */
static inline void fixed_view(const scm_display_list *dl, scm_render_options *ro)
{
    double box[4];
    if (scm_display_list_bounds(dl, box, NULL) == SCM_OK)
        fixed_view_box(box, 1.5, ro);
}

#endif
