/* bench_svd: the internal one-sided Jacobi SVD against LAPACKE's dgesvd on
 * the shapes tugging produces (m tugged rows x n zone weights), as a ratio
 * internal / LAPACKE measured in this run. SCM_SVD_AUTO picks the internal
 * SVD where this shows it faster (min(m, n) <= SCM__SVD_SMALL). */
#include <stdio.h>

#include "os.h"
#include "pinv.h"

#if SCM_HAS_LAPACKE
static double per_call(scm__svd_work *w, int backend, size_t m, size_t n, const double *a)
{
    size_t reps = 20000, i;
    double t0 = clock_now();
    for (i = 0; i < reps; i++)
        scm__svd(w, backend, m, n, a);
    return (clock_now() - t0) / (double)reps;
}
#endif

int main(void)
{
#if SCM_HAS_LAPACKE
    static const size_t rows[] = {1, 2, 3, 4, 6, 8, 12};
    static const size_t cols[] = {2, 4, 6, 9, 12, 16, 24};
    scm__svd_work w;
    scm_allocator alloc;
    double a[24 * 24];
    size_t i, j, k;
    scm__allocator_init(&alloc, NULL, "bench", NULL);
    scm__svd_work_init(&w, &alloc, 24, 24, NULL);
    for (i = 0; i < 24 * 24; i++)
        a[i] = (double)((i * 7919) % 101) / 50.0 - 1.0;
    printf("internal / LAPACKE time per SVD (below 1: internal faster)\n%6s", "m \\ n");
    for (j = 0; j < sizeof cols / sizeof cols[0]; j++)
        printf(" %6zu", cols[j]);
    printf("\n");
    for (k = 0; k < sizeof rows / sizeof rows[0]; k++) {
        printf("%6zu", rows[k]);
        for (j = 0; j < sizeof cols / sizeof cols[0]; j++) {
            double ti = per_call(&w, SCM__SVD_INTERNAL, rows[k], cols[j], a);
            double tl = per_call(&w, SCM__SVD_LAPACKE, rows[k], cols[j], a);
            printf(" %6.2f", ti / tl);
        }
        printf("\n");
    }
    scm__svd_work_free(&w, &alloc);
#else
    printf("bench_svd: built without LAPACKE, nothing to compare\n");
#endif
    return 0;
}
