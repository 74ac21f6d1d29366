/* scm_graphic.h: the rendering map (paper sections 2.1 and 3): a 2D vector
 * graphic whose every number is a constant or a configuration parameter.
 *
 * A graphic reads a configuration of P parameters (a model's, usually) and
 * produces a display list: absolute geometry and paints in draw order.
 *
 *  - Frames form a tree of coordinate systems. Frame 0 is the root, the
 *    absolute coordinates of the picture (y grows downward, as in cairo and
 *    SVG). Each other frame has a parent and a transform of one kind:
 *      SCM_TRANSFORM_TRANSLATE  (tx, ty)
 *      SCM_TRANSFORM_ROTATE     (angle, px, py): rotation by angle radians
 *                               about the pivot (px, py) of the parent frame
 *                               (a joint)
 *      SCM_TRANSFORM_SCALE      (sx, sy, px, py): scaling about a pivot
 *      SCM_TRANSFORM_AFFINE     (a, b, c, d, e, f): x' = a x + c y + e,
 *                               y' = b x + d y + f (cairo's order)
 *      SCM_TRANSFORM_RUBBER     (ox, oy, angle, stretch): the paper's rubber
 *                               sheet (footnote 7): its origin (ox, oy) is
 *                               in the parent frame, but it stretches by
 *                               `stretch` along an axis at `angle` in
 *                               absolute coordinates, whatever the parent's
 *                               rotation or scale; chained sheets follow the
 *                               same rule.
 *  - Paths are move, line, cubic Bezier and close segments. Each point has
 *    its own frame (an arm's outline has points in the forearm, upper-arm
 *    and absolute frames). Paints are RGBA in [0, 1] (fill, stroke), a
 *    stroke width, join, cap and opacity.
 *  - Groups gather paths under one opacity. Nested graphics: an instance of
 *    another graphic placed in a frame, each of its parameters bound to a
 *    binding of this graphic.
 *  - Top-level items (paths outside groups, groups, nested instances) are
 *    drawn in document order, or in the order a caller gives (the per-zone
 *    discrete value of a model, section 2.4).
 *  - Tug points: a path point or a frame's origin, with its image position
 *    and the analytic Jacobian with respect to the configuration, so a user
 *    can drag the picture (scm_instance_tug_points).
 *
 * A graphic is built once and then only read: it is reference counted and
 * may be rendered from several threads at once into separate display
 * lists. Building functions must not run while it is being read.
 */
#ifndef SCM_GRAPHIC_H
#define SCM_GRAPHIC_H

#include "scm_hysteresis.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A number of the graphic: a constant, or configuration parameter `param`. */
typedef struct scm_binding {
    int64_t param; /* < 0: the constant `value`; else parameter index */
    double value;
} scm_binding;

static inline scm_binding scm_const(double value)
{
    scm_binding b;
    b.param = -1;
    b.value = value;
    return b;
}

static inline scm_binding scm_param(size_t param)
{
    scm_binding b;
    b.param = (int64_t)param;
    b.value = 0.0;
    return b;
}

typedef enum scm_transform_kind {
    SCM_TRANSFORM_TRANSLATE = 0,
    SCM_TRANSFORM_ROTATE = 1,
    SCM_TRANSFORM_SCALE = 2,
    SCM_TRANSFORM_AFFINE = 3,
    SCM_TRANSFORM_RUBBER = 4
} scm_transform_kind;

/* Path segment operations and how many points each takes. */
typedef enum scm_path_op {
    SCM_PATH_MOVE = 0,  /* 1 point */
    SCM_PATH_LINE = 1,  /* 1 point */
    SCM_PATH_CURVE = 2, /* 3 points: two control points, the end point */
    SCM_PATH_CLOSE = 3  /* 0 points */
} scm_path_op;

typedef enum scm_line_join {
    SCM_JOIN_MITER = 0,
    SCM_JOIN_ROUND = 1,
    SCM_JOIN_BEVEL = 2
} scm_line_join;

typedef enum scm_line_cap {
    SCM_CAP_BUTT = 0,
    SCM_CAP_ROUND = 1,
    SCM_CAP_SQUARE = 2
} scm_line_cap;

/* Which points a fill covers: the nonzero winding rule (SVG's and cairo's
 * default) or even-odd (a shape drawn inside another is a hole). */
typedef enum scm_fill_rule {
    SCM_FILL_NONZERO = 0,
    SCM_FILL_EVEN_ODD = 1
} scm_fill_rule;

/* Gradients: a paint that varies across a path, from stops (offset in
 * [0, 1] along the gradient, then RGBA), every number of them bindable so
 * a gradient interpolates between poses like the rest of the picture. */
typedef enum scm_gradient_kind {
    SCM_GRADIENT_LINEAR = 0, /* points x1, y1, x2, y2: offset 0 at the first */
    SCM_GRADIENT_RADIAL = 1  /* points cx, cy, r, fx, fy, fr: from the focal
                                circle (fx, fy, fr) to the circle (cx, cy, r) */
} scm_gradient_kind;

/* What a gradient does past its ends (SVG's spreadMethod). */
typedef enum scm_gradient_extend {
    SCM_EXTEND_PAD = 0,     /* the end colours go on (default) */
    SCM_EXTEND_REPEAT = 1,
    SCM_EXTEND_REFLECT = 2
} scm_gradient_extend;

#define SCM_MAX_GRADIENT_STOPS 16
#define SCM_MAX_DASHES 16

typedef struct scm_gradient_def {
    size_t struct_size;          /* sizeof(scm_gradient_def) */
    scm_gradient_kind kind;
    scm_binding points[6];       /* 4 (linear) or 6 (radial), in `frame` */
    size_t frame;                /* default 0 */
    scm_gradient_extend extend;
    size_t n_stops;              /* 1 to SCM_MAX_GRADIENT_STOPS, offsets not
                                    decreasing (clamped to [0, 1] when drawn) */
    scm_binding stops[SCM_MAX_GRADIENT_STOPS][5]; /* offset, r, g, b, a */
} scm_gradient_def;

SCM_API scm_gradient_def scm_gradient_def_init(void);

/* The top-level group, for paths outside any group. */
#define SCM_NO_GROUP ((size_t)-1)

typedef struct scm_graphic scm_graphic;

typedef struct scm_graphic_def {
    size_t struct_size;              /* sizeof(scm_graphic_def) */
    const scm_allocator *allocator;  /* NULL: malloc and free */
} scm_graphic_def;

SCM_API scm_graphic_def scm_graphic_default_def(void);

/* Creates an empty graphic over configurations of n_params parameters (0
 * is allowed: a fixed picture), with its root frame 0. */
SCM_API scm_status scm_graphic_create(const scm_graphic_def *def, size_t n_params,
                                      scm_graphic **out, scm_error *err);
SCM_API scm_graphic *scm_graphic_reference(scm_graphic *graphic);
SCM_API void scm_graphic_destroy(scm_graphic *graphic);

SCM_API size_t scm_graphic_param_count(const scm_graphic *graphic);
SCM_API size_t scm_graphic_frame_count(const scm_graphic *graphic);
/* Top-level items: what a draw order permutes. */
SCM_API size_t scm_graphic_item_count(const scm_graphic *graphic);

/* Adds a frame under parent with n bindings for its kind (2, 3, 4, 6, 4 as
 * listed above). Bindings name parameters below the graphic's count.
 * *frame receives its index. Frames nest at most SCM_MAX_FRAME_DEPTH deep. */
#define SCM_MAX_FRAME_DEPTH 64
SCM_API scm_status scm_graphic_add_frame(scm_graphic *graphic, size_t parent,
                                         scm_transform_kind kind,
                                         const scm_binding *params, size_t n,
                                         size_t *frame, scm_error *err);

/* A path's description, from scm_path_def_init. */
typedef struct scm_path_def {
    size_t struct_size;
    size_t n_ops;
    const scm_path_op *ops;
    size_t n_points;             /* must match the ops */
    const scm_binding *points;   /* n_points (x, y) pairs: 2 * n_points bindings */
    const size_t *frames;        /* n_points frames, or NULL: all in `frame` */
    size_t frame;                /* default 0 */
    int fill;                    /* 1: fill with fill_rgba */
    scm_binding fill_rgba[4];
    int stroke;                  /* 1: stroke with stroke_rgba, stroke_width */
    scm_binding stroke_rgba[4];
    scm_binding stroke_width;
    scm_line_join join;
    scm_line_cap cap;
    scm_binding opacity;         /* default 1 */
    size_t group;                /* default SCM_NO_GROUP */
    /* Added after 0.1 (appended; older callers keep the defaults). */
    scm_fill_rule fill_rule;     /* default SCM_FILL_NONZERO */
    scm_binding miter_limit;     /* default SCM_MITER_LIMIT; at least 1 */
    size_t n_dashes;             /* 0 (default): a solid stroke; else dash and
                                    gap lengths in turn, SCM_MAX_DASHES at most */
    const scm_binding *dashes;   /* n_dashes lengths >= 0, not all 0 */
    scm_binding dash_offset;     /* how far into the pattern the stroke starts */
    const scm_gradient_def *fill_gradient;   /* NULL (default): fill_rgba */
    const scm_gradient_def *stroke_gradient; /* NULL (default): stroke_rgba */
} scm_path_def;

SCM_API scm_path_def scm_path_def_init(void);

/* Adds a path; *item receives its top-level item index, or SCM_NO_GROUP
 * when it went into a group. A path must start with a move. */
SCM_API scm_status scm_graphic_add_path(scm_graphic *graphic, const scm_path_def *def,
                                        size_t *item, scm_error *err);
/* Adds a group (a top-level item) drawn with the given opacity. */
SCM_API scm_status scm_graphic_add_group(scm_graphic *graphic, scm_binding opacity,
                                         size_t *group, size_t *item, scm_error *err);
/* Places an instance of child (a reference is taken) in frame, binding each
 * of the child's n parameters (n must be its parameter count). *item
 * receives its top-level item index. A graphic cannot contain itself. */
SCM_API scm_status scm_graphic_add_instance(scm_graphic *graphic, size_t frame,
                                            scm_graphic *child, const scm_binding *bind,
                                            size_t n, size_t *item, scm_error *err);

/* ---- tug points -------------------------------------------------------- */

/* A named path point: point `index` of the path that is document primitive
 * `path` (the order paths were added, from 0). *point receives its index. */
SCM_API scm_status scm_graphic_add_tug_point(scm_graphic *graphic, const char *name,
                                             size_t path, size_t index, size_t *point,
                                             scm_error *err);
/* Frame names, for hosts and files that refer to a frame by name (a model
 * attached to another's "head" frame, scm_scene.h). Frame 0 is "root";
 * an added frame has no name until given one (distinct within the
 * graphic). */
SCM_API scm_status scm_graphic_name_frame(scm_graphic *graphic, size_t frame,
                                          const char *name, scm_error *err);
/* NULL for an unnamed frame or one out of range. */
SCM_API const char *scm_graphic_frame_name(const scm_graphic *graphic, size_t frame);
SCM_API scm_status scm_graphic_frame_index(const scm_graphic *graphic, const char *name,
                                           size_t *frame, scm_error *err);

/* A named frame origin. */
SCM_API scm_status scm_graphic_add_tug_frame(scm_graphic *graphic, const char *name,
                                             size_t frame, size_t *point, scm_error *err);
/* A tug point of a nested instance (the top-level item `item`), by the
 * child's own tug point index. */
SCM_API scm_status scm_graphic_add_tug_nested(scm_graphic *graphic, const char *name,
                                              size_t item, size_t child_point,
                                              size_t *point, scm_error *err);
SCM_API size_t scm_graphic_tug_point_count(const scm_graphic *graphic);
SCM_API const char *scm_graphic_tug_point_name(const scm_graphic *graphic, size_t point);
SCM_API scm_status scm_graphic_tug_point_index(const scm_graphic *graphic,
                                               const char *name, size_t *point,
                                               scm_error *err);

/* A tug point may depend on at most this many parameters. */
#define SCM_MAX_POINT_PARAMS 64

/* The image position of a tug point for configuration config (n must be the
 * graphic's parameter count) and, when jac is not NULL, its Jacobian: 2 x n
 * row-major, d(x, y)/d(config) (jac_len must be 2n). */
SCM_API scm_status scm_graphic_tug_point_position(const scm_graphic *graphic,
                                                  size_t point, const double *config,
                                                  size_t n, double xy[2], double *jac,
                                                  size_t jac_len, scm_error *err);

/* Tugs n_points of graphic's tug points toward goals (x, y per point) by
 * moving the instance's state; the graphic reads the instance's
 * configuration (so it must have the model's parameter count), hysteretic
 * parameters included. row_weights: 2 per point, or NULL. See
 * scm_instance_tug for the rest. */
SCM_API scm_status scm_instance_tug_points(scm_instance *instance, scm_tugger *tugger,
                                           const scm_graphic *graphic,
                                           const size_t *points, size_t n_points,
                                           const double *goals, const double *row_weights,
                                           const scm_tug_options *opts,
                                           scm_tug_report *report, scm_error *err);

/* ---- display lists ----------------------------------------------------- */

typedef struct scm_display_list scm_display_list;

SCM_API scm_status scm_display_list_create(const scm_allocator *allocator,
                                           scm_display_list **out, scm_error *err);
SCM_API void scm_display_list_destroy(scm_display_list *list);
/* Appends a copy of src's items to dst, their points through transform (an
 * affine a, b, c, d, e, f as the graphic's frames use; NULL: identity):
 * how a host composites several pictures (a scene and its own overlay)
 * into one list. dst and src must differ. SCM_ERR_NO_MEMORY leaves dst as
 * it was; SCM_ERR_NOT_FINITE names a non-finite transform entry. */
SCM_API scm_status scm_display_list_append(scm_display_list *dst, const scm_display_list *src,
                                           const double *transform, scm_error *err);

/* Renders graphic for configuration config (n = its parameter count) into
 * list, replacing what it held. order: NULL for document order, else a
 * permutation of the top-level items (n_order = scm_graphic_item_count;
 * values as scm_model_discrete returns them), first drawn first.
 * SCM_ERR_INVALID_ARGUMENT names a bad permutation; SCM_ERR_NOT_FINITE a
 * configuration value that is not finite; after such a refusal the list is
 * as it was. Running out of memory part way leaves it empty, never half
 * filled. The list keeps its memory from one render to the next, so steady
 * rendering allocates nothing. */
SCM_API scm_status scm_graphic_render(const scm_graphic *graphic, const double *config,
                                      size_t n, const int32_t *order, size_t n_order,
                                      scm_display_list *list, scm_error *err);

/* Renders graphic for an instance: its configuration (actual values for
 * hysteretic parameters) and, when the model has a per-zone discrete value
 * with one entry per top-level item, that value as the draw order (else
 * document order). The graphic must read the model's parameter count. */
SCM_API scm_status scm_instance_render(const scm_instance *instance,
                                       const scm_graphic *graphic, scm_display_list *list,
                                       scm_error *err);

typedef enum scm_item_kind {
    SCM_ITEM_PATH = 0,
    SCM_ITEM_GROUP_BEGIN = 1, /* items up to the matching end form a group */
    SCM_ITEM_GROUP_END = 2
} scm_item_kind;

/* The model of an item that no scene rendered (scm_graphic_render). */
#define SCM_NO_MODEL ((size_t)-1)
/* The default miter limit: cairo's (SVG's is 4; importers set it). */
#define SCM_MITER_LIMIT 10.0

/* A gradient as drawn: its points in absolute coordinates (a radial
 * gradient's radii scaled by the square root of its frame's determinant:
 * exact for rotations and uniform scales) and its stops' numbers. */
typedef struct scm_display_gradient {
    scm_gradient_kind kind;
    scm_gradient_extend extend;
    double points[6];
    size_t n_stops;
    double stops[SCM_MAX_GRADIENT_STOPS][5]; /* offset, r, g, b, a; clamped */
} scm_display_gradient;

/* One display item, read with scm_display_list_item (struct_size set by
 * scm_display_item_init; fields are only appended). Pointers stay valid
 * until the list is next rendered into or destroyed.
 *
 * How a host paints the list, as scm_cairo_draw does:
 *  - Items in list order, each over what is drawn before (source over).
 *  - A path is traced from its ops and absolute points; then filled (when
 *    `fill`) by its fill_rule (nonzero or even-odd), then stroked (when
 *    `stroke` and stroke_width > 0) centred on the outline, with `join` (a
 *    miter join whose length exceeds miter_limit times the width is
 *    bevelled, as in cairo and SVG), `cap` on the open ends, and the dash
 *    pattern when n_dashes > 0 (lengths in absolute units, starting
 *    dash_offset into the pattern). Colours are straight (not
 *    premultiplied) RGBA; a fill_gradient or stroke_gradient, when not
 *    NULL, paints instead of fill_rgba or stroke_rgba, its stop colours
 *    interpolated in straight RGBA.
 *  - stroke_width and dash lengths are in absolute units: frames,
 *    placements and scene transforms move and turn the points (and a
 *    gradient's points) but do not scale widths or dashes.
 *  - A path's opacity multiplies its fill's and stroke's alpha when only
 *    one of them is drawn; with both and opacity below 1, the path is
 *    drawn opaque offscreen and composited with that opacity, so the
 *    stroke's inner half does not darken the fill.
 *  - GROUP_BEGIN .. GROUP_END: the items between are drawn offscreen onto
 *    a transparent layer, which is composited with the group's opacity
 *    (groups nest; the items' own opacities apply inside the layer).
 *
 * Where an item came from: `model` (the scene's model index, SCM_NO_MODEL
 * outside a scene), `nesting` (the top-level item indices of the nested
 * instances it lies in, from the model's graphic inward: n_nesting = 0 for
 * the model's own paths) and `path` (the document index of the path in
 * the innermost graphic): enough to hit-test or style per model and per
 * part. */
typedef struct scm_display_item {
    size_t struct_size;
    scm_item_kind kind;
    size_t path;                 /* document index of the path, in its graphic */
    size_t n_ops;
    const scm_path_op *ops;
    size_t n_points;
    const double *points;        /* absolute (x, y) pairs */
    int fill;
    double fill_rgba[4];
    int stroke;
    double stroke_rgba[4];
    double stroke_width;
    scm_line_join join;
    scm_line_cap cap;
    double opacity;              /* of the path, or of the group it begins */
    /* Added after 0.1 (appended; older callers keep the defaults). */
    size_t model;                /* scene model index, or SCM_NO_MODEL */
    size_t n_nesting;
    const size_t *nesting;       /* n_nesting top-level item indices */
    scm_fill_rule fill_rule;
    double miter_limit;
    size_t n_dashes;
    const double *dashes;        /* n_dashes lengths, or NULL */
    double dash_offset;
    const scm_display_gradient *fill_gradient;   /* NULL: fill_rgba */
    const scm_display_gradient *stroke_gradient; /* NULL: stroke_rgba */
} scm_display_item;

SCM_API scm_display_item scm_display_item_init(void);
SCM_API size_t scm_display_list_count(const scm_display_list *list);
SCM_API scm_status scm_display_list_item(const scm_display_list *list, size_t index,
                                         scm_display_item *item, scm_error *err);
/* The box of every point (control points included) grown by half the
 * stroke width of stroked paths: x0, y0, x1, y1. An empty list gives
 * SCM_ERR_SIZE. */
SCM_API scm_status scm_display_list_bounds(const scm_display_list *list, double box[4],
                                           scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
