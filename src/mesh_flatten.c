/* mesh_flatten.c: paths to polylines, and dash patterns on polylines.
 *
 * A cubic is cut into n equal parameter steps, n from Wang's formula
 * (Wang 1984; Filip, Magedson and Markot, "Surface algorithms using bounds
 * on derivatives", 1986): the chord of a curve B over a parameter step h
 * stays within h^2/8 max|B''| of it, and for a cubic |B''| <= 6 max(|P0 -
 * 2 P1 + P2|, |P1 - 2 P2 + P3|) = 6 M, so n >= sqrt(0.75 M / tolerance)
 * steps keep every point of the curve within tolerance of the polyline.
 * Uniform steps within a curve, a count per curve from its own control
 * polygon: flat curves get one segment, tight ones many. */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "mesh.h"

void scm__polyline_clear(scm__polyline *p)
{
    p->n_points = 0;
    p->n_sub = 0;
    p->sub_begin = 0;
}

void scm__polyline_free(scm__polyline *p)
{
    scm__free(p->alloc, p->xy);
    scm__free(p->alloc, p->ends);
    scm__free(p->alloc, p->closed);
    p->xy = NULL;
    p->ends = NULL;
    p->closed = NULL;
    p->n_points = p->cap_points = p->n_sub = p->cap_ends = p->cap_closed = 0;
}

static size_t sub_start(const scm__polyline *p, size_t i)
{
    return i == 0 ? 0 : p->ends[i - 1];
}

/* Appends (x, y) to the last subpath, unless it repeats its last point
 * (strokes need distinct consecutive points; a subpath of one point is a
 * dot). */
static int push_point(scm__polyline *p, double x, double y)
{
    size_t n = p->n_points;
    if (n > p->sub_begin && p->last[0] == x && p->last[1] == y)
        return 1;
    if (!p->fixed && !scm__grow(p->alloc, (void **)&p->xy, &p->cap_points, n, 2 * sizeof(double)))
        return 0;
    if (n < p->cap_points) {
        p->xy[2 * n] = x;
        p->xy[2 * n + 1] = y;
    }
    p->last[0] = x;
    p->last[1] = y;
    p->n_points = n + 1;
    if (p->n_sub - 1 < p->cap_ends)
        p->ends[p->n_sub - 1] = p->n_points;
    return 1;
}

/* Starts a subpath at (x, y). */
static int begin_subpath(scm__polyline *p, double x, double y)
{
    if (!p->fixed &&
        (!scm__grow(p->alloc, (void **)&p->ends, &p->cap_ends, p->n_sub, sizeof(size_t)) ||
         !scm__grow(p->alloc, (void **)&p->closed, &p->cap_closed, p->n_sub, 1)))
        return 0;
    if (p->n_sub < p->cap_ends) {
        p->ends[p->n_sub] = p->n_points;
        if (p->closed != NULL)
            p->closed[p->n_sub] = 0;
    }
    p->n_sub++;
    p->sub_begin = p->n_points;
    return push_point(p, x, y);
}

static void close_subpath(scm__polyline *p)
{
    if (p->n_sub - 1 < p->cap_ends && p->closed != NULL)
        p->closed[p->n_sub - 1] = 1;
}

/* Segments for the cubic from (x0, y0) through c[0..5] (Wang's bound). */
static size_t curve_segments(double x0, double y0, const double *c, double tolerance,
                             size_t *n_limited)
{
    double ax = x0 - 2 * c[0] + c[2], ay = y0 - 2 * c[1] + c[3];
    double bx = c[0] - 2 * c[2] + c[4], by = c[1] - 2 * c[3] + c[5];
    double m = fmax(sqrt(ax * ax + ay * ay), sqrt(bx * bx + by * by));
    double n = ceil(sqrt(0.75 * m / tolerance));
    if (!(n <= SCM_MESH_MAX_SEGMENTS)) { /* NaN from inf - inf lands here too */
        ++*n_limited;
        return SCM_MESH_MAX_SEGMENTS;
    }
    return n < 1 ? 1 : (size_t)n;
}

static int push_curve(scm__polyline *p, const double *c, double tolerance, size_t *n_limited)
{
    double x0 = p->last[0], y0 = p->last[1];
    size_t i, n = curve_segments(x0, y0, c, tolerance, n_limited);
    for (i = 1; i < n; i++) {
        double t = (double)i / (double)n, s = 1 - t;
        double b0 = s * s * s, b1 = 3 * s * s * t, b2 = 3 * s * t * t, b3 = t * t * t;
        if (!push_point(p, b0 * x0 + b1 * c[0] + b2 * c[2] + b3 * c[4],
                        b0 * y0 + b1 * c[1] + b2 * c[3] + b3 * c[5]))
            return 0;
    }
    return push_point(p, c[4], c[5]); /* the end exactly */
}

int scm__flatten(scm__polyline *p, const scm_display_item *item, double tolerance,
                 size_t *n_curves, size_t *n_limited)
{
    size_t i, k = 0;
    double start[2] = {0, 0};
    int open = 0; /* a subpath is being drawn */
    scm__polyline_clear(p);
    for (i = 0; i < item->n_ops; i++) {
        const double *pt = item->points + 2 * k;
        scm_path_op op = item->ops[i];
        /* After a close, drawing goes on from the closed subpath's start,
         * in a new subpath (as in cairo and SVG). */
        if ((op == SCM_PATH_LINE || op == SCM_PATH_CURVE) && !open) {
            if (!begin_subpath(p, start[0], start[1]))
                return 0;
            open = 1;
        }
        switch (op) {
        case SCM_PATH_MOVE:
            start[0] = pt[0];
            start[1] = pt[1];
            if (!begin_subpath(p, pt[0], pt[1]))
                return 0;
            open = 1;
            k += 1;
            break;
        case SCM_PATH_LINE:
            if (!push_point(p, pt[0], pt[1]))
                return 0;
            k += 1;
            break;
        case SCM_PATH_CURVE:
            ++*n_curves;
            if (!push_curve(p, pt, tolerance, n_limited))
                return 0;
            k += 3;
            break;
        case SCM_PATH_CLOSE:
            if (open)
                close_subpath(p);
            open = 0;
            break;
        }
    }
    return 1;
}

/* ---- dashes -------------------------------------------------------------- */

#define MAX_DASHES ((size_t)1 << 16)

typedef struct dasher {
    const double *dashes;
    size_t n, period;   /* period: n, or 2 n when n is odd */
    size_t index;       /* the current dash or gap */
    double left;        /* of it */
    size_t count;       /* dashes begun */
} dasher;

static int dash_on(const dasher *d)
{
    return d->index % 2 == 0;
}

static void dash_next(dasher *d)
{
    d->index = (d->index + 1) % d->period;
    d->left = d->dashes[d->index % d->n];
}

static void dash_start(dasher *d, double offset)
{
    double total = 0;
    size_t i;
    for (i = 0; i < d->period; i++)
        total += d->dashes[i % d->n];
    offset = fmod(offset, total);
    if (offset < 0)
        offset += total;
    d->index = 0;
    d->left = d->dashes[0];
    /* at most one pass (offset < total); a zero-length dash at the very
     * start is kept (a dot with round caps) */
    while (offset > 0 && offset >= d->left) {
        offset -= d->left;
        dash_next(d);
    }
    d->left -= offset;
}

/* Appends (x, y) to the open dash, or starts one there. */
static int dash_point(scm__polyline *dst, int *drawing, double x, double y, dasher *d)
{
    if (*drawing)
        return push_point(dst, x, y);
    *drawing = 1;
    d->count++;
    return begin_subpath(dst, x, y);
}

/* The dashes along one subpath of n points, the pattern restarting at
 * offset (cairo restarts it at every subpath). */
static scm_status dash_subpath(scm__polyline *dst, const double *xy, size_t n, int closed,
                               dasher *d, double offset)
{
    size_t i, first_sub = dst->n_sub, segments = closed ? n : n - 1;
    int drawing = 0, began_on;
    dash_start(d, offset);
    began_on = dash_on(d);
    if (began_on && !dash_point(dst, &drawing, xy[0], xy[1], d))
        return SCM_ERR_NO_MEMORY;
    for (i = 0; i < segments; i++) {
        const double *a = xy + 2 * i, *b = xy + 2 * ((i + 1) % n);
        double dx = b[0] - a[0], dy = b[1] - a[1], len = sqrt(dx * dx + dy * dy), at = 0;
        while (len - at > d->left) {
            double t;
            at += d->left;
            t = at / len;
            if (dash_on(d)) {
                double x = a[0] + t * dx, y = a[1] + t * dy;
                if (!dash_point(dst, &drawing, x, y, d))
                    return SCM_ERR_NO_MEMORY;
                /* A dash of length 0 keeps its direction, as cairo's do
                 * (square caps turn with the path): a hair's length on. */
                if (dst->n_points - dst->sub_begin == 1) {
                    double hair = 1e-9 * (1 + fabs(x) + fabs(y)) / len;
                    if (!push_point(dst, x + hair * dx, y + hair * dy))
                        return SCM_ERR_NO_MEMORY;
                }
                drawing = 0;
            } else if (!dash_point(dst, &drawing, a[0] + t * dx, a[1] + t * dy, d)) {
                return SCM_ERR_NO_MEMORY;
            }
            dash_next(d);
            if (d->count > MAX_DASHES)
                return SCM_ERR_LIMIT;
        }
        d->left -= len - at;
        if (dash_on(d) && !dash_point(dst, &drawing, b[0], b[1], d))
            return SCM_ERR_NO_MEMORY;
    }
    /* A closed subpath on at both ends: its last dash runs on into the
     * first, joined there rather than capped: the first dash's points go
     * onto the end of the last, and the first leaves. */
    if (closed && began_on && drawing && dst->n_sub > first_sub + 1) {
        size_t f0 = sub_start(dst, first_sub), f1 = dst->ends[first_sub], j;
        for (j = f0 + 1; j < f1; j++) {
            double x = dst->xy[2 * j], y = dst->xy[2 * j + 1];
            if (!push_point(dst, x, y))
                return SCM_ERR_NO_MEMORY;
        }
        memmove(dst->xy + 2 * f0, dst->xy + 2 * f1,
                2 * sizeof(double) * (dst->n_points - f1));
        dst->n_points -= f1 - f0;
        for (j = first_sub; j + 1 < dst->n_sub; j++) {
            dst->ends[j] = dst->ends[j + 1] - (f1 - f0);
            dst->closed[j] = dst->closed[j + 1];
        }
        dst->n_sub--;
    }
    return SCM_OK;
}

scm_status scm__dash(scm__polyline *dst, const scm__polyline *src, const double *dashes,
                     size_t n_dashes, double offset)
{
    dasher d;
    size_t i;
    scm__polyline_clear(dst);
    d.dashes = dashes;
    d.n = n_dashes;
    d.period = n_dashes % 2 ? 2 * n_dashes : n_dashes;
    d.count = 0;
    for (i = 0; i < src->n_sub; i++) {
        size_t begin = sub_start(src, i), n = src->ends[i] - begin;
        scm_status st;
        if (n < 2) { /* a lone point: a dot when the pattern starts on */
            dash_start(&d, offset);
            if (dash_on(&d) && (!begin_subpath(dst, src->xy[2 * begin],
                                               src->xy[2 * begin + 1])))
                return SCM_ERR_NO_MEMORY;
            continue;
        }
        if ((st = dash_subpath(dst, src->xy + 2 * begin, n, src->closed[i], &d, offset)) !=
            SCM_OK)
            return st;
    }
    return SCM_OK;
}
