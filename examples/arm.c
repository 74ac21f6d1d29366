/* arm: the paper's arm (section 3), dragged by its hand.
 *
 * The hand is tugged around a loop that crosses all four zones of the
 * elbow x shoulder state space; the program prints where the hand is asked
 * to go, where it went, and the zone, and, built with cairo, writes every
 * tenth frame as a PNG into the folder given on the command line.
 *
 *     scm-example-arm [FOLDER]
 */
#include <math.h>
#include <stdio.h>

#include <scm/scm.h>
#if SCM_HAS_CAIRO
#include <scm/scm_cairo.h>
#endif

#include "arm_model.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int fail(const scm_error *err)
{
    fprintf(stderr, "scm-example-arm: %s\n", err->message);
    return 1;
}

int main(int argc, char **argv)
{
    const char *folder = argc > 1 ? argv[1] : NULL;
    arm a;
    scm_instance *inst = NULL;
    scm_tugger *tugger = NULL;
    scm_display_list *dl = NULL;
    scm_error err;
    double config[30], worst = 0;
    int step, status = 0;
    if (arm_build(&a, 1, &err) != SCM_OK)
        return fail(&err);
    if (scm_instance_create(NULL, a.model, &inst, &err) != SCM_OK ||
        scm_tugger_create(NULL, a.space, 2, &tugger, &err) != SCM_OK ||
        scm_display_list_create(NULL, &dl, &err) != SCM_OK) {
        status = fail(&err);
        goto done;
    }
    printf("%4s %20s %20s %5s\n", "step", "goal", "hand", "zone");
    for (step = 0; step <= 120; step++) {
        /* The goal: where the hand would be at these joint angles. */
        double phase = 2 * M_PI * step / 120.0;
        double shoulder = 0.5 * sin(phase), elbow = 1.0 - 0.9 * cos(phase);
        double goal[2], hand[2];
        scm_tug_report rep = scm_tug_report_init();
        goal[0] = 100 * cos(shoulder) + 100 * cos(shoulder + elbow);
        goal[1] = 100 * sin(shoulder) + 100 * sin(shoulder + elbow);
        if (scm_instance_tug_points(inst, tugger, a.graphic, &a.hand, 1, goal, NULL, NULL,
                                    &rep, &err) != SCM_OK ||
            scm_instance_eval(inst, config, 30, &err) != SCM_OK ||
            scm_graphic_tug_point_position(a.graphic, a.hand, config, 30, hand, NULL, 0,
                                           &err) != SCM_OK) {
            status = fail(&err);
            goto done;
        }
        worst = rep.residual_after > worst ? rep.residual_after : worst;
        if (step % 10 != 0)
            continue;
        printf("%4d (%8.2f, %8.2f) (%8.2f, %8.2f) %5zu\n", step, goal[0], goal[1], hand[0],
               hand[1], scm_state_zone(scm_instance_state(inst)));
#if SCM_HAS_CAIRO
        if (folder != NULL) {
            char path[1024];
            scm_render_options o = scm_render_default_options();
            o.fit = 0;
            o.width = o.height = 320;
            o.view[4] = 100; /* the shoulder a little left of centre */
            o.view[5] = 160;
            o.background[0] = o.background[1] = o.background[2] = o.background[3] = 1;
            snprintf(path, sizeof path, "%s/arm-%03d.png", folder, step);
            if (scm_graphic_render(a.graphic, config, 30, NULL, 0, dl, &err) != SCM_OK ||
                scm_cairo_write_file(dl, SCM_FORMAT_PNG, path, &o, &err) != SCM_OK) {
                status = fail(&err);
                goto done;
            }
        }
#endif
    }
    printf("the hand followed every goal to within %.1e\n", worst);
    if (folder != NULL)
        printf("frames written to %s/arm-*.png\n", folder);
done:
    scm_display_list_destroy(dl);
    scm_tugger_destroy(tugger);
    scm_instance_destroy(inst);
    arm_free(&a);
    (void)folder;
    return status;
}
