/* space.h: the state space's layout, shared with state (state.h) and the
 * model's blocks (model_block.c). */
#ifndef SCM_SPACE_INTERNAL_H
#define SCM_SPACE_INTERNAL_H

#include "complex.h"
#include "scm_space.h"

struct scm_space {
    scm__refcount refs;
    scm_allocator alloc;
    size_t n_factors;
    scm_complex *factors[SCM_MAX_FACTORS];
    char names[SCM_MAX_FACTORS][SCM_NAME_MAX + 1];
    size_t vertex_count, zone_count, symbol_count;
    size_t vertex_stride[SCM_MAX_FACTORS]; /* row-major, factor 0 slowest */
    size_t zone_stride[SCM_MAX_FACTORS];
    size_t symbol_offset[SCM_MAX_FACTORS + 1]; /* into dense weights */
    size_t slot_offset[SCM_MAX_FACTORS + 1];   /* into a state's local weights */
};

/* "(o, u)": a vertex by its symbols, for messages (cut to cap). */
void scm__vertex_name(const scm_space *sp, size_t vertex, char *out, size_t cap);
/* "{o,p,q} x {u,v}": a zone by its simplices, for messages. */
void scm__zone_name(const scm_space *sp, size_t zone, char *out, size_t cap);
/* "(o, u)": corner c of zone (in zone-data order), for messages. */
void scm__corner_name(const scm_space *sp, size_t zone, size_t corner, char *out,
                      size_t cap);

#endif
