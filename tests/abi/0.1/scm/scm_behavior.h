/* scm_behavior.h: behaviours (paper sections 2.5 and 2.6). They act on
 * state and on tug points, never on geometry, so the same behaviour drives
 * any model whose state space (or tug point) fits.
 *
 *  - Oscillator: drives a factor round a ring, or back and forth along a
 *    chain (waves, a clock), one cycle per `period` seconds.
 *  - Mass-spring: a mass in a viscous medium on a damped spring to an
 *    anchor (a point the host moves, or a scene tug point of another model
 *    that the anchor follows: the trapeze bar the user drags); a model's
 *    (x, y) tug point follows the mass, and the mass stays where the model
 *    can follow (so the trapeze guy's feet swing under the trapeze whatever
 *    his state space). Integrated by symplectic Euler in fixed substeps:
 *    stable at the defaults.
 *  - Squash and stretch: watches a model's flight (its position in the
 *    scene, its placement moved by the host or by what it rides on, or,
 *    with `ballistic`, its placement moved by gravity and bounces on the
 *    ground line, fixed or a scene tug point's height), drives a factor with symbols squash - neutral - stretch
 *    (stretch with speed, squash at an impact, neutral at rest) and turns
 *    the model's placement to the direction of flight.
 *
 * Behaviours run in scm_scene_step, in the order they were added; the
 * factors they drive are locked during the step's tugs.
 */
#ifndef SCM_BEHAVIOR_H
#define SCM_BEHAVIOR_H

#include "scm_scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scm_oscillator_def {
    size_t struct_size;
    double period;            /* seconds per cycle; default 2 */
    double phase;             /* where it starts, in cycles; default 0 */
    const char *const *path;  /* symbols in order, or NULL: the factor's own
                                 ring (a cycle of edges) or chain (a path) */
    size_t n_path;
    int ping_pong;            /* -1 (default): chains go back and forth,
                                 rings round; 0: round (path closes); 1: back
                                 and forth */
} scm_oscillator_def;

SCM_API scm_oscillator_def scm_oscillator_default_def(void);
/* The oscillator acts at once: the factor shows its pose at the scene's
 * current time (phase included), so the first frame does not jump.
 * SCM_ERR_INVALID_ARGUMENT when the factor is neither ring nor chain and
 * no path is given, or consecutive path symbols share no simplex. */
SCM_API scm_status scm_scene_add_oscillator(scm_scene *scene, size_t factor,
                                            const scm_oscillator_def *def,
                                            size_t *behavior, scm_error *err);

typedef struct scm_mass_spring_def {
    size_t struct_size;
    double mass;        /* default 1 */
    double stiffness;   /* spring constant; default 40 */
    double damping;     /* spring damping (relative velocity); default 2 */
    double viscosity;   /* drag of the medium (absolute velocity); default 0.5 */
    double substep;     /* integration step, seconds; default 1/240 */
    /* Added after 0.1 (appended; older callers keep the defaults). */
    size_t anchor_point; /* SCM_SCENE_NONE (default): the anchor is where
                            scm_scene_set_anchor puts it (at first the
                            mass's start); else it follows this scene tug
                            point (not the mass's own), read at the start
                            of each step, so a drag of it in one step pulls
                            from the next */
    int anchor_given;    /* 1: the anchor starts at `anchor`, at rest */
    double anchor[2];
} scm_mass_spring_def;

SCM_API scm_mass_spring_def scm_mass_spring_default_def(void);
/* On a scene tug point: the mass starts at its position, and so does the
 * anchor unless the def places it (anchor_point, anchor_given). Moving the
 * anchor later (scm_scene_set_anchor) gives it a velocity, which the
 * spring's damping feels. */
SCM_API scm_status scm_scene_add_mass_spring(scm_scene *scene, size_t tug_point,
                                             const scm_mass_spring_def *def,
                                             size_t *behavior, scm_error *err);
SCM_API scm_status scm_scene_set_anchor(scm_scene *scene, size_t behavior, double x,
                                        double y, scm_error *err);
/* The mass's position and velocity. */
SCM_API scm_status scm_scene_get_mass(const scm_scene *scene, size_t behavior,
                                      double position[2], double velocity[2],
                                      scm_error *err);

typedef struct scm_squash_def {
    size_t struct_size;
    const char *squash, *neutral, *stretch; /* symbol names; default as named */
    double full_speed;   /* speed of full stretch, units/s; default 400 */
    double ground;       /* y of the ground line (y grows down); default 1e300
                            (no ground) */
    double radius;       /* placement origin to the model's bottom; default 0 */
    double impact_time;  /* seconds an impact squashes; default 0.2 */
    int ballistic;       /* 1: the behaviour moves the placement itself */
    double gravity;      /* for ballistic; default 980 */
    double restitution;  /* bounce, for ballistic; default 0.75 */
    double velocity[2];  /* starting velocity, for ballistic */
    double substep;      /* seconds; default 1/240 */
    /* Added after 0.1 (appended; older callers keep the defaults). */
    size_t ground_point; /* SCM_SCENE_NONE (default): the ground line is
                            `ground`; else the y of this scene tug point,
                            read every step (a floor another model moves) */
} scm_squash_def;

SCM_API scm_squash_def scm_squash_default_def(void);
SCM_API scm_status scm_scene_add_squash_stretch(scm_scene *scene, size_t model,
                                                size_t factor, const scm_squash_def *def,
                                                size_t *behavior, scm_error *err);

SCM_API size_t scm_scene_behavior_count(const scm_scene *scene);
/* Turns a behaviour off (it does nothing in steps, and its factors are
 * free to tug) or on again (default on). A mass-spring turned on starts
 * at rest where its point is. */
SCM_API scm_status scm_scene_enable_behavior(scm_scene *scene, size_t behavior,
                                             int enabled, scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
