/* scene.h: the driver interface through which clips and behaviours plug
 * into scenes (clip.c, behavior.c); the scene's layout is scene_layout.h,
 * the scene's own. */
#ifndef SCM_SCENE_INTERNAL_H
#define SCM_SCENE_INTERNAL_H

#include "internal.h"
#include "scm_behavior.h"
#include "scm_clip.h"
#include "scm_scene.h"

/* A driver: something that moves the scene in its step -- a clip being
 * played or the recorder (clip.c), a behaviour (behavior.c). The scene
 * knows drivers only through this interface and runs them by phase, each
 * phase in the order the drivers were added; they act on the scene only
 * through its public functions and the port below, never its layout. */
typedef enum scm__phase {
    SCM__PHASE_CLIPS,     /* step 1: clips set their factors */
    SCM__PHASE_BEHAVIORS, /* step 2: behaviours */
    SCM__PHASE_RECORD     /* after a step or a tug: the recorder takes a key */
} scm__phase;

typedef struct scm__driver_ops {
    scm__phase phase;
    /* Runs at scene time `now`, dt seconds after the previous run (0 for
     * the recorder after a tug outside a step). */
    scm_status (*run)(void *self, scm_scene *scene, double now, double dt, scm_error *err);
    void (*destroy)(void *self, const scm_allocator *alloc);
    /* A copy of self for scene `to`, a clone of the driver's scene
     * (scm_scene_clone: same factors, models and tug points), from to's
     * allocator; NULL: the driver is not copied (the recorder). */
    scm_status (*clone)(const void *self, scm_scene *to, void **out, scm_error *err);
} scm__driver_ops;

/* ---- the port drivers use ---------------------------------------------- */

/* Adds a driver; the scene owns self from then on (ops->destroy frees it
 * with the scene), also when adding fails. */
scm_status scm__scene_add_driver(scm_scene *scene, const scm__driver_ops *ops, void *self,
                                 scm_error *err);
/* How many drivers have these ops, and the index-th of them (NULL when out
 * of range): behaviours and players are numbered among their own kind. */
size_t scm__scene_driver_count(const scm_scene *scene, const scm__driver_ops *ops);
void *scm__scene_driver(const scm_scene *scene, const scm__driver_ops *ops, size_t index);
/* Sets scene factor f from dense weights, marks it driven (locked in this
 * step's tugs) and moves the models using it. */
scm_status scm__scene_drive_factor(scm_scene *scene, size_t f, const double *dense,
                                   scm_error *err);
/* The scene's allocator, for the drivers' own memory. */
const scm_allocator *scm__scene_allocator(const scm_scene *scene);
/* Factor f's state (one factor), for the recorder. */
const scm_state *scm__scene_factor_state(const scm_scene *scene, size_t f);
/* Marks the scene a file's (1), which scm_scene_destroy then leaves alone
 * (a host's misuse, documented in scm_file.h), or the host's again (0). */
void scm__scene_set_file_owned(scm_scene *scene, int owned);
/* Tugs point toward goal with the given extra locks (scene factors), and
 * every driven factor locked; no recording. reached (NULL: not wanted) is
 * where the point is after it, as scm_scene_tug_point_position says. */
scm_status scm__scene_tug(scm_scene *scene, size_t point, const double *goal,
                          const size_t *extra, size_t n_extra, const scm_tug_options *opts,
                          scm_tug_report *report, double *reached, scm_error *err);
#endif
