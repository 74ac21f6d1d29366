/* mesh.h: the stages behind scm_mesh_build (scm_mesh.h), each a file:
 *
 *   mesh_flatten.c  a display item's path -> polylines (picture units),
 *                   and a dash pattern applied to polylines
 *   mesh_stroke.c   polylines -> stroke triangles (joins, caps)
 *   mesh_fill.c     polylines -> fill triangles by the fill rule (GLU)
 *   mesh_buffer.c   where triangles go: vertices through the transform,
 *                   coloured by the current paint, and indices
 *   mesh.c          the API: items -> batches and layers
 *
 * mesh.c calls the others; stroke and fill write into the buffer; the
 * buffer calls none of them. */
#ifndef SCM_MESH_INTERNAL_H
#define SCM_MESH_INTERNAL_H

#include <stdint.h>

#include "scm_mesh.h"

/* ---- polylines (mesh_flatten.c) ----------------------------------------- */

/* Subpaths as point runs: subpath i is points ends[i-1] .. ends[i] - 1
 * (ends[-1] = 0), closed[i] says whether it closes. Growable (alloc), or
 * `fixed`: caller memory of cap_points and cap_ends (= cap_closed;
 * closed may be NULL), written as far as it goes while the counts go on
 * (scm_display_list_flatten). */
typedef struct scm__polyline {
    const scm_allocator *alloc;
    int fixed;
    double *xy;
    size_t n_points, cap_points;
    size_t *ends;
    unsigned char *closed;
    size_t n_sub, cap_ends, cap_closed;
    double last[2];   /* the last point pushed */
    size_t sub_begin; /* where the last subpath began */
} scm__polyline;

void scm__polyline_clear(scm__polyline *p);
void scm__polyline_free(scm__polyline *p);

/* Flattens item's ops and points into p (cleared first) so that no point
 * of a flattened cubic lies farther than tolerance from the curve (Wang's
 * bound; see mesh_flatten.c). Adds the cubics flattened to *n_curves and
 * those cut at SCM_MESH_MAX_SEGMENTS to *n_limited. A point equal to the
 * one before it is dropped: a subpath's points are distinct from their
 * neighbours, and one of a single point is a dot. Returns 0 when memory
 * runs out. */
int scm__flatten(scm__polyline *p, const scm_display_item *item, double tolerance,
                 size_t *n_curves, size_t *n_limited);

/* The dashes of src into dst (cleared first), as open subpaths: n_dashes
 * lengths (repeated twice when odd, as cairo does), starting offset into
 * the pattern. A closed subpath whose pattern is on at both ends gets its
 * last and first dashes joined. SCM_ERR_LIMIT past 2^16 dashes. */
scm_status scm__dash(scm__polyline *dst, const scm__polyline *src, const double *dashes,
                     size_t n_dashes, double offset);

/* ---- where triangles go (mesh_buffer.c) -------------------------------- */

typedef struct scm__mesh_buffer {
    const scm_allocator *alloc;
    float *xy;
    uint8_t *rgba;
    size_t n_vertices, cap_xy, cap_rgba;
    uint32_t *indices;
    size_t n_indices, cap_indices;
    double transform[6];        /* picture -> device */
    size_t max_vertices;
    /* The current paint: a gradient (NULL: the solid colour) whose colours'
     * alpha is multiplied by alpha. */
    const scm_display_gradient *gradient;
    double rgba_paint[4];
    double alpha;
    scm_status failure;         /* the first failure since the last clear */
} scm__mesh_buffer;

void scm__mesh_buffer_clear(scm__mesh_buffer *b);
void scm__mesh_buffer_free(scm__mesh_buffer *b);
/* A new vertex at picture point (x, y), coloured by the paint; its index,
 * or UINT32_MAX after a failure (recorded in b->failure: out of memory, or
 * SCM_ERR_LIMIT at max_vertices). */
uint32_t scm__mesh_vertex(scm__mesh_buffer *b, double x, double y);
/* A triangle of three vertices (ignored after a failure). */
void scm__mesh_triangle(scm__mesh_buffer *b, uint32_t v0, uint32_t v1, uint32_t v2);
/* The paint's straight RGBA at picture point (x, y): the gradient's
 * colour there (cairo's and SVG's geometry and extend modes) or the solid
 * colour, alpha multiplied. */
void scm__paint_at(const scm__mesh_buffer *b, double x, double y, double rgba[4]);

/* ---- strokes and fills ------------------------------------------------- */

typedef struct scm__stroke_style {
    double width, miter_limit;
    scm_line_join join;
    scm_line_cap cap;
    double tolerance;           /* picture units, for round joins and caps */
} scm__stroke_style;

/* Triangles covering the stroke of every subpath of p. Adds the round
 * joins and caps cut at SCM_MESH_MAX_SEGMENTS to *n_limited. */
void scm__stroke(scm__mesh_buffer *b, const scm__polyline *p, const scm__stroke_style *s,
                 size_t *n_limited);

/* The fill tessellator: one per mesh, reused (GLU's, when built with it). */
typedef struct scm__filler scm__filler;

/* NULL when out of memory (or without GLU: check SCM_HAS_GLU first). */
scm__filler *scm__filler_create(const scm_allocator *a);
void scm__filler_destroy(scm__filler *f);
/* Triangles covering p's interior by rule; SCM_OK, or the tessellator's
 * failure (SCM_ERR_NO_MEMORY, SCM_ERR_NUMERIC) with a message in err. */
scm_status scm__fill(scm__filler *f, scm__mesh_buffer *b, const scm__polyline *p,
                     scm_fill_rule rule, scm_error *err);

#endif
