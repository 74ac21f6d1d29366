/* scm_space.h: state spaces (paper section 2.3).
 *
 * A state space is the cross product S_1 x ... x S_k of k >= 1 simplicial
 * complexes, its factors. A vertex of the space is a tuple of one symbol per
 * factor; a zone is a tuple of one simplex per factor, the region on which
 * the re-parameterization map is multilinear.
 *
 * Vertices and zones are numbered in row-major (mixed-radix) order with
 * factor 0 most significant: vertex (a, b) of S_1 x S_2 is a * |V_2| + b,
 * exactly the order of the paper's x[a][b].
 *
 * A space is immutable and reference counted; it holds a reference to each
 * of its factors.
 */
#ifndef SCM_SPACE_H
#define SCM_SPACE_H

#include "scm_complex.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scm_space scm_space;

typedef struct scm_space_def {
    size_t struct_size;              /* sizeof(scm_space_def) */
    const scm_allocator *allocator;  /* NULL: malloc and free; copied */
} scm_space_def;

SCM_API scm_space_def scm_space_default_def(void);

/* Creates the cross product of n_factors complexes (1 to SCM_MAX_FACTORS).
 *   factors       the complexes; the space takes a reference to each, so the
 *                 caller may destroy its own. A complex may appear twice.
 *   factor_names  n_factors distinct names, copied; NULL names the factors
 *                 "S1", "S2", ... as the paper does
 *   out           receives the space (one reference, owned by the caller)
 * Returns SCM_OK; SCM_ERR_INVALID_ARGUMENT for NULL pointers, bad or
 * duplicate names, zero factors; SCM_ERR_LIMIT for more than
 * SCM_MAX_FACTORS factors or a vertex or zone count beyond SIZE_MAX;
 * SCM_ERR_NO_MEMORY. */
SCM_API scm_status scm_space_create(const scm_space_def *def, size_t n_factors,
                                    scm_complex *const *factors,
                                    const char *const *factor_names,
                                    scm_space **out, scm_error *err);

SCM_API scm_space *scm_space_reference(scm_space *space);
SCM_API void scm_space_destroy(scm_space *space);

/* Queries; 0 or NULL for a NULL space or an index out of range. */
SCM_API size_t scm_space_factor_count(const scm_space *space);
/* Borrowed: valid while the space lives (take a reference to keep it). */
SCM_API scm_complex *scm_space_factor(const scm_space *space, size_t factor);
SCM_API const char *scm_space_factor_name(const scm_space *space, size_t factor);
/* Number of vertices: the product of the factors' symbol counts. */
SCM_API size_t scm_space_vertex_count(const scm_space *space);
/* Number of zones: the product of the factors' simplex counts. */
SCM_API size_t scm_space_zone_count(const scm_space *space);
/* Total symbols over all factors: the length of a state's dense weights. */
SCM_API size_t scm_space_symbol_count(const scm_space *space);
/* Where factor's symbols start in the dense weights. */
SCM_API size_t scm_space_symbol_offset(const scm_space *space, size_t factor);

/* SCM_ERR_UNKNOWN_NAME when no factor has that name. */
SCM_API scm_status scm_space_factor_index(const scm_space *space, const char *name,
                                          size_t *factor, scm_error *err);

/* Vertex index from one symbol index per factor (n must be the factor
 * count), and back. SCM_ERR_SIZE, SCM_ERR_OUT_OF_RANGE. */
SCM_API scm_status scm_space_vertex_index(const scm_space *space,
                                          const size_t *symbols, size_t n,
                                          size_t *vertex, scm_error *err);
SCM_API scm_status scm_space_vertex_symbols(const scm_space *space, size_t vertex,
                                            size_t *symbols, size_t n,
                                            scm_error *err);
/* Vertex index from one symbol name per factor; SCM_ERR_UNKNOWN_NAME. */
SCM_API scm_status scm_space_vertex_index_named(const scm_space *space,
                                                const char *const *symbols, size_t n,
                                                size_t *vertex, scm_error *err);

/* Zone index from one simplex index per factor, and back. */
SCM_API scm_status scm_space_zone_index(const scm_space *space,
                                        const size_t *simplices, size_t n,
                                        size_t *zone, scm_error *err);
SCM_API scm_status scm_space_zone_simplices(const scm_space *space, size_t zone,
                                            size_t *simplices, size_t n,
                                            scm_error *err);
/* Number of vertices of a zone (the product of its simplices' sizes); 0 for a
 * zone out of range. */
SCM_API size_t scm_space_zone_corner_count(const scm_space *space, size_t zone);

#ifdef __cplusplus
}
#endif

#endif
