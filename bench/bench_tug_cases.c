/* bench_tug_cases: the tug cases that scripts/bench sets against a numpy
 * implementation of appendix A.1 (bench/reference.py tug), built the same
 * way on both sides:
 *
 *   triangle   one factor, one triangle, P = 2
 *   s1xs2      the paper's S1 x S2 (figure 3), P = 2
 *   ring8xch5  a ring of 8 x a chain of 5 (the trapeze guy's), P = 16
 *   12factors  12 edges (4096 corners in the zone), P = 16
 *
 * Vertex v (factor 0's symbol the slowest digit) has parameters 0 and 1 at
 * sum_i r_i (cos a_i, sin a_i), a_i = 2 pi s_i / n_i + 0.3 i, r_i = 1/(i+1)
 * for its symbols s_i, and parameter p >= 2 at (v p) mod 7. Each call
 * starts from the same interior state and tugs parameters 0 and 1 to a goal
 * a little way off inside the zone, alternately two goals. Prints per case
 * its name, ns a call (best of 5) and the larger final residual; with a
 * case's name as argument, only that case (for profiling).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm.h>

#include "os.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define MAX_K 12

typedef struct tcase {
    const char *name;
    size_t k, P;
    size_t n_symbols[MAX_K];
    const char *simplices[MAX_K]; /* "0 1 2|2 3" */
} tcase;

static const tcase cases[] = {
    {"triangle", 1, 2, {3}, {"0 1 2"}},
    {"s1xs2", 2, 2, {4, 3}, {"0 1 2|2 3", "0 1|1 2"}},
    {"ring8xch5", 2, 16, {8, 5}, {"0 1|1 2|2 3|3 4|4 5|5 6|6 7|7 0", "0 1|1 2|2 3|3 4"}},
    {"12factors", 12, 16, {2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2},
     {"0 1", "0 1", "0 1", "0 1", "0 1", "0 1", "0 1", "0 1", "0 1", "0 1", "0 1", "0 1"}},
};

static scm_complex *complex_of(size_t n, const char *text)
{
    char names[64][8];
    const char *ptrs[64];
    size_t sizes[64], syms[256], n_simplices = 0, n_syms = 0, i;
    const char *c = text;
    scm_complex *out = NULL;
    for (i = 0; i < n; i++) {
        snprintf(names[i], sizeof names[i], "s%zu", i);
        ptrs[i] = names[i];
    }
    sizes[0] = 0;
    while (*c) {
        char *end;
        syms[n_syms++] = strtoul(c, &end, 10);
        sizes[n_simplices]++;
        c = end;
        while (*c == ' ')
            c++;
        if (*c == '|') {
            sizes[++n_simplices] = 0;
            c++;
        }
    }
    scm_complex_create(NULL, n, ptrs, n_simplices + 1, sizes, syms, &out, NULL);
    return out;
}

static double run(const tcase *tc, double *worst)
{
    scm_complex *cx[MAX_K];
    char pnames[16][8];
    const char *pptrs[16];
    scm_space *sp = NULL;
    scm_model *m = NULL;
    scm_state *start = NULL, *s = NULL;
    scm_tugger *tg = NULL;
    scm_tug_options opts = scm_tug_default_options();
    static const size_t xy[] = {0, 1};
    double *configs, at[16], goals[2][2], best = 1e300;
    size_t i, v, V, p, rep, call, calls;
    for (i = 0; i < tc->k; i++)
        cx[i] = complex_of(tc->n_symbols[i], tc->simplices[i]);
    for (p = 0; p < tc->P; p++) {
        snprintf(pnames[p], sizeof pnames[p], "p%zu", p);
        pptrs[p] = pnames[p];
    }
    scm_space_create(NULL, tc->k, cx, NULL, &sp, NULL);
    scm_model_create(NULL, sp, tc->P, pptrs, &m, NULL);
    V = scm_space_vertex_count(sp);
    configs = calloc(V * tc->P, sizeof(double));
    for (v = 0; v < V; v++) {
        size_t rest = v;
        for (i = tc->k; i-- > 0;) { /* factor k-1 is the fastest digit */
            size_t sym = rest % tc->n_symbols[i];
            double a = 2 * M_PI * (double)sym / (double)tc->n_symbols[i] + 0.3 * (double)i;
            rest /= tc->n_symbols[i];
            configs[v * tc->P] += cos(a) / (double)(i + 1);
            configs[v * tc->P + 1] += sin(a) / (double)(i + 1);
        }
        for (p = 2; p < tc->P; p++)
            configs[v * tc->P + p] = (double)((v * p) % 7);
    }
    scm_model_set_vertices(m, configs, V * tc->P, NULL);
    scm_state_create(NULL, sp, &start, NULL);
    scm_state_create(NULL, sp, &s, NULL);
    for (i = 0; i < tc->k; i++) { /* simplex 0, weights 0.4, 0.3, 0.3 or 0.5, 0.5 */
        const double w3[] = {0.4, 0.3, 0.3}, w2[] = {0.5, 0.5};
        size_t size = scm_complex_simplex_size(cx[i], 0);
        scm_state_set_factor(start, i, 0, size == 3 ? w3 : w2, size, NULL);
    }
    scm_model_eval(m, start, at, tc->P, NULL);
    goals[0][0] = at[0] + 0.02, goals[0][1] = at[1] + 0.01;
    goals[1][0] = at[0] - 0.01, goals[1][1] = at[1] - 0.02;
    scm_tugger_create(NULL, sp, 2, &tg, NULL);
    opts.tolerance = 1e-12;
    calls = tc->k > 4 ? 200 : 4000;
    *worst = 0;
    for (rep = 0; rep < 5; rep++) {
        double t0 = clock_now();
        for (call = 0; call < calls; call++) {
            scm_tug_report r = scm_tug_report_init();
            scm_state_copy(s, start, NULL);
            scm_tugger_tug_params(tg, s, m, xy, 2, goals[call % 2], NULL, &opts, &r, NULL);
            if (r.residual_after > *worst)
                *worst = r.residual_after;
        }
        t0 = (clock_now() - t0) / (double)calls;
        best = t0 < best ? t0 : best;
    }
    scm_tugger_destroy(tg);
    scm_state_destroy(s);
    scm_state_destroy(start);
    scm_model_destroy(m);
    scm_space_destroy(sp);
    for (i = 0; i < tc->k; i++)
        scm_complex_destroy(cx[i]);
    free(configs);
    return best;
}

int main(int argc, char **argv)
{
    size_t c;
    double worst;
    run(&cases[0], &worst); /* warm-up: caches and clock frequency */
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double t;
        if (argc > 1 && strcmp(argv[1], cases[c].name) != 0)
            continue; /* one case, for profiling */
        t = run(&cases[c], &worst);
        printf("%s %.1f %.1e\n", cases[c].name, t * 1e9, worst);
    }
    return 0;
}
