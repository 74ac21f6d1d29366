/* io_json_read.h: what the scene-file readers (io_json_read*.c, one per
 * section of docs/format.md) share: short names for the error-location
 * calls, the MEMBER macro and the typed readers. Each reader's functions
 * keep their short names here, #defined to scm__json_ ones. */
#ifndef SCM_IO_JSON_READ_H
#define SCM_IO_JSON_READ_H

#include "io_json.h"

/* Short local names for the error-location functions every reader calls. */
#define fail_at scm__json_fail
#define passed_on scm__json_passed_on
#define enter_key scm__json_enter_key
#define enter_index scm__json_enter_index
#define leave scm__json_leave

/* Member `key` of obj (which must exist) through a reader, with the path. */
#define MEMBER(ld, obj, key, call)                                            \
    do {                                                                      \
        size_t old_ = enter_key((ld), (key));                                 \
        json_t *v_ = json_object_get((obj), (key));                           \
        scm_status st_ = (call);                                              \
        leave((ld), old_);                                                    \
        if (st_ != SCM_OK)                                                    \
            return st_;                                                       \
    } while (0)

typedef scm_status (*scene_index_fn)(const scm_scene *scene, const char *name, size_t *index,
                                     scm_error *err);

/* io_json_read_values.c */
/* Where name is among the first n names (NULL entries are unnamed), or
 * SCM__NONE: clips and behaviours by name. */
#define find_name scm__json_find_name
size_t find_name(const char *const *names, size_t n, const char *name);
/* Checks that obj is an object with no field outside `allowed` (a
 * NULL-terminated list) and all of `required`. */
#define check_object scm__json_check_object
scm_status check_object(loader *ld, json_t *obj, const char *const *allowed,
                        const char *const *required);
#define get_array scm__json_get_array
scm_status get_array(loader *ld, json_t *v, size_t *n);
#define get_number scm__json_get_number
scm_status get_number(loader *ld, json_t *v, double *out);
#define get_index scm__json_get_index
scm_status get_index(loader *ld, json_t *v, size_t *out);
#define get_string scm__json_get_string
scm_status get_string(loader *ld, json_t *v, const char **out);
#define get_numbers scm__json_get_numbers
scm_status get_numbers(loader *ld, json_t *v, double *out, size_t n);
#define get_names scm__json_get_names
scm_status get_names(loader *ld, json_t *v, const char **out, size_t cap, size_t *n);
#define find_in_scene scm__json_find_in_scene
scm_status find_in_scene(loader *ld, json_t *obj, const char *key, const char *what,
                         scene_index_fn index_of, size_t *index);
/* The index of the scene's model, factor or tug point named by obj[key]. */
#define find_model scm__json_find_model
scm_status find_model(loader *ld, json_t *obj, const char *key, size_t *model);
#define find_factor scm__json_find_factor
scm_status find_factor(loader *ld, json_t *obj, const char *key, size_t *factor);

/* io_json_read_factors.c */
#define load_factor scm__json_load_factor
scm_status load_factor(loader *ld, json_t *obj);

/* io_json_read_graphics.c */
/* A string among the NULL-terminated names, as its index. */
#define get_enum scm__json_get_enum
scm_status get_enum(loader *ld, json_t *v, const char *const *names, int *out);
/* A graphic's object, with its parameter names, into a new graphic. */
#define load_graphic scm__json_load_graphic
scm_status load_graphic(loader *ld, json_t *obj, json_t *params, scm_graphic **out);
#define load_named_graphic scm__json_load_named_graphic
scm_status load_named_graphic(loader *ld, json_t *obj);

/* io_json_read_models.c */
#define load_model scm__json_load_model
scm_status load_model(loader *ld, json_t *obj);

/* io_json_read_tug_points.c */
#define load_tug_point scm__json_load_tug_point
scm_status load_tug_point(loader *ld, json_t *obj);

/* io_json_read_clips.c */
#define check_file_name scm__json_check_file_name
scm_status check_file_name(loader *ld, const char *name, const char *what,
                           size_t index);
#define load_clip scm__json_load_clip
scm_status load_clip(loader *ld, json_t *obj, size_t index);

/* io_json_read_behaviors.c */
#define load_behavior scm__json_load_behavior
scm_status load_behavior(loader *ld, json_t *obj);

/* io_json_read_draw_order.c */
#define load_draw_order scm__json_load_draw_order
scm_status load_draw_order(loader *ld);

#endif
