/* diagram_layout.c: where a state-space diagram puts each symbol
 * (diagram_layout.h); no drawing, so scm-view and the web build share it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "diagram_layout.h"

void diagram_symbol_layout(const scm_complex *c, double (*p)[2])
{
    size_t n = scm_complex_symbol_count(c), i, j, k, s, axis, it;
    double *d = calloc(n * n, sizeof *d), *v = calloc(n, sizeof *v), *u = calloc(n, sizeof *u);
    double *axes = calloc(2 * n, sizeof *axes), lambda[2] = {0, 0};
    for (i = 0; i < n; i++)
        p[i][0] = p[i][1] = 0.5;
    if (d == NULL || v == NULL || u == NULL || axes == NULL || n < 2)
        goto done;
    for (i = 0; i < n * n; i++) /* graph distances: Floyd-Warshall (small) */
        d[i] = i % (n + 1) == 0 ? 0 : 1e9;
    for (s = 0; s < scm_complex_simplex_count(c); s++) {
        size_t size, a, b;
        const size_t *sym = scm_complex_simplex_symbols(c, s, &size);
        for (a = 0; a < size; a++)
            for (b = 0; b < size; b++)
                if (a != b)
                    d[sym[a] * n + sym[b]] = 1;
    }
    for (k = 0; k < n; k++)
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++)
                if (d[i * n + k] + d[k * n + j] < d[i * n + j])
                    d[i * n + j] = d[i * n + k] + d[k * n + j];
    for (i = 0; i < n * n; i++) /* unconnected parts: a little apart */
        d[i] = d[i] >= 1e9 ? (double)n : d[i];
    { /* B = -1/2 J D^2 J */
        double *row = calloc(n, sizeof *row), all = 0;
        if (row == NULL)
            goto done;
        for (i = 0; i < n; i++) {
            for (j = 0; j < n; j++)
                row[i] += d[i * n + j] * d[i * n + j] / (double)n;
            all += row[i] / (double)n;
        }
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++)
                d[i * n + j] = -0.5 * (d[i * n + j] * d[i * n + j] - row[i] - row[j] + all);
        free(row);
    }
    for (axis = 0; axis < 2; axis++) {
        for (i = 0; i < n; i++) /* a fixed, uneven start */
            v[i] = 1.0 + (double)((i * 7 + axis * 3) % 11) / 11.0 - (double)(i % 2);
        for (it = 0; it < 500; it++) {
            double norm = 0, dot = 0;
            for (i = 0; i < n; i++) {
                u[i] = 0;
                for (j = 0; j < n; j++)
                    u[i] += d[i * n + j] * v[j];
            }
            if (axis == 1) { /* deflate: orthogonal to the first axis */
                for (i = 0; i < n; i++)
                    dot += u[i] * axes[i];
                for (i = 0; i < n; i++)
                    u[i] -= dot * axes[i];
            }
            for (i = 0; i < n; i++)
                norm += u[i] * u[i];
            norm = sqrt(norm);
            if (norm < 1e-12)
                break;
            for (i = 0; i < n; i++)
                v[i] = u[i] / norm;
            lambda[axis] = norm;
        }
        for (i = 0; i < n; i++)
            axes[axis * n + i] = v[i];
    }
    for (i = 0; i < n; i++) {
        p[i][0] = axes[i] * sqrt(fmax(lambda[0], 0));
        p[i][1] = axes[n + i] * sqrt(fmax(lambda[1], 0));
    }
    for (i = 0; i < n; i++) /* symmetric symbols land together: set them apart */
        for (j = 0; j < i; j++)
            if (hypot(p[i][0] - p[j][0], p[i][1] - p[j][1]) < 0.05)
                p[i][1] += 0.35;
done:
    free(d);
    free(v);
    free(u);
    free(axes);
}

