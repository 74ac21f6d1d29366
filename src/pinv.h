/* pinv.h: thin SVD and the Moore-Penrose pseudo-inverse behind tugging. */
#ifndef SCM_PINV_H
#define SCM_PINV_H

#include "internal.h"

/* Scratch for SVDs of up to max_m x max_n matrices, allocated once so that
 * tugging allocates nothing per call. All matrices are column-major. */
typedef struct scm__svd_work {
    size_t max_m, max_n;
    double *u;  /* m x k, leading dimension m (k = min(m, n)) */
    double *s;  /* k singular values, decreasing */
    double *vt; /* k x n, leading dimension k */
    double *a;  /* copy of the input, which both backends overwrite */
    double *work;
    size_t lwork;
} scm__svd_work;

scm_status scm__svd_work_init(scm__svd_work *w, const scm_allocator *alloc,
                              size_t max_m, size_t max_n, scm_error *err);
void scm__svd_work_free(scm__svd_work *w, const scm_allocator *alloc);

/* Which SVD: LAPACKE's dgesvd (only when built with it) or the internal
 * one-sided Jacobi SVD. */
enum { SCM__SVD_LAPACKE = 1, SCM__SVD_INTERNAL = 2 };

/* Up to this many rows or columns (the smaller), the internal SVD beats
 * dgesvd: bench/bench_svd measured it 3 to 30 times faster on the shapes
 * tugging makes (a 2-row point against a few zone weights), and about even
 * from 8 on. SCM_SVD_AUTO uses it there. */
#define SCM__SVD_SMALL 6

/* Thin SVD of the m x n column-major matrix A (m <= max_m, n <= max_n) into
 * w->u, w->s, w->vt. Returns 0, or non-zero when the backend failed to
 * converge (the caller reports it). */
int scm__svd(scm__svd_work *w, int backend, size_t m, size_t n, const double *A);

/* x = A^+ r from the SVD in w: singular values at or below rtol * s[0] are
 * dropped; damping > 0 gives damped least squares, s / (s^2 + damping^2)
 * instead of 1 / s. x has n entries. */
void scm__pinv_apply(const scm__svd_work *w, size_t m, size_t n, const double *r,
                     double rtol, double damping, double *x);

#endif
