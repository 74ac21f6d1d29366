/* scm_complex.h: simplicial complexes (paper section 2.3).
 *
 * A complex is a set of named symbols and its top-level simplices: subsets of
 * the symbols of which none is a face (subset) of another. Its standard
 * embedding is the set of weight vectors over the symbols that lie in one
 * simplex: every weight in [0, 1], the weights summing to 1, and only the
 * simplex's symbols non-zero.
 *
 * A complex is immutable and reference counted: it may be shared by any
 * number of state spaces and threads. Symbols are numbered 0..n-1 in the
 * order given; simplices 0..m-1 in the order given, and the symbols of each
 * simplex are kept in increasing symbol order.
 */
#ifndef SCM_COMPLEX_H
#define SCM_COMPLEX_H

#include "scm_common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scm_complex scm_complex;

typedef struct scm_complex_def {
    size_t struct_size;              /* sizeof(scm_complex_def) */
    const scm_allocator *allocator;  /* NULL: malloc and free; copied */
} scm_complex_def;

SCM_API scm_complex_def scm_complex_default_def(void);

/* Creates a complex from symbol names and simplices given as symbol indices.
 *   def             options, or NULL for the defaults
 *   symbol_names    n_symbols names, copied (see SCM_NAME_MAX for the rules)
 *   simplex_sizes   n_simplices counts of symbols
 *   simplex_symbols the simplices' symbol indices, one after another
 *                   (sum of simplex_sizes entries)
 *   out             receives the new complex (one reference, owned by the
 *                   caller: release it with scm_complex_destroy)
 * Returns SCM_OK; SCM_ERR_INVALID_ARGUMENT for NULL pointers, bad names or a
 * bad def; SCM_ERR_INVALID_COMPLEX for no symbols, duplicate symbol names,
 * no simplices, an empty simplex, a symbol repeated within a simplex, a
 * symbol index out of range, a simplex that is a face of (or equal to)
 * another, or a symbol that belongs to no simplex; SCM_ERR_LIMIT for a
 * simplex of more than SCM_MAX_SIMPLEX_SIZE symbols; SCM_ERR_NO_MEMORY. */
SCM_API scm_status scm_complex_create(const scm_complex_def *def, size_t n_symbols,
                                      const char *const *symbol_names,
                                      size_t n_simplices, const size_t *simplex_sizes,
                                      const size_t *simplex_symbols,
                                      scm_complex **out, scm_error *err);

/* As scm_complex_create, with the simplices' symbols given by name. An
 * unknown name is SCM_ERR_UNKNOWN_NAME. */
SCM_API scm_status scm_complex_create_named(const scm_complex_def *def,
                                            size_t n_symbols,
                                            const char *const *symbol_names,
                                            size_t n_simplices,
                                            const size_t *simplex_sizes,
                                            const char *const *simplex_symbol_names,
                                            scm_complex **out, scm_error *err);

/* Takes one more reference; returns complex (NULL stays NULL). */
SCM_API scm_complex *scm_complex_reference(scm_complex *complex);
/* Drops one reference; the complex is freed with the last one. NULL is a
 * no-op. */
SCM_API void scm_complex_destroy(scm_complex *complex);

/* Queries. Each returns 0 (or NULL) for a NULL complex or an index out of
 * range; pointers stay valid as long as the complex lives. */
SCM_API size_t scm_complex_symbol_count(const scm_complex *complex);
SCM_API const char *scm_complex_symbol_name(const scm_complex *complex, size_t symbol);
SCM_API size_t scm_complex_simplex_count(const scm_complex *complex);
/* Number of symbols in a simplex (its dimension plus one). */
SCM_API size_t scm_complex_simplex_size(const scm_complex *complex, size_t simplex);
/* The simplex's symbol indices, increasing; *size receives their count. */
SCM_API const size_t *scm_complex_simplex_symbols(const scm_complex *complex,
                                                  size_t simplex, size_t *size);
/* The largest simplex size in the complex. */
SCM_API size_t scm_complex_max_simplex_size(const scm_complex *complex);

/* Looks a symbol up by name. SCM_ERR_UNKNOWN_NAME if there is none. */
SCM_API scm_status scm_complex_symbol_index(const scm_complex *complex,
                                            const char *name, size_t *symbol,
                                            scm_error *err);

/* Adjacency: the top-level simplices that contain the face given by
 * face_len distinct symbol indices, in increasing order. Writes up to
 * capacity indices to simplices (which may be NULL when capacity is 0) and
 * the total number found to *count, so a call with capacity 0 sizes the
 * buffer. The cost depends on the simplices around the face, not on the
 * size of the complex. SCM_ERR_INVALID_ARGUMENT for an empty face or a
 * repeated symbol, SCM_ERR_OUT_OF_RANGE for a bad symbol index. */
SCM_API scm_status scm_complex_simplices_containing(const scm_complex *complex,
                                                    const size_t *face,
                                                    size_t face_len,
                                                    size_t *simplices,
                                                    size_t capacity, size_t *count,
                                                    scm_error *err);

/* Membership in the standard embedding: weights holds one weight per symbol
 * (n_weights must equal the symbol count). The point is in the complex if
 * every weight lies within tolerance of [0, 1], the sum lies within
 * tolerance of 1, and the symbols whose weight exceeds tolerance all lie in
 * one simplex. On success *simplex receives the lowest-numbered simplex that
 * contains them. Otherwise SCM_ERR_NOT_IN_COMPLEX with the reason: a negative
 * weight, a weight above 1, a sum that is not 1, or a support that lies in no
 * simplex; SCM_ERR_NOT_FINITE for NaN or infinity; SCM_ERR_SIZE;
 * SCM_ERR_INVALID_ARGUMENT for a tolerance that is negative, not finite or
 * 0.5 or more. */
SCM_API scm_status scm_complex_locate(const scm_complex *complex,
                                      const double *weights, size_t n_weights,
                                      double tolerance, size_t *simplex,
                                      scm_error *err);

/* A drawing of the complex as a state-space diagram (the paper's Figure 5):
 * xy[2 i], xy[2 i + 1] place symbol i (n must be twice the symbol count) in
 * about a unit square. Classical multidimensional scaling of the symbols'
 * distances along edges: chains come out straight, rings round, a kite as
 * a kite; parts that do not touch a little apart. Deterministic: the same
 * bits on every target. Hosts draw simplices between these places and a
 * state at the weighted sum of its symbols' places (scm-view, the web
 * player and the Jupyter widget do). SCM_ERR_SIZE for a wrong n,
 * SCM_ERR_LIMIT past SCM_MAX_LAYOUT_SYMBOLS symbols (the cost grows with
 * their square); xy is written only on success. */
#define SCM_MAX_LAYOUT_SYMBOLS 1024
SCM_API scm_status scm_complex_layout(const scm_complex *complex, double *xy, size_t n,
                                      scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
