/* bench_drive: driving (scm_model_eval) against a STREAM triad over the same
 * bytes, measured in this process, one after the other.
 *
 * The model: k factors (1 to 4), each an edge {a, b}, so that the state's
 * zone has 2^k corners, all with weight > 0 (the state is inside the zone);
 * P parameters from 10^2 to 10^6. An evaluation reads the corners' P values
 * each and writes P: (2^k + 1) P doubles. The triad a[i] = b[i] + s c[i]
 * over arrays of the same total size moves the same bytes; the ratio of the
 * two bandwidths says how close evaluation comes to what the memory system
 * gives (1.0: as fast as the triad). Prints one line per case:
 *   k P eval_ns triad_ns bandwidth_ratio
 * which scripts/bench joins with numpy's times (bench/reference.py).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm.h>

#include "internal.h" /* SCM__VECTOR_CLONES only */
#include "os.h"

static volatile double sink;

/* Best of `repeats` timings of `reps` calls each: seconds per call. */
#define BEST_OF(repeats, reps, body, result)                                      \
    do {                                                                          \
        size_t rep_, r_;                                                          \
        double best_ = 1e300;                                                     \
        for (rep_ = 0; rep_ < (repeats); rep_++) {                                \
            double t0_ = clock_now();                                             \
            for (r_ = 0; r_ < (reps); r_++) {                                     \
                body;                                                             \
            }                                                                     \
            t0_ = (clock_now() - t0_) / (double)(reps);                           \
            best_ = t0_ < best_ ? t0_ : best_;                                    \
        }                                                                         \
        (result) = best_;                                                         \
    } while (0)

/* The triad gets the vector width the library's kernels get (AVX2 where
 * the processor has it), so that the ratio compares like with like. */
SCM__VECTOR_CLONES
static void triad(double *restrict a, const double *restrict b, const double *restrict c,
                  size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        a[i] = b[i] + 3.0 * c[i];
}

static int run(size_t k, size_t P)
{
    scm_complex *edge = NULL, *factors[4];
    scm_space *sp = NULL;
    scm_model *m = NULL;
    scm_state *s = NULL;
    const char *names[] = {"a", "b"}, *fnames[] = {"f0", "f1", "f2", "f3"};
    const size_t sizes[] = {2}, syms[] = {0, 1};
    char (*pn)[24] = malloc(P * sizeof *pn);
    const char **pnames = malloc(P * sizeof *pnames);
    size_t i, V, corners = (size_t)1 << k, n_triad, reps;
    double *configs, *out, *a, *b, *c, t_eval, t_triad, bytes;
    for (i = 0; i < P; i++) {
        snprintf(pn[i], sizeof pn[i], "p%zu", i);
        pnames[i] = pn[i];
    }
    if (scm_complex_create(NULL, 2, names, 1, sizes, syms, &edge, NULL) != SCM_OK)
        return 1;
    for (i = 0; i < k; i++)
        factors[i] = edge;
    if (scm_space_create(NULL, k, factors, fnames, &sp, NULL) != SCM_OK ||
        scm_model_create(NULL, sp, P, pnames, &m, NULL) != SCM_OK ||
        scm_state_create(NULL, sp, &s, NULL) != SCM_OK)
        return 1;
    V = scm_space_vertex_count(sp);
    configs = malloc(V * P * sizeof(double));
    out = malloc(P * sizeof(double));
    for (i = 0; i < V * P; i++)
        configs[i] = (double)(i % 101) * 0.5;
    if (scm_model_set_vertices(m, configs, V * P, NULL) != SCM_OK)
        return 1;
    for (i = 0; i < k; i++) {
        const double w[] = {0.3 + 0.1 * (double)i, 0.7 - 0.1 * (double)i};
        scm_state_set_factor_weights(s, i, w, 2, NULL);
    }
    /* The triad over the same bytes: 3 arrays of n_triad doubles. */
    n_triad = (corners + 1) * P / 3;
    a = calloc(n_triad, sizeof(double));
    b = calloc(n_triad, sizeof(double));
    c = calloc(n_triad, sizeof(double));
    for (i = 0; i < n_triad; i++)
        b[i] = c[i] = (double)i;
    bytes = (double)((corners + 1) * P) * sizeof(double);
    reps = (size_t)(2e8 / bytes) + 1;
    BEST_OF(5, reps, (scm_model_eval(m, s, out, P, NULL), sink += out[r_ % P]), t_eval);
    BEST_OF(5, reps, (triad(a, b, c, n_triad), sink += a[r_ % n_triad]), t_triad);
    printf("%zu %zu %.1f %.1f %.3f\n", k, P, t_eval * 1e9, t_triad * 1e9, t_triad / t_eval);
    fflush(stdout);
    free(a);
    free(b);
    free(c);
    free(configs);
    free(out);
    free(pn);
    free(pnames);
    scm_state_destroy(s);
    scm_model_destroy(m);
    scm_space_destroy(sp);
    scm_complex_destroy(edge);
    return 0;
}

int main(int argc, char **argv)
{
    size_t k, e, max_exp = argc > 1 ? (size_t)atoi(argv[1]) : 6;
    for (k = 1; k <= 4; k++)
        for (e = 2; e <= max_exp; e++) {
            size_t P = 1, i;
            for (i = 0; i < e; i++)
                P *= 10;
            if (run(k, P) != 0) {
                fprintf(stderr, "bench_drive: building the model failed (k %zu, P %zu)\n", k,
                        P);
                return 1;
            }
        }
    return 0;
}
