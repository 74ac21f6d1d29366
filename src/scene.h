/* scene.h: the scene's layout, shared by scene.c, clip.c and behavior.c. */
#ifndef SCM_SCENE_INTERNAL_H
#define SCM_SCENE_INTERNAL_H

#include "internal.h"
#include "scm_behavior.h"
#include "scm_clip.h"
#include "scm_scene.h"

typedef struct sfactor {
    char *name;
    scm_complex *complex;
    scm_space *space; /* the factor alone, for its state */
    scm_state *state;
    int driven;       /* set by a clip or behaviour in the current step */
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

enum { BEHAVIOR_OSCILLATOR, BEHAVIOR_MASS_SPRING, BEHAVIOR_SQUASH };

typedef struct sbehavior {
    int kind;
    size_t factor, point, model;
    /* oscillator */
    scm_oscillator_def osc;
    size_t *path, n_path;
    int closed;
    /* mass-spring */
    scm_mass_spring_def ms;
    double anchor[2], anchor_prev[2], pos[2], vel[2];
    /* squash and stretch */
    scm_squash_def sq;
    size_t sym_squash, sym_neutral, sym_stretch;
    double prev[2], sq_vel[2], impact_left;
} sbehavior;

typedef struct splayer {
    scm_clip *clip;
    size_t *factor; /* per track */
    size_t **map;   /* per track: clip symbol -> scene symbol */
    double *dense;  /* scratch: one weight per symbol of the largest track */
    double start;
    int loop, active;
} splayer;

struct scm_scene {
    scm_allocator alloc;
    double time;
    sfactor *factors;
    size_t n_factors, factors_cap;
    smodel *models;
    size_t n_models, models_cap;
    spoint *points;
    size_t n_points, points_cap;
    sbehavior *behaviors;
    size_t n_behaviors, behaviors_cap;
    splayer *players;
    size_t n_players, players_cap;
    scm_clip *recording;
    double recording_start;
    scm_display_list *scratch_list;
    double *dense; /* scratch: one weight per symbol of the largest factor */
    size_t dense_cap;
};

#define SCM__NONE_MODEL ((size_t)-1)

/* Sets scene factor f from dense weights and moves the models using it. */
scm_status scm__scene_set_dense(scm_scene *scene, size_t f, const double *dense,
                                scm_error *err);
/* Tugs point toward goal with the given extra locks (scene factors), and
 * every driven factor locked; no recording. */
scm_status scm__scene_tug(scm_scene *scene, size_t point, const double *goal,
                          const size_t *extra, size_t n_extra, const scm_tug_options *opts,
                          scm_tug_report *report, scm_error *err);
/* Clips (clip.c) and behaviours (behavior.c) in a step. */
scm_status scm__scene_play_clips(scm_scene *scene, double t, scm_error *err);
scm_status scm__scene_record_key(scm_scene *scene, scm_error *err);
void scm__scene_free_players(scm_scene *scene);
scm_status scm__scene_run_behaviors(scm_scene *scene, double dt, scm_error *err);
void scm__scene_free_behaviors(scm_scene *scene);

#endif
