/* complex.h: the complex's layout, shared with the modules built on it. */
#ifndef SCM_COMPLEX_INTERNAL_H
#define SCM_COMPLEX_INTERNAL_H

#include "internal.h"
#include "scm_complex.h"

struct scm_complex {
    scm__refcount refs;
    scm_allocator alloc;
    size_t n_symbols;
    char **symbol_names;
    size_t n_simplices;
    size_t max_simplex_size;
    size_t *simplex_start;   /* n_simplices + 1 offsets into simplex_symbols */
    size_t *simplex_symbols; /* increasing within each simplex */
    size_t *incidence_start; /* n_symbols + 1 offsets into incidence */
    size_t *incidence;       /* per symbol, the simplices containing it */
};

/* Position of symbol within simplex, or SCM__NONE. */
size_t scm__simplex_position(const scm_complex *c, size_t simplex, size_t symbol);

/* The lowest-numbered simplex that contains all n symbols (n >= 1), trying
 * `prefer` first when it is a valid simplex; SCM__NONE if none does. */
size_t scm__complex_find_simplex(const scm_complex *c, const size_t *symbols,
                                 size_t n, size_t prefer);

/* Writes "{o,p,q}" (cut to fit) into buf. */
void scm__format_simplex(const scm_complex *c, size_t simplex, char *buf, size_t cap);

/* Validates dense weights (one per symbol) as a point of the complex, as
 * scm_complex_locate documents; `what` names the weights in messages. */
scm_status scm__complex_locate(const scm_complex *c, const double *weights,
                               double tolerance, size_t prefer, const char *what,
                               size_t *simplex, scm_error *err);

#endif
