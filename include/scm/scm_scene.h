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
 * by (x, y). Starts at (0, 0, 0). */
SCM_API scm_status scm_scene_set_placement(scm_scene *scene, size_t model, double x,
                                           double y, double angle, scm_error *err);
SCM_API scm_status scm_scene_get_placement(const scm_scene *scene, size_t model,
                                           double placement[3], scm_error *err);

/* ---- tug points -------------------------------------------------------- */

/* A scene tug point: tug point `graphic_point` of the model's graphic, in
 * scene coordinates (after the placement). The n_locked scene factors named
 * in locked stay put whenever it is tugged. */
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

/* Tugs a point toward goal (scene coordinates) now: the model's factors
 * move (except the point's locked factors, the n_extra scene factors in
 * extra_locked, and factors driven by behaviours or clips), and every model
 * sharing them follows. opts' own locked_factors are ignored. */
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

/* Renders every model with a graphic, in the order models were added, each
 * with its placement, into one display list (scm_instance_render for each:
 * per-zone draw orders apply within a model). */
SCM_API scm_status scm_scene_render(scm_scene *scene, scm_display_list *list,
                                    scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
