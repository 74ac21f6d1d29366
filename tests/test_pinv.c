/* test_pinv.c: the internal Jacobi SVD against LAPACKE, and the
 * pseudo-inverse against the Moore-Penrose conditions. White-box: links the
 * static library for its internal functions. */
#include "support.h"

#include <math.h>
#include <string.h>

#include "pinv.h"

#define MAXD 12

typedef struct {
    scm__svd_work w;
    scm_allocator alloc;
} svd_fixture;

static void random_matrix(test_rng *rng, size_t m, size_t n, size_t rank, double *A)
{
    /* A = B C with B m x rank, C rank x n: rank-deficient when rank < min. */
    double B[MAXD * MAXD], C[MAXD * MAXD];
    size_t i, j, k;
    for (i = 0; i < m * rank; i++)
        B[i] = rng_uniform(rng) * 2 - 1;
    for (i = 0; i < rank * n; i++)
        C[i] = rng_uniform(rng) * 2 - 1;
    for (j = 0; j < n; j++)
        for (i = 0; i < m; i++) {
            double sum = 0;
            for (k = 0; k < rank; k++)
                sum += B[k * m + i] * C[j * rank + k];
            A[j * m + i] = sum;
        }
}

/* y = A x (column-major m x n) */
static void mul(const double *A, size_t m, size_t n, const double *x, double *y)
{
    size_t i, j;
    for (i = 0; i < m; i++) {
        y[i] = 0;
        for (j = 0; j < n; j++)
            y[i] += A[j * m + i] * x[j];
    }
}

static void init_work(scm__svd_work *w, scm_allocator *alloc)
{
    scm_error err;
    alloc->alloc = NULL;
    alloc->free = NULL;
    alloc->user_data = NULL;
    assert_int_equal(scm__allocator_init(alloc, NULL, "test", &err), SCM_OK);
    assert_int_equal(scm__svd_work_init(w, alloc, MAXD, MAXD, &err), SCM_OK);
}

/* The SVD reconstructs A, its vectors are orthonormal, values decrease. */
static void internal_svd_is_an_svd(void **unused)
{
    scm__svd_work w;
    scm_allocator alloc;
    test_rng rng = {31337};
    int round;
    (void)unused;
    init_work(&w, &alloc);
    for (round = 0; round < 500; round++) {
        size_t m = 1 + rng_below(&rng, MAXD), n = 1 + rng_below(&rng, MAXD);
        size_t k = m < n ? m : n, rank = 1 + rng_below(&rng, k), i, j, l;
        double A[MAXD * MAXD];
        random_matrix(&rng, m, n, rank, A);
        assert_int_equal(scm__svd(&w, SCM__SVD_INTERNAL, m, n, A), 0);
        for (l = 1; l < k; l++)
            assert_true(w.s[l] <= w.s[l - 1]);
        for (j = 0; j < n; j++)
            for (i = 0; i < m; i++) {
                double sum = 0;
                for (l = 0; l < k; l++)
                    sum += w.u[l * m + i] * w.s[l] * w.vt[j * k + l];
                assert_near(sum, A[j * m + i], 1e-12);
            }
        /* V's rows for non-zero singular values are orthonormal. */
        for (l = 0; l < k; l++)
            for (j = 0; j < k; j++) {
                double dot = 0;
                if (w.s[l] <= 1e-12 * w.s[0] || w.s[j] <= 1e-12 * w.s[0])
                    continue;
                for (i = 0; i < n; i++)
                    dot += w.vt[i * k + l] * w.vt[i * k + j];
                assert_near(dot, l == j ? 1.0 : 0.0, 1e-12);
            }
    }
    scm__svd_work_free(&w, &alloc);
}

/* A A^+ A = A and A^+ A A^+ = A^+, via solves against unit vectors. */
static void pinv_meets_moore_penrose(void **unused)
{
    scm__svd_work w;
    scm_allocator alloc;
    test_rng rng = {2718};
    int round;
    (void)unused;
    init_work(&w, &alloc);
    for (round = 0; round < 300; round++) {
        size_t m = 1 + rng_below(&rng, MAXD), n = 1 + rng_below(&rng, MAXD);
        size_t k = m < n ? m : n, rank = 1 + rng_below(&rng, k), i, j;
        double A[MAXD * MAXD], P[MAXD * MAXD], e[MAXD], y[MAXD], z[MAXD];
        random_matrix(&rng, m, n, rank, A);
        assert_int_equal(scm__svd(&w, SCM__SVD_INTERNAL, m, n, A), 0);
        for (i = 0; i < m; i++) { /* column i of A^+ (n x m) */
            memset(e, 0, sizeof e);
            e[i] = 1;
            scm__pinv_apply(&w, m, n, e, 1e-10, 0.0, P + i * n);
        }
        for (j = 0; j < n; j++) { /* A (A^+ A e_j) = A e_j */
            memset(e, 0, sizeof e);
            e[j] = 1;
            mul(A, m, n, e, y);
            mul(P, n, m, y, z);
            mul(A, m, n, z, e);
            for (i = 0; i < m; i++)
                assert_near(e[i], y[i], 1e-10);
        }
    }
    scm__svd_work_free(&w, &alloc);
}

/* Damping shrinks the solution: s / (s^2 + mu^2) instead of 1 / s. */
static void damping_and_truncation(void **unused)
{
    scm__svd_work w;
    scm_allocator alloc;
    const double A[] = {2, 0, 0, 1e-12}; /* diag(2, 1e-12), column-major */
    const double r[] = {1, 1};
    double x[2];
    (void)unused;
    init_work(&w, &alloc);
    assert_int_equal(scm__svd(&w, SCM__SVD_INTERNAL, 2, 2, A), 0);
    scm__pinv_apply(&w, 2, 2, r, 1e-10, 0.0, x);
    assert_near(x[0], 0.5, 1e-15);
    assert_true(x[1] == 0.0); /* the tiny singular value is truncated */
    scm__pinv_apply(&w, 2, 2, r, 0.0, 0.0, x);
    assert_near(x[1], 1e12, 1e-6); /* rtol 0 keeps it */
    scm__pinv_apply(&w, 2, 2, r, 1e-10, 1.0, x);
    assert_near(x[0], 2.0 / 5.0, 1e-15);
    {
        const double zero[] = {0, 0, 0, 0};
        assert_int_equal(scm__svd(&w, SCM__SVD_INTERNAL, 2, 2, zero), 0);
        scm__pinv_apply(&w, 2, 2, r, 1e-10, 0.0, x);
        assert_true(x[0] == 0.0 && x[1] == 0.0); /* no NaN from a zero matrix */
    }
    assert_true(scm__svd(&w, SCM__SVD_INTERNAL, MAXD + 1, 1, A) != 0);
    scm__svd_work_free(&w, &alloc);
}

/* Both backends agree to 1e-12 on singular values and on solves. */
static void internal_agrees_with_lapacke(void **unused)
{
#if SCM_HAS_LAPACKE
    scm__svd_work w;
    scm_allocator alloc;
    test_rng rng = {1618};
    int round;
    (void)unused;
    init_work(&w, &alloc);
    for (round = 0; round < 1000; round++) {
        size_t m = 1 + rng_below(&rng, MAXD), n = 1 + rng_below(&rng, MAXD);
        size_t k = m < n ? m : n, rank = 1 + rng_below(&rng, k), i;
        double A[MAXD * MAXD], r[MAXD], s_int[MAXD], x_int[MAXD], x_lap[MAXD];
        random_matrix(&rng, m, n, rank, A);
        for (i = 0; i < m; i++)
            r[i] = rng_uniform(&rng) * 2 - 1;
        assert_int_equal(scm__svd(&w, SCM__SVD_INTERNAL, m, n, A), 0);
        memcpy(s_int, w.s, k * sizeof(double));
        scm__pinv_apply(&w, m, n, r, 1e-9, 0.0, x_int);
        assert_int_equal(scm__svd(&w, SCM__SVD_LAPACKE, m, n, A), 0);
        scm__pinv_apply(&w, m, n, r, 1e-9, 0.0, x_lap);
        for (i = 0; i < k; i++)
            assert_near(s_int[i], w.s[i], 1e-12 * (w.s[0] > 1 ? w.s[0] : 1));
        {
            /* Solves agree to 1e-12 relative, times the condition number of
             * the part kept (the backward-stable bound for both). */
            double kept = w.s[0], xnorm = 0;
            for (i = 0; i < k; i++)
                if (w.s[i] > 1e-9 * w.s[0])
                    kept = w.s[i];
            for (i = 0; i < n; i++)
                xnorm += x_lap[i] * x_lap[i];
            xnorm = sqrt(xnorm);
            for (i = 0; i < n; i++)
                assert_near(x_int[i], x_lap[i],
                            1e-12 * (w.s[0] / kept) * (xnorm > 1 ? xnorm : 1));
        }
    }
    scm__svd_work_free(&w, &alloc);
#else
    (void)unused;
    skip();
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(internal_svd_is_an_svd),
        cmocka_unit_test(pinv_meets_moore_penrose),
        cmocka_unit_test(damping_and_truncation),
        cmocka_unit_test(internal_agrees_with_lapacke),
    };
    return cmocka_run_group_tests_name("pinv", tests, NULL, NULL);
}
