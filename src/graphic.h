/* graphic.h: the graphic's layout, shared by graphic.c (building, display
 * lists), graphic_frames.c (transforms with derivatives, tug points),
 * mesh.c, mesh_buffer.c, scene.c and scene_attach.c. */
#ifndef SCM_GRAPHIC_INTERNAL_H
#define SCM_GRAPHIC_INTERNAL_H

#include "affine.h"
#include "internal.h"
#include "scm_graphic.h"

/* Nested graphics go at most this deep. */
#define SCM__MAX_NEST 16

typedef struct gpath {
    size_t n_ops, n_points;
    scm_path_op *ops;
    scm_binding *points; /* 2 per point */
    size_t *frames;      /* 1 per point */
    int fill, stroke;
    scm_binding fill_rgba[4], stroke_rgba[4], stroke_width, opacity;
    scm_line_join join;
    scm_line_cap cap;
    size_t group;
    scm_fill_rule fill_rule;
    scm_binding miter_limit, dash_offset;
    size_t n_dashes;
    scm_binding dashes[SCM_MAX_DASHES];
    scm_gradient_def *gradient[2]; /* fill, stroke; NULL: their RGBA */
} gpath;

typedef struct ggroup {
    scm_binding opacity;
    size_t *paths, n_paths, capacity;
} ggroup;

typedef struct ginstance {
    size_t frame;
    scm_graphic *child;
    scm_binding *bind; /* one per child parameter */
} ginstance;

enum { GITEM_PATH, GITEM_GROUP, GITEM_INSTANCE };
typedef struct gitem {
    int kind;
    size_t index; /* into paths, groups or instances */
} gitem;

enum { GTUG_POINT, GTUG_FRAME, GTUG_NESTED };
typedef struct gtug {
    char *name;
    int kind;
    size_t a, b; /* path and point, frame, or item and child point */
} gtug;

struct scm_graphic {
    scm__refcount refs;
    scm_allocator alloc;
    size_t n_params;
    gframe *frames;
    size_t n_frames, frames_cap;
    gpath *paths;
    size_t n_paths, paths_cap;
    ggroup *groups;
    size_t n_groups, groups_cap;
    ginstance *instances;
    size_t n_instances, instances_cap;
    gitem *items;
    size_t n_items, items_cap;
    gtug *tugs;
    size_t n_tugs, tugs_cap;
};

/* A transform and its derivatives with respect to the (few) top-level
 * parameters it depends on. */
typedef struct scm__sparse_tf {
    double t[6];
    size_t n;
    size_t key[SCM_MAX_POINT_PARAMS];
    double d[SCM_MAX_POINT_PARAMS][6];
} scm__sparse_tf;


/* Image position of tug point `point` of ctx's graphic whose root frame has
 * world transform st (consumed), with derivatives: xy, and per parameter
 * key[i] the pair dxy[i]. */
typedef struct sparse_point {
    double xy[2];
    size_t n;
    size_t key[SCM_MAX_POINT_PARAMS];
    double dxy[SCM_MAX_POINT_PARAMS][2];
} scm__sparse_point;

/* st := st (a constant transform, no derivatives yet), and st := st
 * followed by the constant t. */
void scm__sparse_set(scm__sparse_tf *st, const double *t);
void scm__sparse_then(scm__sparse_tf *st, const double *t);
/* st := st followed by t, with the derivatives of both (SCM_ERR_LIMIT past
 * SCM_MAX_POINT_PARAMS keys between them). */
scm_status scm__sparse_follow(scm__sparse_tf *st, const scm__sparse_tf *t, scm_error *err);
/* p := outer applied to p, with the derivatives of both. */
scm_status scm__sparse_apply(const scm__sparse_tf *outer, scm__sparse_point *p,
                             scm_error *err);
/* st := st followed by the world transform of g's frame `frame`, for the
 * given values, with derivatives. */
scm_status scm__sparse_frame_world(const scm_graphic *g, size_t frame, const gvalues *values,
                                   scm__sparse_tf *st, scm_error *err);
/* The image of g's tug point `point` when g's root frame has world
 * transform st (consumed), with derivatives. */
scm_status scm__sparse_tug_point(const scm_graphic *g, size_t point, const gvalues *values,
                                 scm__sparse_tf *st, scm__sparse_point *out, scm_error *err);

/* The graphic that item `item` of g instantiates, or NULL when g has no
 * such item or it is no instance (a path or a group): what nested tug
 * points and the scene file's reader look into. */
const scm_graphic *scm__graphic_item_child(const scm_graphic *g, size_t item);

/* The allocator the list was made with (for work done on its behalf). */
const scm_allocator *scm__display_list_allocator(const scm_display_list *dl);

/* Appends src to dst with every point transformed by t, its items marked
 * as model's (SCM_NO_MODEL: as they were); src NULL empties dst (scenes
 * compose their models' lists this way). */
scm_status scm__display_list_append(scm_display_list *dst, const scm_display_list *src,
                                    const double *t, size_t model, scm_error *err);

#endif
