/* scene_layout.h: the scene's layout, for the scene's own files (scene.c,
 * scene_attach.c, scene_clone.c); drivers see only scene.h. */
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
    size_t *factor;                 /* scene factor of each model factor */
    double placement[3];            /* x, y, angle */
    double placed[6];               /* the placement as a transform: made when
                                       set, composed at every tug's evaluation */
    size_t parent;                  /* SCM_SCENE_NONE: rides on nothing */
    scm_attach_def attach;          /* how, when parent is a model */
} smodel;

/* What tugging a point moves: its model and every model it rides on, and
 * the state space of their factors (scene_attach.c). */
typedef struct schain {
    scm_allocator alloc; /* its scene's, or its family's (sfamily) */
    size_t n_models, model[SCM_MAX_ATTACH_DEPTH]; /* the point's model, then up */
    size_t n_followers;              /* model[0 .. n_followers-1] may move */
    size_t n_factors, factor[SCM_MAX_FACTORS]; /* scene factors of the space */
    /* model factor -> chain factor (bytes: SCM_MAX_FACTORS is 64) */
    unsigned char column[SCM_MAX_ATTACH_DEPTH][SCM_MAX_FACTORS];
    /* A chain of one model tugs that model's own state with its tugger
     * (these are NULL); a longer one, a state of its own space. */
    scm_space *space;
    scm_state *state;
    scm_tugger *tugger;
    scm_state *part[SCM_MAX_ATTACH_DEPTH];   /* per model: its part of a state */
    scm_state *before[SCM_MAX_ATTACH_DEPTH]; /* per model: its state before a tug */
    double *rows;      /* scratch: a model's Jacobian rows for its keys */
    size_t rows_cap;
    /* The parameters the point's image depends on, found when the chain is
     * built (they follow from the graphics' bindings alone): model k's in
     * key[key_start[k] .. key_start[k+1]-1], and the image's i-th
     * parameter is key[key_of[i]]; model k's parameters are numbered from
     * base[k] in the image. */
    size_t *key, *key_of;
    size_t key_start[SCM_MAX_ATTACH_DEPTH + 1], base[SCM_MAX_ATTACH_DEPTH];
} schain;

typedef struct spoint {
    char *name;
    size_t model, graphic_point, n_locked;
    size_t *locked;      /* n_locked scene factors (NULL: none) */
    int pending;
    double goal[2];
    schain *chain;       /* NULL until the point's first tug */
    scm_space *reuse;    /* a clone's: its source's chain space, to share
                            when the chain is built (NULL: made then) */
} spoint;

/* A scene-level draw order for a zone of some factors. */
typedef struct szorder {
    size_t n_factors, factor[SCM_MAX_FACTORS], simplex[SCM_MAX_FACTORS];
    size_t *models;
} szorder;

/* Tugging scratch a family of clones shares (scm_scene_def.share_scratch):
 * per tug point its chain, per model its tugger, each built at its first
 * use by any member; reference counted by the members. */
typedef struct sfamily {
    scm__refcount refs;
    scm_allocator alloc;
    size_t n_points, n_models;
    schain **chain;
    scm_tugger **tugger;
} sfamily;

typedef struct sdriver {
    const scm__driver_ops *ops;
    void *self;
} sdriver;

struct scm_scene {
    scm_allocator alloc;
    double time;
    sfactor *factors;
    size_t n_factors, factors_cap;
    /* One mark a factor, for telling scm__scene_sync what changed: kept
     * with the factors, so that a change, once made, never has to
     * allocate to be passed on (a failure then would leave models behind). */
    unsigned char *factor_marks;
    size_t marks_cap;
    smodel *models;
    size_t n_models, models_cap;
    spoint *points;
    size_t n_points, points_cap;
    sdriver *drivers;
    size_t n_drivers, drivers_cap;
    size_t *draw_order;  /* NULL: the order of addition */
    szorder *zorders;
    size_t n_zorders, zorders_cap;
    scm_display_list *scratch_list;
    sfamily *family; /* NULL: the scene's own chains and tuggers */
    int file_owned;  /* a file's scene (scm_file_scene): only scm_file_destroy
                        frees it, scm_scene_destroy leaves it */
};

#define SCM__NONE_MODEL ((size_t)-1)

/* scene.c, for scene_attach.c: SCM_ERR_OUT_OF_RANGE (naming fn) unless m
 * is a model of the scene; the affine transform of a placement; and
 * moving every model that uses a factor marked in changed (except the
 * n_skip models in skip) to the scene factors' states. */
/* scene.c: adds factor `name` over complex (scm_scene_add_factor's checks
 * done), with its one-factor space shared from another scene (space) or
 * made (NULL), at the first symbol of simplex 0; for public function fn. */
scm_status scm__scene_push_factor(scm_scene *scene, const char *name, scm_complex *complex,
                                  scm_space *space, const char *fn, scm_error *err);
scm_status scm__scene_check_model(const scm_scene *scene, size_t m, const char *fn,
                                 scm_error *err);
scm_status scm__scene_sync(scm_scene *scene, const unsigned char *changed,
                           const size_t *skip, size_t n_skip, scm_error *err);

/* scene_attach.c, for scene.c: whether the chain a point on model m tugs
 * fits a chain's limits (chains are built at a point's first tug) and
 * freeing one; model m's world transform, and the
 * configuration it renders with in m's scratch. */
scm_status scm__chain_check(const scm_scene *scene, size_t model, scm_error *err);
void scm__chain_free(schain *chain);
/* The chain point p tugs now: its own, its family's, or NULL (not built). */
schain *scm__point_chain(const scm_scene *scene, size_t p);
/* Puts scene (a clone, structure as src's) in src's family, or a new one
 * when src has none; and takes a scene out of its family (its chains and
 * tuggers are its own again, built at their next use). */
scm_status scm__family_join(scm_scene *scene, const scm_scene *src, scm_error *err);
void scm__family_leave(scm_scene *scene);
/* Model's world transform, and point p's position, from the models' whole
 * configurations; the same function of the state as the chain's image. */
scm_status scm__scene_world(const scm_scene *scene, size_t model, double *t, scm_error *err);
scm_status scm__scene_point_whole(const scm_scene *scene, size_t p, double xy[2],
                                  scm_error *err);
/* Point p's position from only the parameters it depends on, through its
 * chain (*done = 1); *done = 0 when the point has no chain yet (it was
 * never tugged), for scm__scene_point_whole. */
scm_status scm__scene_point_image(const scm_scene *scene, size_t p, double xy[2], int *done,
                                  scm_error *err);

#endif
