/* scm_scene.h: scenes (paper sections 2.5 and 2.6): named factors shared by
 * model instances, so models that share a factor move together (factor
 * synchronisation); tug points that move the shared factors; and one
 * deterministic step that runs clips, behaviours and the user's tugs.
 *
 * A scene owns, per factor, a complex and its current state, and per model
 * an instance (scm_hysteresis.h) bound to some of the scene's factors by
 * name; a model's factor and the scene factor it is bound to must have the
 * same structure (symbol names and simplices). Every change of a factor's
 * state is passed to every model that uses it through scm_instance_move,
 * so hysteretic parameters accumulate; evaluating a model costs only its
 * own factors.
 *
 * Each model may have a graphic (scm_graphic.h) reading its parameters and
 * a placement in the scene: a translation and a rotation applied to its
 * picture and its tug points, which hosts and behaviours set (a trapeze
 * that the user drags, a ball in flight).
 *
 * Models can ride on other models (paper section 3: "entire models ... can
 * depend on other coordinate transformations"): attached to a frame of
 * another model's graphic (a hand on a forearm, eyes on a head), a model's
 * picture and tug points are carried by that frame as the other model's
 * configuration moves it, without joining their state spaces. Dragging a
 * tug point then moves the factors of the point's model and of every model
 * it rides on, through the chained frames (the hybrid scheme of section 3).
 *
 * A scene is mutable and used by one thread at a time. It holds references
 * to the complexes, models and graphics given to it.
 */
#ifndef SCM_SCENE_H
#define SCM_SCENE_H

#include "scm_graphic.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scm_scene scm_scene;

typedef struct scm_scene_def {
    size_t struct_size;              /* sizeof(scm_scene_def) */
    const scm_allocator *allocator;  /* NULL: malloc and free */
} scm_scene_def;

SCM_API scm_scene_def scm_scene_default_def(void);
SCM_API scm_status scm_scene_create(const scm_scene_def *def, scm_scene **out,
                                    scm_error *err);
SCM_API void scm_scene_destroy(scm_scene *scene);

/* ---- factors ----------------------------------------------------------- */

/* Adds a factor named name (distinct) over complex, at the first symbol of
 * simplex 0. Factors cannot be added once a model is bound. */
SCM_API scm_status scm_scene_add_factor(scm_scene *scene, const char *name,
                                        scm_complex *complex, size_t *factor,
                                        scm_error *err);
SCM_API size_t scm_scene_factor_count(const scm_scene *scene);
SCM_API const char *scm_scene_factor_name(const scm_scene *scene, size_t factor);
SCM_API scm_complex *scm_scene_factor_complex(const scm_scene *scene, size_t factor);
SCM_API scm_status scm_scene_factor_index(const scm_scene *scene, const char *name,
                                          size_t *factor, scm_error *err);

/* Sets a factor's state (as scm_state_set_factor / _set_factor_weights do)
 * and moves every model that uses it. */
SCM_API scm_status scm_scene_set_factor(scm_scene *scene, size_t factor, size_t simplex,
                                        const double *weights, size_t n, scm_error *err);
SCM_API scm_status scm_scene_set_factor_weights(scm_scene *scene, size_t factor,
                                                const double *weights, size_t n,
                                                scm_error *err);
/* The factor's owning simplex and dense weights (n = its symbol count). */
SCM_API scm_status scm_scene_get_factor(const scm_scene *scene, size_t factor,
                                        size_t *simplex, double *weights, size_t n,
                                        scm_error *err);

/* State specs: "factor:symbol=weight,symbol=weight;factor2:symbol=1".
 * Weights are C-locale numbers ('.' as the decimal point) whatever locale
 * the host set, in both directions.
 * Setting one sets each named factor (symbols not named get 0; factors not
 * named stay) and moves the models; SCM_ERR_INVALID_ARGUMENT names the
 * offending part of the spec. Nothing changes unless all of it is valid. */
SCM_API scm_status scm_scene_set_spec(scm_scene *scene, const char *spec, scm_error *err);
/* Writes every factor's state as a spec (weights printed so that they read
 * back exactly; zero weights left out) into buf, cut to cap bytes with a
 * NUL; *length receives the full length. */
SCM_API scm_status scm_scene_get_spec(const scm_scene *scene, char *buf, size_t cap,
                                      size_t *length, scm_error *err);

/* ---- models ------------------------------------------------------------ */

/* Adds an instance of model (named name, distinct) whose factor i is the
 * scene factor factor_names[i] (n must be the model's factor count), with
 * an optional graphic (NULL, or reading the model's parameter count).
 * SCM_ERR_UNKNOWN_NAME, SCM_ERR_MISMATCH when a factor's structure differs
 * from the scene factor's. */
SCM_API scm_status scm_scene_add_model(scm_scene *scene, const char *name,
                                       scm_model *model, const char *const *factor_names,
                                       size_t n, scm_graphic *graphic, size_t *index,
                                       scm_error *err);
SCM_API size_t scm_scene_model_count(const scm_scene *scene);
SCM_API const char *scm_scene_model_name(const scm_scene *scene, size_t model);
SCM_API scm_status scm_scene_model_index(const scm_scene *scene, const char *name,
                                         size_t *model, scm_error *err);
/* Borrowed: the model's instance (its state mirrors the scene factors). */
SCM_API const scm_instance *scm_scene_model_instance(const scm_scene *scene, size_t model);
SCM_API scm_graphic *scm_scene_model_graphic(const scm_scene *scene, size_t model);
/* The model's configuration (n = its parameter count), as scm_instance_eval. */
SCM_API scm_status scm_scene_model_eval(const scm_scene *scene, size_t model, double *out,
                                        size_t n, scm_error *err);
/* Sets a hysteretic parameter's actual value in the model's instance
 * (scm_instance_set_actual): how a saved scene gets back the values its
 * history accumulated. */
SCM_API scm_status scm_scene_set_model_actual(scm_scene *scene, size_t model, size_t param,
                                              double value, scm_error *err);
/* Placement of the model's picture: rotate by angle radians, then translate
 * by (x, y), in the scene's coordinates or, for an attached model, in the
 * coordinates of what it rides on (the eye's place on the head). Starts at
 * (0, 0, 0). */
SCM_API scm_status scm_scene_set_placement(scm_scene *scene, size_t model, double x,
                                           double y, double angle, scm_error *err);
SCM_API scm_status scm_scene_get_placement(const scm_scene *scene, size_t model,
                                           double placement[3], scm_error *err);

/* ---- attachments ------------------------------------------------------- */

/* No model (an unattached model's parent), no tug point. */
#define SCM_SCENE_NONE ((size_t)-1)
/* Models ride on each other at most this deep (a chain of this many). */
#define SCM_MAX_ATTACH_DEPTH 16

typedef struct scm_attach_def {
    size_t struct_size;  /* sizeof(scm_attach_def) */
    size_t frame;        /* the parent graphic's frame to ride on; default
                            0, its root (the parent's own placement) */
    size_t tug_point;    /* SCM_SCENE_NONE (default), or a tug point of
                            the parent's graphic to ride on instead: the
                            child follows its position by translation only
                            and keeps the scene's axes */
    int parent_follows;  /* 1 (default): dragging the child's tug points may
                            move the parent's factors, and its parent's
                            while they follow too; 0: the parent and what
                            it rides on stay (drag an eye without turning
                            the head), except factors the child shares */
} scm_attach_def;

SCM_API scm_attach_def scm_attach_default_def(void);
/* Attaches model child to model parent (replacing any attachment child
 * had): child's world transform becomes parent's world transform, then
 * the frame (at parent's configuration) or the tug point's position, then
 * child's placement. A model can carry several children; chains are at
 * most SCM_MAX_ATTACH_DEPTH models long. SCM_ERR_INVALID_ARGUMENT names
 * the models of a cycle ("attaching 'torso' to 'hand' makes a cycle: hand
 * -> forearm -> torso"); SCM_ERR_OUT_OF_RANGE a frame or tug point the
 * parent's graphic lacks; SCM_ERR_LIMIT a chain too long or whose models
 * use more than SCM_MAX_FACTORS factors between them. On any error nothing
 * changes. A tug point may depend on at most SCM_MAX_POINT_PARAMS
 * parameters counting those of every model it rides on (a tug past that
 * is SCM_ERR_LIMIT; its position and the picture have no such limit). */
SCM_API scm_status scm_scene_attach(scm_scene *scene, size_t child, size_t parent,
                                    const scm_attach_def *def, scm_error *err);
/* Detaches child: its placement is in scene coordinates again. */
SCM_API scm_status scm_scene_detach(scm_scene *scene, size_t child, scm_error *err);
/* The model's parent (SCM_SCENE_NONE when it rides on nothing) and, when
 * def is not NULL (struct_size set), the attachment. */
SCM_API scm_status scm_scene_model_parent(const scm_scene *scene, size_t model,
                                          size_t *parent, scm_attach_def *def,
                                          scm_error *err);
/* The model's world transform (affine a, b, c, d, e, f as the graphic's
 * frames): what takes its picture's coordinates to the scene's, its
 * placement and every attachment above it included. */
SCM_API scm_status scm_scene_model_transform(const scm_scene *scene, size_t model,
                                             double transform[6], scm_error *err);

/* ---- draw order -------------------------------------------------------- */

/* Models with graphics are drawn in the order they were added, or in the
 * order set here (each model index once, first drawn first); n = 0
 * restores the order of addition. */
SCM_API scm_status scm_scene_set_draw_order(scm_scene *scene, const size_t *models,
                                            size_t n, scm_error *err);
/* A scene-level discrete value (section 2.4, as a model's per-zone draw
 * order is for its items): while each of the n_factors scene factors is in
 * the given simplex (its state's owning simplex), the models are drawn in
 * `models` (every model once). Entries are tried in the order added; the
 * first that matches wins, and with none the order above applies (an arm
 * in front of the body or behind it as a rotation factor turns). */
SCM_API scm_status scm_scene_add_zone_draw_order(scm_scene *scene, const size_t *factors,
                                                 const size_t *simplices, size_t n_factors,
                                                 const size_t *models, size_t n,
                                                 scm_error *err);
/* The order scm_scene_render uses now (n = the model count). */
SCM_API scm_status scm_scene_draw_order(const scm_scene *scene, size_t *models, size_t n,
                                        scm_error *err);

/* ---- tug points -------------------------------------------------------- */

/* A scene tug point: tug point `graphic_point` of the model's graphic, in
 * scene coordinates (through the model's world transform). The n_locked
 * scene factors named in locked stay put whenever it is tugged. */
SCM_API scm_status scm_scene_add_tug_point(scm_scene *scene, const char *name,
                                           size_t model, size_t graphic_point,
                                           const char *const *locked, size_t n_locked,
                                           size_t *point, scm_error *err);
SCM_API size_t scm_scene_tug_point_count(const scm_scene *scene);
SCM_API const char *scm_scene_tug_point_name(const scm_scene *scene, size_t point);
SCM_API scm_status scm_scene_tug_point_index(const scm_scene *scene, const char *name,
                                             size_t *point, scm_error *err);
SCM_API scm_status scm_scene_tug_point_model(const scm_scene *scene, size_t point,
                                             size_t *model, scm_error *err);
SCM_API scm_status scm_scene_tug_point_position(const scm_scene *scene, size_t point,
                                                double xy[2], scm_error *err);

/* The point's Jacobian with respect to the scene's factor weights at the
 * current state: 2 rows (x, y) of one column per symbol of every factor,
 * factors in scene order (jac_len = 2 x the symbols of all factors). The
 * columns of a factor's owning simplex hold d(x, y)/d(weight) of the map's
 * multilinear form in the current zone, through every attachment above
 * the point's model; the other columns are 0. A move of weight t from
 * symbol a to symbol b of a simplex changes the point by t (J_b - J_a) at
 * first order: what tugging inverts. */
SCM_API scm_status scm_scene_tug_point_jacobian(const scm_scene *scene, size_t point,
                                                double *jac, size_t jac_len,
                                                scm_error *err);

/* Tugs a point toward goal (scene coordinates) now. The factors of the
 * point's model move, and those of the models it rides on while each
 * attachment lets its parent follow -- except the point's locked factors,
 * the n_extra scene factors in extra_locked and factors driven by
 * behaviours or clips in the current step -- and every model sharing a
 * moved factor follows. opts' own locked_factors are ignored. */
SCM_API scm_status scm_scene_tug(scm_scene *scene, size_t point, const double goal[2],
                                 const size_t *extra_locked, size_t n_extra,
                                 const scm_tug_options *opts, scm_tug_report *report,
                                 scm_error *err);
/* Queues a tug for the next scm_scene_step (one per point; a newer request
 * replaces an older one): how a host feeds a dragged mouse to a scene whose
 * behaviours run every frame (hybrid driving and tugging). */
SCM_API scm_status scm_scene_request_tug(scm_scene *scene, size_t point,
                                         const double goal[2], scm_error *err);

/* ---- time -------------------------------------------------------------- */

/* Seconds since the scene was created (advanced by scm_scene_step). */
SCM_API double scm_scene_time(const scm_scene *scene);

/* Advances the scene by dt seconds (0 < dt <= 1), in this order, always:
 *   1. clips being played set their factors at the new time;
 *   2. behaviours run in the order they were added (oscillators set their
 *      factors, mass-springs integrate and tug, squash-and-stretch reads
 *      the flight and sets its factor);
 *   3. requested tugs run in the order of their points, with every factor
 *      driven in 1 and 2 locked;
 *   4. a recording clip (scm_clip.h) takes a key of every factor.
 * Integration uses fixed substeps (scm_behavior.h), so the same sequence of
 * inputs gives bit-identical results. */
SCM_API scm_status scm_scene_step(scm_scene *scene, double dt, scm_error *err);

/* Renders every model with a graphic, in the draw order above, each
 * through its world transform, into one display list (scm_instance_render
 * for each: per-zone draw orders apply within a model); each item's
 * `model` says whose it is. */
SCM_API scm_status scm_scene_render(scm_scene *scene, scm_display_list *list,
                                    scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
