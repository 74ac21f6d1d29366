/* io_json_read_tug_points.c: the "tug_points" section: the scene's named
 * points on models' graphics. */
#include <string.h>

#include "io_json_read.h"

scm_status load_tug_point(loader *ld, json_t *obj)
{
    static const char *const allowed[] = {"name", "model", "point", "locked", NULL};
    static const char *const required[] = {"name", "model", "point", NULL};
    const char *name, *point, *locked[SCM_MAX_FACTORS];
    size_t model, gp, n_locked = 0;
    scm_graphic *g;
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "name", get_string(ld, v_, &name));
    st = find_model(ld, obj, "model", &model);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "point", get_string(ld, v_, &point));
    g = scm_scene_model_graphic(ld->file->scene, model);
    if (g == NULL || scm_graphic_tug_point_index(g, point, &gp, NULL) != SCM_OK) {
        size_t old = enter_key(ld, "point");
        st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "the model's graphic has no tug point '%s'",
                     point);
        leave(ld, old);
        return st;
    }
    if (json_object_get(obj, "locked"))
        MEMBER(ld, obj, "locked", get_names(ld, v_, locked, SCM_MAX_FACTORS, &n_locked));
    st = scm_scene_add_tug_point(ld->file->scene, name, model, gp, locked, n_locked, NULL,
                                 ld->err);
    return st == SCM_OK ? SCM_OK : passed_on(ld, st);
}
