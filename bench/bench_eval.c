/* bench_eval: cost of scm_model_eval against a brute-force reference.
 *
 * The model is a chain of N symbols crossed with a triangle, P = 16
 * parameters. The library walks only the current zone's 2 x 3 corners; the
 * reference sums lambda(v) x[v] over every vertex of the space, as the
 * paper's formula is written. Both run in this process, one after the other,
 * and the program prints their ratio for growing N: the library's time per
 * call should stay flat while the reference grows with N.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm.h>

#include "os.h"

#define P 16

static scm_complex *chain(size_t n)
{
    char (*names)[24] = calloc(n, sizeof *names);
    const char **ptrs = calloc(n, sizeof *ptrs);
    size_t *sizes = calloc(n - 1, sizeof *sizes), *syms = calloc(2 * (n - 1), sizeof *syms);
    size_t i;
    scm_complex *c = NULL;
    for (i = 0; i < n; i++) {
        snprintf(names[i], sizeof names[i], "c%zu", i);
        ptrs[i] = names[i];
    }
    for (i = 0; i + 1 < n; i++) {
        sizes[i] = 2;
        syms[2 * i] = i;
        syms[2 * i + 1] = i + 1;
    }
    scm_complex_create(NULL, n, ptrs, n - 1, sizes, syms, &c, NULL);
    free(names);
    free(ptrs);
    free(sizes);
    free(syms);
    return c;
}

/* The reference: every vertex, dense weights. */
static void brute(const scm_space *sp, const double *configs, const double *dense,
                  double *out)
{
    size_t v, p, n0 = scm_complex_symbol_count(scm_space_factor(sp, 0));
    size_t n1 = scm_complex_symbol_count(scm_space_factor(sp, 1));
    memset(out, 0, P * sizeof(double));
    for (v = 0; v < n0 * n1; v++) {
        double w = dense[v / n1] * dense[n0 + v % n1];
        for (p = 0; p < P; p++)
            out[p] += w * configs[v * P + p];
    }
}

int main(void)
{
    static const size_t sizes[] = {10, 100, 1000, 10000};
    const char *tri_names[] = {"a", "b", "c"};
    const size_t tri_size = 3, tri_syms[] = {0, 1, 2};
    char pn[P][8];
    const char *pnames[P];
    size_t k, i;
    volatile double sink = 0;
    for (i = 0; i < P; i++) {
        snprintf(pn[i], sizeof pn[i], "p%zu", i);
        pnames[i] = pn[i];
    }
    printf("%8s %14s %14s %10s\n", "chain N", "libscm ns/call", "brute ns/call", "ratio");
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        scm_complex *f[2] = {chain(sizes[k]), NULL};
        scm_space *sp = NULL;
        scm_model *m = NULL;
        scm_state *s = NULL;
        size_t V, n, reps_lib = 200000, reps_ref, r;
        double *configs, *dense, out[P], t0, t_lib, t_ref;
        scm_complex_create(NULL, 3, tri_names, 1, &tri_size, tri_syms, &f[1], NULL);
        scm_space_create(NULL, 2, f, NULL, &sp, NULL);
        scm_model_create(NULL, sp, P, pnames, &m, NULL);
        V = scm_space_vertex_count(sp);
        configs = malloc(V * P * sizeof(double));
        for (i = 0; i < V * P; i++)
            configs[i] = (double)(i % 97);
        scm_model_set_vertices(m, configs, V * P, NULL);
        scm_state_create(NULL, sp, &s, NULL);
        n = scm_space_symbol_count(sp);
        dense = calloc(n, sizeof(double));
        dense[sizes[k] / 2] = 0.3; /* mid-chain, inside the triangle */
        dense[sizes[k] / 2 + 1] = 0.7;
        dense[sizes[k]] = 0.2;
        dense[sizes[k] + 1] = 0.5;
        dense[sizes[k] + 2] = 0.3;
        scm_state_set_weights(s, dense, n, NULL);

        t0 = clock_now();
        for (r = 0; r < reps_lib; r++) {
            scm_model_eval(m, s, out, P, NULL);
            sink += out[r % P];
        }
        t_lib = (clock_now() - t0) / (double)reps_lib;
        reps_ref = 2000000 / V + 1;
        t0 = clock_now();
        for (r = 0; r < reps_ref; r++) {
            brute(sp, configs, dense, out);
            sink += out[r % P];
        }
        t_ref = (clock_now() - t0) / (double)reps_ref;
        printf("%8zu %14.1f %14.1f %9.1fx\n", sizes[k], t_lib * 1e9, t_ref * 1e9,
               t_ref / t_lib);
        free(configs);
        free(dense);
        scm_state_destroy(s);
        scm_model_destroy(m);
        scm_space_destroy(sp);
        scm_complex_destroy(f[0]);
        scm_complex_destroy(f[1]);
    }
    return sink == 42.0; /* keeps the loops from being optimised away */
}
