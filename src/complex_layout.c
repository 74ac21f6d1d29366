/* complex_layout.c: where a state-space diagram draws each symbol
 * (scm_complex_layout in scm_complex.h). Classical multidimensional
 * scaling: the two leading eigenvectors of the double-centred squared
 * graph distances, by power iteration from fixed starts, so the result is
 * the same every run and, with only +, -, *, / and sqrt, on every target. */
#include <math.h>
#include <string.h>

#include "complex.h"

/* Graph distances from every symbol (symbols sharing a simplex are 1
 * apart), breadth first through the incidence lists; unreachable ones get
 * n, so that parts that do not touch sit a little apart. */
static void distances(const scm_complex *c, double *d, size_t *queue)
{
    size_t n = c->n_symbols, from, i;
    for (from = 0; from < n; from++) {
        double *row = d + from * n;
        size_t head = 0, tail = 0;
        for (i = 0; i < n; i++)
            row[i] = -1;
        row[from] = 0;
        queue[tail++] = from;
        while (head < tail) {
            size_t v = queue[head++], k;
            for (k = c->incidence_start[v]; k < c->incidence_start[v + 1]; k++) {
                size_t s = c->incidence[k], j;
                for (j = c->simplex_start[s]; j < c->simplex_start[s + 1]; j++) {
                    size_t w = c->simplex_symbols[j];
                    if (row[w] < 0) {
                        row[w] = row[v] + 1;
                        queue[tail++] = w;
                    }
                }
            }
        }
        for (i = 0; i < n; i++)
            if (row[i] < 0)
                row[i] = (double)n;
    }
}

/* d becomes B = -1/2 J D^2 J (J centres rows and columns). */
static void double_centre(double *d, double *row_mean, size_t n)
{
    double all = 0;
    size_t i, j;
    for (i = 0; i < n; i++) {
        row_mean[i] = 0;
        for (j = 0; j < n; j++)
            row_mean[i] += d[i * n + j] * d[i * n + j] / (double)n;
        all += row_mean[i] / (double)n;
    }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            d[i * n + j] = -0.5 * (d[i * n + j] * d[i * n + j] - row_mean[i] - row_mean[j] + all);
}

/* The leading eigenvector of b (orthogonal to `against` when given) into
 * axis; returns its eigenvalue. */
static double leading_axis(const double *b, size_t n, const double *against, double *axis,
                           double *u, int seed)
{
    double lambda = 0;
    size_t i, j, it;
    for (i = 0; i < n; i++) /* a fixed, uneven start */
        axis[i] = 1.0 + (double)((i * 7 + (size_t)seed * 3) % 11) / 11.0 - (double)(i % 2);
    for (it = 0; it < 500; it++) {
        double norm = 0, dot = 0;
        for (i = 0; i < n; i++) {
            u[i] = 0;
            for (j = 0; j < n; j++)
                u[i] += b[i * n + j] * axis[j];
        }
        if (against != NULL) { /* deflate */
            for (i = 0; i < n; i++)
                dot += u[i] * against[i];
            for (i = 0; i < n; i++)
                u[i] -= dot * against[i];
        }
        for (i = 0; i < n; i++)
            norm += u[i] * u[i];
        norm = sqrt(norm);
        if (norm < 1e-12)
            break;
        for (i = 0; i < n; i++)
            axis[i] = u[i] / norm;
        lambda = norm;
    }
    return lambda;
}

scm_status scm_complex_layout(const scm_complex *c, double *xy, size_t n, scm_error *err)
{
    static const char fn[] = "scm_complex_layout";
    size_t k, i, j;
    double *d, *axes, *u, lambda[2];
    size_t *queue;
    SCM__CHECK_PARAM(err, fn, c, "complex");
    SCM__CHECK_ARG(err, fn, xy);
    k = c->n_symbols;
    if (n != 2 * k)
        return scm__fail(err, SCM_ERR_SIZE, "%s: n is %zu, the complex has %zu symbols "
                         "(n must be %zu)", fn, n, k, 2 * k);
    if (k > SCM_MAX_LAYOUT_SYMBOLS)
        return scm__fail(err, SCM_ERR_LIMIT, "%s: %zu symbols, more than the limit %d", fn, k,
                         SCM_MAX_LAYOUT_SYMBOLS);
    if (k == 1) {
        xy[0] = xy[1] = 0.5;
        scm__ok(err);
        return SCM_OK;
    }
    d = scm__calloc(&c->alloc, k * k, sizeof *d);
    axes = scm__calloc(&c->alloc, 2 * k, sizeof *axes);
    u = scm__calloc(&c->alloc, k, sizeof *u);
    queue = scm__calloc(&c->alloc, k, sizeof *queue);
    if (d == NULL || axes == NULL || u == NULL || queue == NULL) {
        scm__free(&c->alloc, d);
        scm__free(&c->alloc, axes);
        scm__free(&c->alloc, u);
        scm__free(&c->alloc, queue);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    distances(c, d, queue);
    double_centre(d, u, k);
    lambda[0] = leading_axis(d, k, NULL, axes, u, 0);
    lambda[1] = leading_axis(d, k, axes, axes + k, u, 1);
    for (i = 0; i < k; i++) {
        xy[2 * i] = axes[i] * sqrt(fmax(lambda[0], 0));
        xy[2 * i + 1] = axes[k + i] * sqrt(fmax(lambda[1], 0));
    }
    for (i = 0; i < k; i++) /* symmetric symbols land together: set them apart */
        for (j = 0; j < i; j++) {
            double dx = xy[2 * i] - xy[2 * j], dy = xy[2 * i + 1] - xy[2 * j + 1];
            if (dx * dx + dy * dy < 0.0025)
                xy[2 * i + 1] += 0.35;
        }
    scm__free(&c->alloc, d);
    scm__free(&c->alloc, axes);
    scm__free(&c->alloc, u);
    scm__free(&c->alloc, queue);
    scm__ok(err);
    return SCM_OK;
}
