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

/* ---- room for the labels ------------------------------------------------ */

/* Hosts draw a symbol as a dot with its name below it, in a box of
 * SCM_LAYOUT_LABEL_HEIGHT by SCM_LAYOUT_LABEL_CHAR per character
 * (scm_complex.h); the layout moves symbols until no two boxes come nearer
 * than GAP, so that hosts which keep to their boxes never overlap labels. */
#define LABEL_H SCM_LAYOUT_LABEL_HEIGHT
#define BOX_H (1.5 * LABEL_H) /* the dot's quarter line above, the name below */
#define GAP (LABEL_H / 8)
#define PUSH (LABEL_H / 1000) /* beyond the overlap, so that rounding cannot keep one */
#define PASSES 100
#define GROWTHS 8

/* Half the box's width for a name: its characters (UTF-8 code points, at
 * least two, so the dot has room too). */
static double label_half_width(const char *name)
{
    size_t chars = 0;
    const unsigned char *p;
    for (p = (const unsigned char *)name; *p != '\0'; p++)
        if ((*p & 0xC0) != 0x80) /* not a continuation byte */
            chars++;
    return (double)(chars < 2 ? 2 : chars) * SCM_LAYOUT_LABEL_CHAR / 2;
}

/* How far boxes i and j overlap, GAP included, along x and y (either at
 * most 0: they do not). */
static int overlap(const double *xy, const double *hw, size_t i, size_t j, double *ox,
                   double *oy)
{
    *ox = hw[i] + hw[j] + GAP - fabs(xy[2 * i] - xy[2 * j]);
    *oy = BOX_H + GAP - fabs(xy[2 * i + 1] - xy[2 * j + 1]);
    return *ox > 0 && *oy > 0;
}

/* One sweep over every pair: each overlapping pair is pushed apart, half
 * each, along the axis where it overlaps less for the boxes' size there (so
 * a chain of long names stretches along itself instead of zigzagging;
 * coinciding symbols stack, i, the later, below). Returns the pairs that
 * overlapped. */
static size_t push_apart(double *xy, const double *hw, size_t k)
{
    size_t i, j, found = 0;
    for (i = 1; i < k; i++)
        for (j = 0; j < i; j++) {
            double ox, oy;
            int a;
            if (!overlap(xy, hw, i, j, &ox, &oy))
                continue;
            found++;
            a = ox / (hw[i] + hw[j] + GAP) < oy / (BOX_H + GAP) ? 0 : 1;
            {
                double by = (a == 0 ? ox : oy) / 2 + PUSH;
                double side = xy[2 * i + a] < xy[2 * j + a] ? -1 : 1;
                xy[2 * i + a] += side * by;
                xy[2 * j + a] -= side * by;
            }
        }
    return found;
}

/* The last resort, never needed by the complexes tried: rows of boxes in
 * symbol order, which cannot overlap. */
static void grid(double *xy, const double *hw, size_t k)
{
    size_t cols = 1, i;
    double wide = 0;
    while (cols * cols < k)
        cols++;
    for (i = 0; i < k; i++)
        wide = fmax(wide, 2 * hw[i]);
    for (i = 0; i < k; i++) {
        xy[2 * i] = ((double)(i % cols) - (double)(cols - 1) / 2) * (wide + 2 * GAP);
        xy[2 * i + 1] = ((double)(i / cols) - (double)((k - 1) / cols) / 2) * (BOX_H + 2 * GAP);
    }
}

/* Moves the symbols until no two label boxes overlap: sweeps of pushes;
 * should they not settle (a crowd), the drawing grows about its middle by
 * half and they start again; and last, the grid. Deterministic: +, -, *,
 * / and fabs only. */
static void spread_labels(double *xy, const double *hw, size_t k)
{
    size_t pass, growth, i;
    double mid[2] = {0, 0};
    for (i = 0; i < k; i++) {
        mid[0] += xy[2 * i] / (double)k;
        mid[1] += xy[2 * i + 1] / (double)k;
    }
    for (growth = 0; growth < GROWTHS; growth++) {
        for (pass = 0; pass < PASSES; pass++)
            if (push_apart(xy, hw, k) == 0)
                return;
        for (i = 0; i < 2 * k; i++)
            xy[i] = mid[i % 2] + 1.5 * (xy[i] - mid[i % 2]);
    }
    if (push_apart(xy, hw, k) != 0)
        grid(xy, hw, k);
}

scm_status scm_complex_layout(const scm_complex *c, double *xy, size_t n, scm_error *err)
{
    static const char fn[] = "scm_complex_layout";
    size_t k, i;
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
    for (i = 0; i < k; i++)
        u[i] = label_half_width(c->symbol_names[i]);
    spread_labels(xy, u, k);
    scm__free(&c->alloc, d);
    scm__free(&c->alloc, axes);
    scm__free(&c->alloc, u);
    scm__free(&c->alloc, queue);
    scm__ok(err);
    return SCM_OK;
}
