/* view.h: the fixed view of an animation, shared by scm and scm-play: the
 * first frame's bounds, grown by half, centred, so the picture does not
 * zoom from frame to frame. */
#ifndef SCM_CLI_VIEW_H
#define SCM_CLI_VIEW_H

#include <math.h>

#include <scm/scm_cairo.h>

static inline void fixed_view(const scm_display_list *dl, scm_render_options *ro)
{
    double box[4], bw, bh, s;
    if (scm_display_list_bounds(dl, box, NULL) != SCM_OK)
        return;
    bw = box[2] - box[0] > 0 ? box[2] - box[0] : 1;
    bh = box[3] - box[1] > 0 ? box[3] - box[1] : 1;
    s = fmin((ro->width - 2 * ro->margin) / (1.5 * bw),
             (ro->height - 2 * ro->margin) / (1.5 * bh));
    ro->fit = 0;
    ro->view[0] = ro->view[3] = s;
    ro->view[4] = ro->width / 2.0 - s * (box[0] + box[2]) / 2;
    ro->view[5] = ro->height / 2.0 - s * (box[1] + box[3]) / 2;
}

#endif
