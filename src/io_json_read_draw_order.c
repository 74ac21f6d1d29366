/* io_json_read_draw_order.c: the "draw_order" section: the order the
 * scene draws its models in. */
#include <string.h>

#include "internal.h" /* SCM__NONE */
#include "io_json_read.h"

/* A list of every model's name, once each, into order. */
static scm_status model_order(loader *ld, json_t *obj, size_t *order)
{
    scm_scene *sc = ld->file->scene;
    const char **names;
    size_t n, i;
    scm_status st;
    names = scm__calloc(&ld->file->alloc, scm_scene_model_count(sc) + 1, sizeof *names);
    if (names == NULL)
        return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    {
        size_t old = enter_key(ld, "models");
        st = get_names(ld, json_object_get(obj, "models"), names, scm_scene_model_count(sc) + 1,
                       &n);
        if (st == SCM_OK && n != scm_scene_model_count(sc))
            st = fail_at(ld, SCM_ERR_SIZE, "%zu models named, the scene has %zu (name each "
                         "once)", n, scm_scene_model_count(sc));
        for (i = 0; i < n && st == SCM_OK; i++) {
            size_t o = enter_index(ld, i);
            if (scm_scene_model_index(sc, names[i], &order[i], NULL) != SCM_OK)
                st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no model named '%s'", names[i]);
            leave(ld, o);
        }
        leave(ld, old);
    }
    scm__free(&ld->file->alloc, names);
    return st;
}

/* "draw_order": {"models": [...], "zones": [{"zone": {"turn": 1}, "models":
 * [...]}]}: the scene's draw order and its per-zone alternatives. */
scm_status load_draw_order(loader *ld)
{
    static const char *const allowed[] = {"models", "zones", NULL};
    static const char *const zone_allowed[] = {"zone", "models", NULL};
    scm_scene *sc = ld->file->scene;
    json_t *obj = json_object_get(ld->file->root, "draw_order"), *zones;
    size_t *order, old, n = 0, i;
    scm_status st;
    if (obj == NULL)
        return SCM_OK;
    old = enter_key(ld, "draw_order");
    order = scm__calloc(&ld->file->alloc, scm_scene_model_count(sc) + 1, sizeof *order);
    st = order ? check_object(ld, obj, allowed, NULL)
               : scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    if (st == SCM_OK && json_object_get(obj, "models")) {
        st = model_order(ld, obj, order);
        if (st == SCM_OK && (st = scm_scene_set_draw_order(sc, order,
                                                           scm_scene_model_count(sc),
                                                           ld->err)) != SCM_OK)
            st = passed_on(ld, st);
    }
    zones = json_object_get(obj, "zones");
    if (st == SCM_OK && zones != NULL) {
        size_t o = enter_key(ld, "zones");
        st = get_array(ld, zones, &n);
        for (i = 0; i < n && st == SCM_OK; i++) {
            json_t *z = json_array_get(zones, i), *zone;
            size_t factors[SCM_MAX_FACTORS], simplices[SCM_MAX_FACTORS], k = 0, o2;
            const char *key;
            json_t *v;
            o2 = enter_index(ld, i);
            st = check_object(ld, z, zone_allowed, zone_allowed);
            zone = st == SCM_OK ? json_object_get(z, "zone") : NULL;
            if (st == SCM_OK && (!json_is_object(zone) || json_object_size(zone) == 0 ||
                                 json_object_size(zone) > SCM_MAX_FACTORS)) {
                size_t o3 = enter_key(ld, "zone");
                st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected an object of 1 to %d "
                             "factors, each with a simplex index", SCM_MAX_FACTORS);
                leave(ld, o3);
            }
            if (st == SCM_OK) {
                size_t o3 = enter_key(ld, "zone");
                json_object_foreach(zone, key, v) {
                    size_t o4 = enter_key(ld, key);
                    if (scm_scene_factor_index(sc, key, &factors[k], NULL) != SCM_OK)
                        st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no factor named '%s'", key);
                    else
                        st = get_index(ld, v, &simplices[k]);
                    leave(ld, o4);
                    k++;
                    if (st != SCM_OK)
                        break;
                }
                leave(ld, o3);
            }
            if (st == SCM_OK)
                st = model_order(ld, z, order);
            if (st == SCM_OK &&
                (st = scm_scene_add_zone_draw_order(sc, factors, simplices, k, order,
                                                    scm_scene_model_count(sc), ld->err)))
                st = passed_on(ld, st);
            leave(ld, o2);
        }
        leave(ld, o);
    }
    scm__free(&ld->file->alloc, order);
    leave(ld, old);
    return st;
}
