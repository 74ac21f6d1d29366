/* pinv.c: thin SVD (LAPACKE or one-sided Jacobi) and pseudo-inverse solves. */
#include <math.h>
#include <string.h>

#include "pinv.h"

#if SCM_HAS_LAPACKE
#include <lapacke.h>
#endif

static size_t min_size(size_t a, size_t b) { return a < b ? a : b; }
static size_t max_size(size_t a, size_t b) { return a > b ? a : b; }

/* Workspace dgesvd needs for an m x n problem (its documented minimum and
 * its own optimum, whichever is larger), queried once at set-up. */
static size_t lapacke_lwork(size_t m, size_t n)
{
    size_t k = min_size(m, n), need = max_size(3 * k + max_size(m, n), 5 * k);
#if SCM_HAS_LAPACKE
    double query = 0.0, dummy = 0.0;
    lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'S', 'S', (lapack_int)m,
                                          (lapack_int)n, &dummy, (lapack_int)m, &dummy,
                                          &dummy, (lapack_int)m, &dummy, (lapack_int)k,
                                          &query, -1);
    if (info == 0 && query > (double)need)
        need = (size_t)query;
#endif
    return need;
}

scm_status scm__svd_work_init(scm__svd_work *w, const scm_allocator *alloc,
                              size_t max_m, size_t max_n, scm_error *err)
{
    size_t k = min_size(max_m, max_n), big = max_size(max_m, max_n);
    size_t jacobi = big * k + k * k + k; /* copy, rotations, column norms */
    memset(w, 0, sizeof *w);
    w->max_m = max_m;
    w->max_n = max_n;
    w->lwork = max_size(lapacke_lwork(max_m, max_n), jacobi);
    w->u = scm__calloc(alloc, max_m * k, sizeof(double));
    w->s = scm__calloc(alloc, k, sizeof(double));
    w->vt = scm__calloc(alloc, k * max_n, sizeof(double));
    w->a = scm__calloc(alloc, max_m * max_n, sizeof(double));
    w->work = scm__calloc(alloc, w->lwork, sizeof(double));
    if (!w->u || !w->s || !w->vt || !w->a || !w->work) {
        scm__svd_work_free(w, alloc);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "SVD workspace: out of memory");
    }
    return SCM_OK;
}

void scm__svd_work_free(scm__svd_work *w, const scm_allocator *alloc)
{
    scm__free(alloc, w->u);
    scm__free(alloc, w->s);
    scm__free(alloc, w->vt);
    scm__free(alloc, w->a);
    scm__free(alloc, w->work);
    memset(w, 0, sizeof *w);
}

/* One-sided Jacobi (Hestenes): rotates pairs of the q columns of the p x q
 * matrix B until they are mutually orthogonal, applying the same rotations
 * to the q x q matrix R (initially I). Then B = A R has orthogonal columns
 * whose norms are the singular values. Accurate to working precision, even
 * in the small singular values. */
static void jacobi_orthogonalise(double *B, size_t p, size_t q, double *R)
{
    size_t i, j, r, sweep;
    memset(R, 0, q * q * sizeof(double));
    for (i = 0; i < q; i++)
        R[i * q + i] = 1.0;
    for (sweep = 0; sweep < 80; sweep++) {
        int rotated = 0;
        for (i = 0; i + 1 < q; i++)
            for (j = i + 1; j < q; j++) {
                double *bi = B + i * p, *bj = B + j * p, alpha = 0, beta = 0, gamma = 0;
                double zeta, t, c, s;
                for (r = 0; r < p; r++) {
                    alpha += bi[r] * bi[r];
                    beta += bj[r] * bj[r];
                    gamma += bi[r] * bj[r];
                }
                if (gamma == 0.0 || fabs(gamma) <= 1e-15 * sqrt(alpha * beta))
                    continue;
                rotated = 1;
                zeta = (beta - alpha) / (2.0 * gamma);
                t = (zeta >= 0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
                c = 1.0 / sqrt(1.0 + t * t);
                s = c * t;
                for (r = 0; r < p; r++) {
                    double x = bi[r], y = bj[r];
                    bi[r] = c * x - s * y;
                    bj[r] = s * x + c * y;
                }
                for (r = 0; r < q; r++) {
                    double x = R[i * q + r], y = R[j * q + r];
                    R[i * q + r] = c * x - s * y;
                    R[j * q + r] = s * x + c * y;
                }
            }
        if (!rotated)
            return;
    }
}

static double column_norm(const double *c, size_t p)
{
    double sum = 0.0;
    size_t r;
    for (r = 0; r < p; r++)
        sum += c[r] * c[r];
    return sqrt(sum);
}

/* Internal SVD: Jacobi on A (m >= n) or on A^T (m < n), so the rotations act
 * on the shorter side; results land in w->u, w->s, w->vt sorted as LAPACK
 * sorts them, by decreasing singular value. */
static void svd_jacobi(scm__svd_work *w, size_t m, size_t n, const double *A)
{
    size_t k = min_size(m, n), p = max_size(m, n), i, j, r;
    double *B = w->work, *R = B + p * k, *norms = R + k * k;
    int transposed = m < n;
    for (j = 0; j < k; j++) /* B holds A (p = m) or A^T (p = n), column-major */
        for (r = 0; r < p; r++)
            B[j * p + r] = transposed ? A[r * m + j] : A[j * m + r];
    jacobi_orthogonalise(B, p, k, R);
    for (j = 0; j < k; j++)
        norms[j] = column_norm(B + j * p, p);
    for (j = 0; j < k; j++) {
        size_t c = 0;
        double sigma, inv;
        for (i = 1; i < k; i++) /* the largest column not yet taken */
            if (norms[i] > norms[c])
                c = i;
        sigma = norms[c];
        norms[c] = -1.0;
        inv = sigma > 0 ? 1.0 / sigma : 0.0;
        w->s[j] = sigma;
        /* The normalised column of B is a singular vector on B's side; the
         * rotation's column is the singular vector on the other side. */
        for (r = 0; r < p; r++) {
            double b = B[c * p + r] * inv;
            if (transposed)
                w->vt[r * k + j] = b; /* v_j(r) */
            else
                w->u[j * m + r] = b;
        }
        for (r = 0; r < k; r++) {
            double rot = R[c * k + r];
            if (transposed)
                w->u[j * m + r] = rot;
            else
                w->vt[r * k + j] = rot;
        }
    }
}

int scm__svd(scm__svd_work *w, int backend, size_t m, size_t n, const double *A)
{
    if (m == 0 || n == 0 || m > w->max_m || n > w->max_n)
        return -1;
#if SCM_HAS_LAPACKE
    if (backend == SCM__SVD_LAPACKE) {
        size_t k = min_size(m, n);
        lapack_int info;
        memcpy(w->a, A, m * n * sizeof(double));
        info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'S', 'S', (lapack_int)m,
                                   (lapack_int)n, w->a, (lapack_int)m, w->s, w->u,
                                   (lapack_int)m, w->vt, (lapack_int)k, w->work,
                                   (lapack_int)w->lwork);
        return info == 0 ? 0 : (int)info;
    }
#endif
    if (backend != SCM__SVD_INTERNAL && backend != SCM__SVD_LAPACKE)
        return -1;
    svd_jacobi(w, m, n, A);
    return 0;
}

void scm__pinv_apply(const scm__svd_work *w, size_t m, size_t n, const double *r,
                     double rtol, double damping, double *x)
{
    size_t k = min_size(m, n), j, i;
    double cutoff = rtol * w->s[0];
    memset(x, 0, n * sizeof(double));
    for (j = 0; j < k; j++) {
        double sigma = w->s[j], ur = 0.0, f;
        if (!(sigma > cutoff) || sigma == 0.0)
            break; /* sorted: the rest are smaller */
        for (i = 0; i < m; i++)
            ur += w->u[j * m + i] * r[i];
        f = damping > 0.0 ? sigma / (sigma * sigma + damping * damping) : 1.0 / sigma;
        for (i = 0; i < n; i++)
            x[i] += w->vt[i * k + j] * f * ur;
    }
}
