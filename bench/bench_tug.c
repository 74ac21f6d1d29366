/* bench_tug: the cost of a tug call, measured against a reference in the
 * same run.
 *
 * 1. Complex size: a ring of N symbols on a circle with 16 parameters, two
 *    of them tugged by small drags along the ring. The time per call is
 *    printed for growing N as a ratio to N = 8: it should stay near 1,
 *    since a call costs what the current zone costs, not the complex.
 * 2. Parameter count: the same ring of 8 with P = 16 to 16384 parameters,
 *    two tugged: the ratio to P = 16 should stay near 1 too.
 * 3. SVD backend: the same drags on a 3 x 3 x 3 grid of chains with the
 *    internal Jacobi SVD and with LAPACKE, as a ratio internal / LAPACKE.
 * 4. Restarts: drags on the grid to goals out of reach (every call stops
 *    at a local optimum, and then restarts), at the default max_restarts
 *    as a ratio to the same drags with restarts off.
 * 5. Many factors: a 12-factor model, every corner of its zone weighted.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <scm/scm.h>

#include "os.h"

#define P 16
#define P_MAX 16384
#define DEFAULT_RESTARTS (scm_tug_default_options().max_restarts)

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static scm_complex *cycle_or_chain(size_t n, int closed)
{
    char (*names)[24] = calloc(n, sizeof *names);
    const char **ptrs = calloc(n, sizeof *ptrs);
    size_t edges = closed ? n : n - 1;
    size_t *sizes = calloc(edges, sizeof *sizes), *syms = calloc(2 * edges, sizeof *syms);
    size_t i;
    scm_complex *c = NULL;
    for (i = 0; i < n; i++) {
        snprintf(names[i], sizeof names[i], "s%zu", i);
        ptrs[i] = names[i];
    }
    for (i = 0; i < edges; i++) {
        sizes[i] = 2;
        syms[2 * i] = i;
        syms[2 * i + 1] = (i + 1) % n;
    }
    scm_complex_create(NULL, n, ptrs, edges, sizes, syms, &c, NULL);
    free(names);
    free(ptrs);
    free(sizes);
    free(syms);
    return c;
}

static const char *const *param_names(void)
{
    static char buf[P_MAX][8];
    static const char *ptrs[P_MAX];
    size_t i;
    for (i = 0; i < P_MAX; i++) {
        snprintf(buf[i], sizeof buf[i], "p%zu", i);
        ptrs[i] = buf[i];
    }
    return ptrs;
}

/* Seconds per call of `calls` drags of the point (params 0, 1) between two
 * image points a quarter edge either side of vertex 0's image. */
static double time_drags(scm_tugger *t, scm_state *s, const scm_model *m,
                         const double *a, const double *b, size_t calls,
                         scm_svd_backend svd, size_t max_restarts)
{
    static const size_t xy[] = {0, 1};
    scm_tug_options opts = scm_tug_default_options();
    size_t i;
    double t0;
    opts.svd = svd;
    opts.max_restarts = max_restarts;
    t0 = clock_now();
    for (i = 0; i < calls; i++)
        scm_tugger_tug_params(t, s, m, xy, 2, (i % 2) ? a : b, NULL, &opts, NULL, NULL);
    return (clock_now() - t0) / (double)calls;
}

static double ring_call_time(size_t n, size_t P_)
{
    scm_complex *c = cycle_or_chain(n, 1);
    scm_space *sp = NULL;
    scm_model *m = NULL;
    scm_state *s = NULL;
    scm_tugger *t = NULL;
    double *configs = calloc(n * P_, sizeof(double)), a[2], b[2], per_call;
    size_t i, p;
    scm_space_create(NULL, 1, &c, NULL, &sp, NULL);
    scm_model_create(NULL, sp, P_, param_names(), &m, NULL);
    for (i = 0; i < n; i++) {
        configs[i * P_] = cos(2 * M_PI * (double)i / (double)n);
        configs[i * P_ + 1] = sin(2 * M_PI * (double)i / (double)n);
        for (p = 2; p < P_; p++)
            configs[i * P_ + p] = (double)((i * p) % 7);
    }
    scm_model_set_vertices(m, configs, n * P_, NULL);
    scm_state_create(NULL, sp, &s, NULL);
    scm_tugger_create(NULL, sp, 2, &t, NULL);
    /* A quarter edge along the ring either way from vertex 0. */
    a[0] = 0.75 * configs[0] + 0.25 * configs[P_];
    a[1] = 0.75 * configs[1] + 0.25 * configs[P_ + 1];
    b[0] = 0.75 * configs[0] + 0.25 * configs[(n - 1) * P_];
    b[1] = 0.75 * configs[1] + 0.25 * configs[(n - 1) * P_ + 1];
    per_call = time_drags(t, s, m, a, b, 20000, SCM_SVD_AUTO, DEFAULT_RESTARTS);
    scm_tugger_destroy(t);
    scm_state_destroy(s);
    scm_model_destroy(m);
    scm_space_destroy(sp);
    scm_complex_destroy(c);
    free(configs);
    return per_call;
}

static void backends(void)
{
    scm_complex *f[3];
    scm_space *sp = NULL;
    scm_model *m = NULL;
    scm_state *s = NULL;
    scm_tugger *t = NULL;
    double configs[27 * P], a[2] = {0.6, 0.7}, b[2] = {1.4, 1.2}, t_int, t_lap;
    size_t i, p;
    for (i = 0; i < 3; i++)
        f[i] = cycle_or_chain(3, 0);
    scm_space_create(NULL, 3, f, NULL, &sp, NULL);
    scm_model_create(NULL, sp, P, param_names(), &m, NULL);
    for (i = 0; i < 27; i++) {
        size_t x = i / 9, y = (i / 3) % 3, z = i % 3;
        configs[i * P] = (double)x + 0.3 * (double)z;
        configs[i * P + 1] = (double)y + 0.2 * (double)(x * z);
        for (p = 2; p < P; p++)
            configs[i * P + p] = (double)((i + p) % 5);
    }
    scm_model_set_vertices(m, configs, 27 * P, NULL);
    scm_state_create(NULL, sp, &s, NULL);
    scm_tugger_create(NULL, sp, 2, &t, NULL);
    t_int = time_drags(t, s, m, a, b, 20000, SCM_SVD_INTERNAL, DEFAULT_RESTARTS);
    if (SCM_HAS_LAPACKE) {
        t_lap = time_drags(t, s, m, a, b, 20000, SCM_SVD_LAPACKE, DEFAULT_RESTARTS);
        printf("3x3x3 grid: internal SVD %.0f ns/call, LAPACKE %.0f ns/call, "
               "internal / LAPACKE = %.2f\n", t_int * 1e9, t_lap * 1e9, t_int / t_lap);
    } else {
        printf("3x3x3 grid: internal SVD %.0f ns/call (no LAPACKE in this build)\n",
               t_int * 1e9);
    }
    {
        double far_a[2] = {-3.0, 5.0}, far_b[2] = {6.0, -2.0}, t_off, t_on;
        size_t restarts = DEFAULT_RESTARTS;
        t_off = time_drags(t, s, m, far_a, far_b, 5000, SCM_SVD_AUTO, 0);
        t_on = time_drags(t, s, m, far_a, far_b, 5000, SCM_SVD_AUTO, restarts);
        printf("3x3x3 grid, goals out of reach: %.0f ns/call without restarts, %.0f with "
               "up to %zu, ratio %.2f\n", t_off * 1e9, t_on * 1e9, restarts, t_on / t_off);
    }
    scm_tugger_destroy(t);
    scm_state_destroy(s);
    scm_model_destroy(m);
    scm_space_destroy(sp);
    for (i = 0; i < 3; i++)
        scm_complex_destroy(f[i]);
}

/* 5. Many factors: 12 edges {a, b}, P = 16; factor i moves the point by
 * (cos, sin) of 30 i degrees, so the 4096 corners of the one zone all
 * matter. Drags between two goals near the centre state's image. */
static double many_factors_call_time(void)
{
    enum { K = 12 };
    scm_complex *edge = cycle_or_chain(2, 0), *f[K];
    scm_space *sp = NULL;
    scm_model *m = NULL;
    scm_state *s = NULL;
    scm_tugger *t = NULL;
    size_t i, v, V, p;
    double *configs, a[2], b[2], per_call;
    for (i = 0; i < K; i++)
        f[i] = edge;
    scm_space_create(NULL, K, f, NULL, &sp, NULL);
    scm_model_create(NULL, sp, P, param_names(), &m, NULL);
    V = scm_space_vertex_count(sp);
    configs = calloc(V * P, sizeof(double));
    for (v = 0; v < V; v++) {
        for (i = 0; i < K; i++)
            if ((v >> (K - 1 - i)) & 1) {
                configs[v * P] += cos(M_PI * (double)i / 6);
                configs[v * P + 1] += sin(M_PI * (double)i / 6);
            }
        for (p = 2; p < P; p++)
            configs[v * P + p] = (double)((v * p) % 7);
    }
    scm_model_set_vertices(m, configs, V * P, NULL);
    scm_state_create(NULL, sp, &s, NULL);
    for (i = 0; i < K; i++) {
        const double half[] = {0.5, 0.5};
        scm_state_set_factor_weights(s, i, half, 2, NULL);
    }
    scm_tugger_create(NULL, sp, 2, &t, NULL);
    {
        double at[P];
        scm_model_eval(m, s, at, P, NULL);
        a[0] = at[0] + 0.3, a[1] = at[1] + 0.1;
        b[0] = at[0] - 0.2, b[1] = at[1] - 0.3;
    }
    per_call = time_drags(t, s, m, a, b, 2000, SCM_SVD_AUTO, DEFAULT_RESTARTS);
    scm_tugger_destroy(t);
    scm_state_destroy(s);
    scm_model_destroy(m);
    scm_space_destroy(sp);
    scm_complex_destroy(edge);
    free(configs);
    return per_call;
}

int main(void)
{
    static const size_t sizes[] = {8, 80, 800, 8000};
    double base = 0.0;
    size_t k;
    static const size_t params[] = {16, 256, 4096, P_MAX};
    ring_call_time(8, P); /* warm-up: caches and clock frequency */
    printf("%8s %12s %14s\n", "ring N", "ns/call", "ratio to N=8");
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        double per_call = ring_call_time(sizes[k], P);
        if (k == 0)
            base = per_call;
        printf("%8zu %12.0f %14.2f\n", sizes[k], per_call * 1e9, per_call / base);
    }
    printf("%8s %12s %14s\n", "P", "ns/call", "ratio to P=16");
    for (k = 0; k < sizeof params / sizeof params[0]; k++) {
        double per_call = ring_call_time(8, params[k]);
        if (k == 0)
            base = per_call;
        printf("%8zu %12.0f %14.2f\n", params[k], per_call * 1e9, per_call / base);
    }
    backends();
    printf("12 factors (4096 corners), 2 tugged of P = 16: %.0f ns/call\n",
           many_factors_call_time() * 1e9);
    return 0;
}
