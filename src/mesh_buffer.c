/* mesh_buffer.c: where a mesh's triangles go: vertices mapped to device
 * pixels and coloured by the current paint, indices in triples. */
#include <math.h>

#include "graphic.h"
#include "internal.h"
#include "mesh.h"

void scm__mesh_buffer_clear(scm__mesh_buffer *b)
{
    b->n_vertices = 0;
    b->n_indices = 0;
    b->failure = SCM_OK;
}

void scm__mesh_buffer_free(scm__mesh_buffer *b)
{
    scm__free(b->alloc, b->xy);
    scm__free(b->alloc, b->rgba);
    scm__free(b->alloc, b->indices);
    b->xy = NULL;
    b->rgba = NULL;
    b->indices = NULL;
    b->n_vertices = b->cap_xy = b->cap_rgba = b->n_indices = b->cap_indices = 0;
}

/* A gradient's parameter at (x, y) before its extend applies; 0 when the
 * point has none (outside a radial gradient's cone: *none set). */
static double gradient_t(const scm_display_gradient *g, double x, double y, int *none)
{
    const double *p = g->points;
    *none = 0;
    if (g->kind == SCM_GRADIENT_LINEAR) {
        double dx = p[2] - p[0], dy = p[3] - p[1], len2 = dx * dx + dy * dy;
        if (len2 == 0)
            return 1; /* a degenerate gradient paints its last stop (SVG) */
        return ((x - p[0]) * dx + (y - p[1]) * dy) / len2;
    } else {
        /* cairo's two circles: from (fx, fy, fr) at t = 0 to (cx, cy, r) at
         * t = 1; the largest t whose circle, of radius >= 0, passes
         * through the point. |pd - t cd|^2 = (r0 + t dr)^2. */
        double cdx = p[0] - p[3], cdy = p[1] - p[4], dr = p[2] - p[5], r0 = p[5];
        double pdx = x - p[3], pdy = y - p[4];
        double a = cdx * cdx + cdy * cdy - dr * dr;
        double bh = pdx * cdx + pdy * cdy + r0 * dr;
        double c = pdx * pdx + pdy * pdy - r0 * r0, t;
        if (fabs(a) < 1e-12 * (cdx * cdx + cdy * cdy + dr * dr + 1e-300)) {
            if (bh == 0) {
                *none = 1;
                return 0;
            }
            t = c / (2 * bh);
            if (r0 + t * dr < 0)
                *none = 1;
            return t;
        } else {
            double disc = bh * bh - a * c, root, hi, lo;
            if (disc < 0) {
                *none = 1;
                return 0;
            }
            root = sqrt(disc);
            hi = fmax((bh + root) / a, (bh - root) / a);
            lo = fmin((bh + root) / a, (bh - root) / a);
            if (r0 + hi * dr >= 0)
                return hi;
            if (r0 + lo * dr < 0)
                *none = 1;
            return lo;
        }
    }
}

static double extend(scm_gradient_extend e, double t)
{
    switch (e) {
    case SCM_EXTEND_REPEAT:
        return t - floor(t);
    case SCM_EXTEND_REFLECT:
        t = fmod(fabs(t), 2.0);
        return t > 1 ? 2 - t : t;
    default:
        return t < 0 ? 0 : t > 1 ? 1 : t;
    }
}

/* The stops' colour at t in [0, 1], interpolated in straight RGBA. */
static void stops_at(const scm_display_gradient *g, double t, double rgba[4])
{
    size_t i, k;
    if (g->n_stops == 0) {
        rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
        return;
    }
    if (t <= g->stops[0][0]) {
        for (k = 0; k < 4; k++)
            rgba[k] = g->stops[0][1 + k];
        return;
    }
    for (i = 1; i < g->n_stops; i++) {
        const double *lo = g->stops[i - 1], *hi = g->stops[i];
        if (t < hi[0]) {
            double u = (t - lo[0]) / (hi[0] - lo[0]);
            for (k = 0; k < 4; k++)
                rgba[k] = lo[1 + k] + u * (hi[1 + k] - lo[1 + k]);
            return;
        }
    }
    for (k = 0; k < 4; k++)
        rgba[k] = g->stops[g->n_stops - 1][1 + k];
}

void scm__paint_at(const scm__mesh_buffer *b, double x, double y, double rgba[4])
{
    size_t k;
    if (b->gradient == NULL) {
        for (k = 0; k < 4; k++)
            rgba[k] = b->rgba_paint[k];
    } else {
        int none;
        double t = gradient_t(b->gradient, x, y, &none);
        if (none) {
            rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
            return;
        }
        stops_at(b->gradient, extend(b->gradient->extend, t), rgba);
    }
    rgba[3] *= b->alpha;
}

static uint8_t to_byte(double v)
{
    v = v < 0 ? 0 : v > 1 ? 1 : v;
    return (uint8_t)(v * 255.0 + 0.5);
}

uint32_t scm__mesh_vertex(scm__mesh_buffer *b, double x, double y)
{
    double rgba[4], at[2];
    size_t n = b->n_vertices, k;
    if (b->failure != SCM_OK)
        return UINT32_MAX;
    if (n >= b->max_vertices) {
        b->failure = SCM_ERR_LIMIT;
        return UINT32_MAX;
    }
    if ((n == b->cap_xy &&
         !scm__grow(b->alloc, (void **)&b->xy, &b->cap_xy, n, 2 * sizeof(float))) ||
        (n == b->cap_rgba &&
         !scm__grow(b->alloc, (void **)&b->rgba, &b->cap_rgba, n, 4))) {
        b->failure = SCM_ERR_NO_MEMORY;
        return UINT32_MAX;
    }
    scm__affine_apply(b->transform, x, y, at);
    b->xy[2 * n] = (float)at[0];
    b->xy[2 * n + 1] = (float)at[1];
    scm__paint_at(b, x, y, rgba);
    for (k = 0; k < 4; k++)
        b->rgba[4 * n + k] = to_byte(rgba[k]);
    b->n_vertices = n + 1;
    return (uint32_t)n;
}

void scm__mesh_triangle(scm__mesh_buffer *b, uint32_t v0, uint32_t v1, uint32_t v2)
{
    size_t n = b->n_indices;
    if (b->failure != SCM_OK)
        return;
    /* Grown whole (every element up to the capacity exists), three at a
     * time fitting after doubling. */
    while (n + 3 > b->cap_indices) {
        if (!scm__grow(b->alloc, (void **)&b->indices, &b->cap_indices, b->cap_indices,
                       sizeof(uint32_t))) {
            b->failure = SCM_ERR_NO_MEMORY;
            return;
        }
    }
    b->indices[n] = v0;
    b->indices[n + 1] = v1;
    b->indices[n + 2] = v2;
    b->n_indices = n + 3;
}
