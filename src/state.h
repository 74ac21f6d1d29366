/* state.h: the state's layout, shared by state.c, the model (model.h, and
 * through it tugging) and the scene (scene.c, scene_attach.c, scene_clone.c). */
#ifndef SCM_STATE_INTERNAL_H
#define SCM_STATE_INTERNAL_H

#include "scm_state.h"
#include "space.h"

struct scm_state {
    scm_allocator alloc;
    scm_space *space;
    size_t *simplex; /* per factor: its owning simplex */
    /* Local weights: factor i's are weights[space->slot_offset[i] + j] for the
     * j-th symbol of its owning simplex. Both arrays follow the struct in
     * its one allocation (crowds of scenes hold many states). */
    double *weights;
};

/* The owning simplex's size and symbols for factor i. */
#define SCM__STATE_SIMPLEX_SIZE(s, i)                                          \
    ((s)->space->factors[i]->simplex_start[(s)->simplex[i] + 1] -             \
     (s)->space->factors[i]->simplex_start[(s)->simplex[i]])
#define SCM__STATE_SIMPLEX_SYMBOLS(s, i)                                       \
    ((s)->space->factors[i]->simplex_symbols +                                 \
     (s)->space->factors[i]->simplex_start[(s)->simplex[i]])
#define SCM__STATE_WEIGHTS(s, i) ((s)->weights + (s)->space->slot_offset[i])

/* A new state of space, its weights all 0 (not yet valid: callers set them), using
 * `requested` or, when NULL, the space's allocator. */
scm_status scm__state_alloc(const scm_allocator *requested, scm_space *space,
                            scm_state **out, const char *fn, scm_error *err);

#endif
