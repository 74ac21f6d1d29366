/* scene_layout.h: the scene's layout, for the scene's own files (scene.c);
 * drivers see only scene.h. */
#ifndef SCM_SCENE_LAYOUT_H
#define SCM_SCENE_LAYOUT_H

#include "scene.h"

typedef struct sfactor {
    char *name;
    scm_complex *complex;
    scm_space *space; /* the factor alone, for its state */
    scm_state *state;
    int driven;       /* set by a driver in the current step */
} sfactor;

typedef struct smodel {
    char *name;
    scm_model *model;
    scm_graphic *graphic;
    scm_instance *inst;
    scm_tugger *tugger;
    scm_state *next;  /* scratch: the state the instance moves to */
    double *config;   /* scratch: the configuration */
    size_t n_factors;
    size_t factor[SCM_MAX_FACTORS]; /* scene factor of each model factor */
    double placement[3];            /* x, y, angle */
} smodel;

typedef struct spoint {
    char *name;
    size_t model, graphic_point, n_locked;
    size_t locked[SCM_MAX_FACTORS];
    int pending;
    double goal[2];
} spoint;

typedef struct sdriver {
    const scm__driver_ops *ops;
    void *self;
} sdriver;

struct scm_scene {
    scm_allocator alloc;
    double time;
    sfactor *factors;
    size_t n_factors, factors_cap;
    smodel *models;
    size_t n_models, models_cap;
    spoint *points;
    size_t n_points, points_cap;
    sdriver *drivers;
    size_t n_drivers, drivers_cap;
    scm_display_list *scratch_list;
};

#define SCM__NONE_MODEL ((size_t)-1)

#endif
