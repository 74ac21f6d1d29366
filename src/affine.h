/* affine.h: the rendering map's primitives (affine.c): affine transforms,
 * frames' transforms and bindings resolved through nested instances. At the
 * base: it needs only the public scm_graphic.h, and graphic.h builds on it. */
#ifndef SCM_AFFINE_INTERNAL_H
#define SCM_AFFINE_INTERNAL_H

#include <stdint.h>

#include "internal.h"
#include "scm_graphic.h"

typedef struct gframe {
    char *name; /* NULL: unnamed */
    size_t parent, depth;
    scm_transform_kind kind;
    size_t n_params;
    scm_binding params[6];
} gframe;

/* Where a graphic's bindings get their numbers: the nesting of instances
 * (a child's parameter is its instance's binding in the parent) down to the
 * top-level configuration, given densely or as (param, value) pairs. */
typedef struct gvalues {
    const double *dense;
    const size_t *keys;
    const double *vals;
    size_t n_keys;
    size_t key_base; /* derivatives are keyed key_base + parameter (a scene
                        keys several models' parameters in one transform) */
    int values_only; /* 1: no derivatives (a position or a picture, which
                        has no SCM_MAX_POINT_PARAMS limit) */
} gvalues;

typedef struct gnest {
    const scm_graphic *graphic;
    const scm_binding *bind; /* the instance's bindings (NULL at the top) */
    const struct gnest *outer;
    const gvalues *values;
} gnest;

/* A binding resolved through the nesting: a constant (*param = -1) or a
 * top-level parameter. */
double scm__resolve(const gnest *ctx, scm_binding b, int64_t *param);

/* Affine transforms: x' = t[0] x + t[2] y + t[4], y' = t[1] x + t[3] y + t[5]. */
void scm__affine_compose(const double *a, const double *b, double *out);
void scm__affine_apply(const double *t, double x, double y, double *out);
/* A frame's transform relative to its parent for parameter values v, and
 * (when dv is not NULL) its derivatives dv[k][0..5] with respect to v[k]. */
void scm__local_transform(scm_transform_kind kind, const double *v, double *t,
                          double (*dv)[6]);
/* The world transform of child frame f given its parent's. */
void scm__frame_world(const gframe *f, const double *v, const double *parent, double *out);

#endif
