/* scm_mesh.h: display lists as triangle meshes, for hosts that draw with
 * the GPU (SDL_RenderGeometry, OpenGL ES, Vulkan, a game engine's own
 * batcher) instead of cairo. Since 0.2 (every function here, and
 * scm_display_list_flatten).
 *
 * A mesh is built from a display list (scm_graphic.h) through a transform
 * into device pixels: every cubic segment is flattened within a tolerance
 * in pixels, fills are tessellated by their fill rule (nonzero or even-odd:
 * holes and self-intersections included; through the GLU tessellator, so
 * only when SCM_HAS_GLU is 1), strokes by their width, join, miter limit,
 * cap and dashes, as the cairo backend strokes them. What comes out is
 * three arrays a host uploads as they are, and a list of batches that say
 * how to draw them:
 *
 *   vertices  n_vertices (x, y) float pairs in device pixels, and as many
 *             straight (not premultiplied) RGBA8 colours: the paint at the
 *             vertex, with the item's opacity folded in where that is exact
 *   indices   uint32 triples, one per triangle, into the whole vertex array
 *             (a host with 16-bit indices draws batch by batch: a batch's
 *             indices lie in first_vertex .. first_vertex + n_vertices - 1)
 *   batches   in draw order:
 *     TRIANGLES     draw n_indices / 3 triangles from first_index with
 *                   source-over blending of the straight colours; triangles
 *                   of one batch never overlap one another unless the batch
 *                   lies in a layer (below), so a translucent batch outside
 *                   a layer may be drawn directly; winding varies (do not
 *                   cull); no anti-aliasing (multisample if wanted)
 *     LAYER_BEGIN   when `offscreen`, start drawing into a transparent
 *                   offscreen layer; when not (opacity 1), drawing on
 *                   directly gives the same picture
 *     LAYER_END     ends the innermost layer: composite it over what is
 *                   below with `opacity` (source over)
 *
 * Layers come from the display list's groups (GROUP_BEGIN .. GROUP_END,
 * offscreen when their opacity is below 1) and from paths whose look needs
 * one, as in scm_cairo_draw: a path with fill and stroke and opacity below
 * 1 (so the stroke's inner half does not darken the fill), and a
 * translucent stroke (its segments, joins and caps overlap: inside its
 * layer the stroke is opaque, the layer carries its alpha; a gradient
 * stroke keeps its stops' alpha inside, so translucent stops darken where
 * its pieces overlap). Their `item` is the path's.
 *
 * Gradients: each vertex carries the gradient's colour at that point, which
 * is exact for a two-stop linear gradient inside its pad range and an
 * approximation otherwise (the triangles interpolate linearly between
 * outline vertices); a host with shaders paints the batch's `gradient`
 * (picture coordinates: apply the options' transform) for exact results.
 *
 * Memory: the mesh keeps its arrays from one build to the next, so steady
 * frames allocate nothing once the largest frame has been built. The GLU
 * tessellator allocates with malloc (it has no hooks); its running out of
 * memory is SCM_ERR_NO_MEMORY. A mesh may be used by one thread at a time;
 * meshes on different threads are independent. */
#ifndef SCM_MESH_H
#define SCM_MESH_H

#include <stdint.h>

#include "scm_graphic.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scm_mesh scm_mesh;

SCM_API scm_status scm_mesh_create(const scm_allocator *allocator, scm_mesh **out,
                                   scm_error *err);
SCM_API void scm_mesh_destroy(scm_mesh *mesh);

/* The most segments a cubic, a round join or a round cap is cut into: one
 * that would need more at the tolerance (huge coordinates or widths for a
 * tiny tolerance) is cut into this many, and scm_mesh_report.n_limited
 * says so. */
#define SCM_MESH_MAX_SEGMENTS 4096

typedef struct scm_mesh_options {
    size_t struct_size;     /* sizeof(scm_mesh_options) */
    double tolerance;       /* device pixels: no point of a flattened curve or
                               round join/cap lies farther from the exact one;
                               default 0.25, in [1e-4, 1e4] */
    double transform[6];    /* picture -> device affine (a, b, c, d, e, f as
                               scm_graphic.h's frames; scm_display_list_fit
                               makes one); default identity; invertible */
    size_t max_vertices;    /* the most vertices a mesh may reach (a bound on
                               the memory a hostile file can ask for): default
                               SCM_MESH_DEFAULT_MAX_VERTICES, at most 2^32 - 1 */
} scm_mesh_options;

#define SCM_MESH_DEFAULT_MAX_VERTICES ((size_t)1 << 24)

SCM_API scm_mesh_options scm_mesh_default_options(void);
/* The same defaults under the initialiser rule (a type's name with _init,
 * docs/design.md), since 0.2; scm_mesh_default_options is its 0.1 name, kept as an alias. */
SCM_API scm_mesh_options scm_mesh_options_init(void);

/* What a build did (struct_size set by the caller, as
 * scm_mesh_report_init does; fields are only appended). */
typedef struct scm_mesh_report {
    size_t struct_size;
    size_t n_vertices, n_triangles, n_batches;
    size_t n_layers;           /* LAYER_BEGIN batches, offscreen or not */
    size_t n_offscreen_layers; /* of them, those a host must draw offscreen */
    size_t n_curves;           /* cubic segments flattened */
    size_t n_limited;          /* curves, round joins and caps cut at
                                  SCM_MESH_MAX_SEGMENTS: the tolerance was not
                                  met there */
} scm_mesh_report;

/* A report to pass to scm_mesh_build: struct_size set, everything else 0. */
SCM_API scm_mesh_report scm_mesh_report_init(void);

/* Builds the mesh of list through opts (NULL: defaults), replacing what the
 * mesh held. report may be NULL. SCM_ERR_INVALID_ARGUMENT names a bad
 * option (a tolerance out of range, a transform that is not finite or not
 * invertible); SCM_ERR_UNSUPPORTED names the first filled path when this
 * build has no GLU (SCM_HAS_GLU 0; strokes need no GLU); SCM_ERR_LIMIT a
 * mesh past max_vertices, or a dash pattern that would cut a path into
 * more than 2^16 dashes; SCM_ERR_NUMERIC the tessellator's refusal
 * (coordinates past 1e150). A refused option or report
 * leaves the mesh as it was; a failure while building leaves it empty. */
SCM_API scm_status scm_mesh_build(scm_mesh *mesh, const scm_display_list *list,
                                  const scm_mesh_options *opts, scm_mesh_report *report,
                                  scm_error *err);

/* ---- polylines, for hosts that draw lines themselves -------------------- */

/* Caller memory that scm_display_list_flatten fills (struct_size set by
 * the caller; fields are only appended). */
typedef struct scm_polyline {
    size_t struct_size;     /* sizeof(scm_polyline) */
    double *xy;             /* room for cap_points (x, y) pairs, or NULL with 0 */
    size_t cap_points;
    size_t *ends;           /* room for cap_subpaths ends, or NULL with 0:
                               subpath i is points ends[i-1] .. ends[i] - 1 */
    unsigned char *closed;  /* cap_subpaths flags (1: the subpath closes), or NULL */
    size_t cap_subpaths;
    /* written: */
    size_t n_points, n_subpaths; /* what the path needs, even past the caps */
    size_t n_curves, n_limited;  /* cubics flattened; of them, cut at
                                    SCM_MESH_MAX_SEGMENTS (tolerance not met) */
} scm_polyline;

/* The path of display item `index` of list as polylines in device pixels
 * (opts' transform and tolerance, as scm_mesh_build flattens it: no
 * point of a curve farther than the tolerance from its polyline; a point
 * equal to the one before it dropped). Allocates nothing: when the path
 * needs more than the caps, SCM_ERR_SIZE, the arrays hold what fitted and
 * n_points, n_subpaths say how much room to give the next call.
 * SCM_ERR_INVALID_ARGUMENT for a group item (it has no path) or bad
 * options; SCM_ERR_OUT_OF_RANGE for index. */
SCM_API scm_status scm_display_list_flatten(const scm_display_list *list, size_t index,
                                            const scm_mesh_options *opts, scm_polyline *out,
                                            scm_error *err);

/* ---- the mesh's arrays ---------------------------------------------------- */

SCM_API size_t scm_mesh_vertex_count(const scm_mesh *mesh);
/* 2 floats a vertex; NULL when there are none. Valid until the next build
 * or the mesh's destruction. */
SCM_API const float *scm_mesh_xy(const scm_mesh *mesh);
/* 4 bytes a vertex, straight RGBA; NULL when there are none. */
SCM_API const uint8_t *scm_mesh_rgba(const scm_mesh *mesh);
SCM_API size_t scm_mesh_index_count(const scm_mesh *mesh);
/* 3 a triangle; NULL when there are none. */
SCM_API const uint32_t *scm_mesh_indices(const scm_mesh *mesh);

typedef enum scm_mesh_batch_kind {
    SCM_MESH_TRIANGLES = 0,
    SCM_MESH_LAYER_BEGIN = 1,
    SCM_MESH_LAYER_END = 2
} scm_mesh_batch_kind;

/* One batch, read with scm_mesh_batch_get (struct_size set by
 * scm_mesh_batch_init; fields are only appended). */
typedef struct scm_mesh_batch {
    size_t struct_size;
    scm_mesh_batch_kind kind;
    size_t item;              /* the display-list item it comes from */
    int stroke;               /* TRIANGLES: 1 a stroke, 0 a fill */
    size_t first_vertex, n_vertices;
    size_t first_index, n_indices;
    double opacity;           /* LAYERs: the layer's opacity; TRIANGLES: 1 */
    int offscreen;            /* LAYERs: 1 when the layer must be drawn offscreen */
    double rgba[4];           /* TRIANGLES: the paint's colour as the vertices
                                 carry it (a gradient's first stop) */
    const scm_display_gradient *gradient; /* TRIANGLES: the gradient painted (a
                                             copy the mesh keeps), or NULL */
} scm_mesh_batch;

SCM_API scm_mesh_batch scm_mesh_batch_init(void);
SCM_API size_t scm_mesh_batch_count(const scm_mesh *mesh);
SCM_API scm_status scm_mesh_batch_get(const scm_mesh *mesh, size_t index,
                                      scm_mesh_batch *batch, scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
