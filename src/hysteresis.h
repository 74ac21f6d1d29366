/* hysteresis.h: the instance's layout, shared by hysteresis.c with
 * image-space tugging (graphic_frames.c) and the scene (scene_attach.c,
 * scene_clone.c). */
#ifndef SCM_HYSTERESIS_INTERNAL_H
#define SCM_HYSTERESIS_INTERNAL_H

#include "model.h"
#include "scm_hysteresis.h"

struct scm_instance {
    scm_allocator alloc;
    scm_model *model;
    scm_state *state;
    scm_state *leg_a, *leg_b; /* the two ends of a zone crossing */
    double *actual;           /* per parameter; used for hysteretic ones */
    double *saved;            /* actual values before a tug, for errors
                                 (NULL until a tug needs it) */
    double *scratch;          /* one per zone weight, for aligned walks */
    double *row;              /* one per zone weight: a Jacobian row */
};

/* True when a parameter of inst's model is hysteretic: a tug must then
 * report its moves (and may not restart, see scm_tug.h). */
int scm__instance_accumulates(const scm_instance *inst);
/* Before a tug that may fail: keeps the actual values to put back with
 * scm__instance_restore (SCM_ERR_NO_MEMORY when the keeping space, made at
 * the first tug of a model with hysteretic parameters, cannot be had).
 * Models without hysteretic parameters keep nothing: a tug never changes
 * their actual values. */
scm_status scm__instance_save(scm_instance *inst, scm_error *err);
void scm__instance_restore(scm_instance *inst);
/* Adds to every hysteretic parameter what the move from -> to adds. */
void scm__instance_accumulate(scm_instance *inst, const scm_state *from,
                              const scm_state *to);

/* Parameter param's value at a trial state of a tug from the instance's
 * state (for a hysteretic one: actual + what the move would add), and, when
 * with_jac, its gradient with respect to the trial's zone weights, returned
 * in inst->row (valid until the next call). */
double scm__instance_trial_value(scm_instance *inst, const scm_state *trial, size_t param,
                                 int with_jac);
/* The same for n parameters: values into out (NULL: not wanted) and, when
 * rows is not NULL, their gradients (n rows of the trial's zone weights,
 * row-major); the conservative ones in one walk of the zone's corners. */
void scm__instance_trial_values(scm_instance *inst, const scm_state *trial,
                                const size_t *params, size_t n, double *out, double *rows);

#endif
