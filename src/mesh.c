/* mesh.c: scm_mesh (scm_mesh.h): display items to batches of triangles
 * and the layers their look needs, through the stages of mesh.h. */
#include <math.h>
#include <string.h>

#include "graphic.h"
#include "internal.h"
#include "mesh.h"
#include "scm_features.h"

typedef struct mbatch {
    scm_mesh_batch_kind kind;
    size_t item;
    int stroke;
    size_t first_vertex, n_vertices, first_index, n_indices;
    double opacity;
    int offscreen;
    double rgba[4];
    size_t gradient; /* index into the mesh's gradients, or SIZE_MAX */
} mbatch;

struct scm_mesh {
    scm_allocator alloc;
    scm__mesh_buffer buf;
    scm__polyline outline, dashed;
    scm__filler *filler;    /* made at the first fill */
    mbatch *batches;
    size_t n_batches, cap_batches;
    scm_display_gradient *gradients;
    size_t n_gradients, cap_gradients;
    double *group_opacity;  /* the open groups' opacities, innermost last */
    size_t n_groups, cap_groups;
    scm_mesh_report report;
};

scm_mesh_options scm_mesh_default_options(void)
{
    scm_mesh_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.tolerance = 0.25;
    o.transform[0] = o.transform[3] = 1;
    o.max_vertices = SCM_MESH_DEFAULT_MAX_VERTICES;
    return o;
}

/* The rule's name (docs/design.md); scm_mesh_default_options stays for 0.1's hosts. */
scm_mesh_options scm_mesh_options_init(void)
{
    return scm_mesh_default_options();
}

scm_mesh_report scm_mesh_report_init(void)
{
    scm_mesh_report r;
    memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    return r;
}

scm_mesh_batch scm_mesh_batch_init(void)
{
    scm_mesh_batch b;
    memset(&b, 0, sizeof b);
    b.struct_size = sizeof b;
    b.opacity = 1;
    return b;
}

scm_status scm_mesh_create(const scm_allocator *allocator, scm_mesh **out, scm_error *err)
{
    static const char fn[] = "scm_mesh_create";
    scm_allocator alloc;
    scm_mesh *m;
    scm_status st;
    SCM__CHECK_ARG(err, fn, out);
    if ((st = scm__allocator_init(&alloc, allocator, fn, err)) != SCM_OK)
        return st;
    m = scm__calloc(&alloc, 1, sizeof *m);
    if (m == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    m->alloc = alloc;
    m->buf.alloc = m->outline.alloc = m->dashed.alloc = &m->alloc;
    *out = m;
    return scm__ok(err);
}

void scm_mesh_destroy(scm_mesh *m)
{
    if (m == NULL)
        return;
    scm__mesh_buffer_free(&m->buf);
    scm__polyline_free(&m->outline);
    scm__polyline_free(&m->dashed);
#if SCM_HAS_GLU
    scm__filler_destroy(m->filler);
#endif
    scm__free(&m->alloc, m->batches);
    scm__free(&m->alloc, m->gradients);
    scm__free(&m->alloc, m->group_opacity);
    scm__free(&m->alloc, m);
}

size_t scm_mesh_vertex_count(const scm_mesh *m)
{
    return m ? m->buf.n_vertices : 0;
}

const float *scm_mesh_xy(const scm_mesh *m)
{
    return m && m->buf.n_vertices ? m->buf.xy : NULL;
}

const uint8_t *scm_mesh_rgba(const scm_mesh *m)
{
    return m && m->buf.n_vertices ? m->buf.rgba : NULL;
}

size_t scm_mesh_index_count(const scm_mesh *m)
{
    return m ? m->buf.n_indices : 0;
}

const uint32_t *scm_mesh_indices(const scm_mesh *m)
{
    return m && m->buf.n_indices ? m->buf.indices : NULL;
}

size_t scm_mesh_batch_count(const scm_mesh *m)
{
    return m ? m->n_batches : 0;
}

scm_status scm_mesh_batch_get(const scm_mesh *m, size_t index, scm_mesh_batch *batch,
                              scm_error *err)
{
    static const char fn[] = "scm_mesh_batch_get";
    scm_mesh_batch full;
    const mbatch *b;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, m, "mesh");
    SCM__CHECK_ARG(err, fn, batch);
    if ((st = scm__check_def(batch->struct_size, sizeof(size_t), sizeof *batch, fn, err)) !=
        SCM_OK)
        return st;
    if (index >= m->n_batches)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: batch %zu is out of range (%zu "
                         "batches)", fn, index, m->n_batches);
    b = &m->batches[index];
    full = scm_mesh_batch_init();
    full.kind = b->kind;
    full.item = b->item;
    full.stroke = b->stroke;
    full.first_vertex = b->first_vertex;
    full.n_vertices = b->n_vertices;
    full.first_index = b->first_index;
    full.n_indices = b->n_indices;
    full.opacity = b->opacity;
    full.offscreen = b->offscreen;
    memcpy(full.rgba, b->rgba, sizeof full.rgba);
    full.gradient = b->gradient != SIZE_MAX ? &m->gradients[b->gradient] : NULL;
    scm__def_write(batch, &full, sizeof full, fn, err);
    return scm__ok(err);
}

/* ---- building ----------------------------------------------------------- */

static mbatch *push_batch(scm_mesh *m, scm_mesh_batch_kind kind, size_t item)
{
    mbatch *b;
    if (!scm__grow(&m->alloc, (void **)&m->batches, &m->cap_batches, m->n_batches,
                   sizeof *m->batches)) {
        m->buf.failure = SCM_ERR_NO_MEMORY;
        return NULL;
    }
    b = &m->batches[m->n_batches++];
    memset(b, 0, sizeof *b);
    b->kind = kind;
    b->item = item;
    b->opacity = 1;
    b->gradient = SIZE_MAX;
    return b;
}

/* A LAYER_BEGIN or LAYER_END: offscreen when its opacity is below 1. */
static void push_layer(scm_mesh *m, scm_mesh_batch_kind kind, size_t item, double opacity)
{
    mbatch *b = push_batch(m, kind, item);
    if (b != NULL) {
        b->opacity = opacity;
        b->offscreen = opacity < 1;
    }
}

/* Ends a path's layer begun by batch `begin`; an empty one is taken back. */
static void layer_end(scm_mesh *m, size_t item, size_t begin, double opacity)
{
    if (m->n_batches == begin + 1 && m->batches[begin].kind == SCM_MESH_LAYER_BEGIN)
        m->n_batches--;
    else
        push_layer(m, SCM_MESH_LAYER_END, item, opacity);
}

/* Sets the buffer's paint; its gradient is copied into the mesh. */
static void set_paint(scm_mesh *m, const scm_display_gradient *g, const double *rgba,
                      double alpha, size_t *gradient)
{
    *gradient = SIZE_MAX;
    m->buf.gradient = NULL;
    memcpy(m->buf.rgba_paint, rgba, sizeof m->buf.rgba_paint);
    m->buf.alpha = alpha;
    if (g == NULL)
        return;
    if (!scm__grow(&m->alloc, (void **)&m->gradients, &m->cap_gradients, m->n_gradients,
                   sizeof *m->gradients)) {
        m->buf.failure = SCM_ERR_NO_MEMORY;
        return;
    }
    m->gradients[m->n_gradients] = *g;
    *gradient = m->n_gradients++;
    m->buf.gradient = g;
}

/* Adds triangles for an item to the mesh's buffer (a fill or a stroke). */
typedef scm_status (*draw_fn)(scm_mesh *m, const scm_display_item *it, double tolerance,
                              scm_error *err);

/* The triangles `draw` adds, painted by the item's fill or stroke with its
 * alpha times `alpha`, as one batch (none when it adds none). */
static scm_status triangles(scm_mesh *m, size_t item, const scm_display_item *it, int stroke,
                            double alpha, double tolerance, draw_fn draw, scm_error *err)
{
    size_t first_vertex = m->buf.n_vertices, first_index = m->buf.n_indices, gradient;
    const scm_display_gradient *g = stroke ? it->stroke_gradient : it->fill_gradient;
    const double *rgba = stroke ? it->stroke_rgba : it->fill_rgba;
    scm_status st;
    mbatch *b;
    set_paint(m, g, rgba, alpha, &gradient);
    if ((st = draw(m, it, tolerance, err)) != SCM_OK)
        return st;
    if (m->buf.failure != SCM_OK || m->buf.n_indices == first_index)
        return SCM_OK;
    if ((b = push_batch(m, SCM_MESH_TRIANGLES, item)) == NULL)
        return SCM_OK;
    b->stroke = stroke;
    b->first_vertex = first_vertex;
    b->n_vertices = m->buf.n_vertices - first_vertex;
    b->first_index = first_index;
    b->n_indices = m->buf.n_indices - first_index;
    memcpy(b->rgba, g ? g->stops[0] + 1 : rgba, sizeof b->rgba);
    b->rgba[3] *= alpha;
    b->gradient = gradient;
    return SCM_OK;
}

static scm_status draw_fill(scm_mesh *m, const scm_display_item *it, double tolerance,
                            scm_error *err)
{
    (void)tolerance;
#if SCM_HAS_GLU
    if (m->filler == NULL && (m->filler = scm__filler_create(&m->alloc)) == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory for the GLU tessellator");
    return scm__fill(m->filler, &m->buf, &m->outline, it->fill_rule, err);
#else
    (void)m;
    (void)it;
    return scm__fail(err, SCM_ERR_UNSUPPORTED, "fills need the GLU tessellator, and this "
                     "libscm was built without it (-Dglu=disabled)");
#endif
}

/* Whether a dash pattern dashes at all (a zero or non-finite total: no). */
static int dashes_on(const scm_display_item *it)
{
    double total = 0;
    size_t i;
    for (i = 0; i < it->n_dashes; i++)
        total += it->dashes[i];
    return it->n_dashes > 0 && total > 0 && isfinite(total) && isfinite(it->dash_offset);
}

static scm_status draw_stroke(scm_mesh *m, const scm_display_item *it, double tolerance,
                              scm_error *err)
{
    scm__stroke_style s;
    const scm__polyline *p = &m->outline;
    (void)err;
    if (dashes_on(it)) {
        scm_status st = scm__dash(&m->dashed, &m->outline, it->dashes, it->n_dashes,
                                  it->dash_offset);
        if (st == SCM_ERR_LIMIT)
            return scm__fail(err, st, "its dash pattern cuts it into more than 2^16 dashes");
        if (st != SCM_OK)
            return scm__fail(err, st, "out of memory for its dashes");
        p = &m->dashed;
    }
    s.width = it->stroke_width;
    s.miter_limit = it->miter_limit;
    s.join = it->join;
    s.cap = it->cap;
    s.tolerance = tolerance;
    scm__stroke(&m->buf, p, &s, &m->report.n_limited);
    return SCM_OK;
}

/* A path: its fill, its stroke, and the layers they need (see scm_mesh.h). */
static scm_status add_path(scm_mesh *m, size_t item, const scm_display_item *it,
                           double tolerance, scm_error *err)
{
    int stroke = it->stroke && it->stroke_width > 0, whole = it->fill && stroke &&
                                                                it->opacity < 1;
    double alpha = whole ? 1 : it->opacity;
    size_t outer = m->n_batches;
    scm_status st;
    if (!it->fill && !stroke)
        return SCM_OK;
    if (!scm__flatten(&m->outline, it, tolerance, &m->report.n_curves, &m->report.n_limited))
        return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory for its outline");
    if (whole)
        push_layer(m, SCM_MESH_LAYER_BEGIN, item, it->opacity);
    if (it->fill && (st = triangles(m, item, it, 0, alpha, tolerance, draw_fill, err)) != SCM_OK)
        return st;
    if (stroke) {
        /* A translucent stroke is drawn opaque in a layer that carries its
         * alpha (its pieces overlap); a gradient keeps its stops' alpha
         * and the layer carries the path's. */
        scm_display_item opaque = *it;
        double layer = it->stroke_gradient ? alpha : it->stroke_rgba[3] * alpha;
        size_t inner = m->n_batches;
        if (it->stroke_gradient == NULL)
            opaque.stroke_rgba[3] = 1;
        if (layer < 1)
            push_layer(m, SCM_MESH_LAYER_BEGIN, item, layer);
        if ((st = triangles(m, item, &opaque, 1, 1, tolerance, draw_stroke, err)) != SCM_OK)
            return st;
        if (layer < 1)
            layer_end(m, item, inner, layer);
    }
    if (whole)
        layer_end(m, item, outer, it->opacity);
    return SCM_OK;
}

static scm_status add_group(scm_mesh *m, size_t item, const scm_display_item *it)
{
    if (it->kind == SCM_ITEM_GROUP_BEGIN) {
        if (!scm__grow(&m->alloc, (void **)&m->group_opacity, &m->cap_groups, m->n_groups,
                       sizeof *m->group_opacity)) {
            m->buf.failure = SCM_ERR_NO_MEMORY;
            return SCM_OK;
        }
        m->group_opacity[m->n_groups++] = it->opacity;
        push_layer(m, SCM_MESH_LAYER_BEGIN, item, it->opacity);
    } else if (m->n_groups > 0) {
        push_layer(m, SCM_MESH_LAYER_END, item, m->group_opacity[--m->n_groups]);
    }
    return SCM_OK;
}

static scm_status check_options(const scm_mesh_options *in, scm_mesh_options *o,
                                double *scale, const char *fn, scm_error *err)
{
    const double *t;
    double det, s2;
    size_t i;
    scm_status st;
    *o = scm_mesh_default_options();
    if ((st = scm__def_read(o, in, sizeof *o, fn, err)) != SCM_OK)
        return st;
    if (!(o->tolerance >= 1e-4 && o->tolerance <= 1e4))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: tolerance %g is not in [1e-4, "
                         "1e4] pixels", fn, o->tolerance);
    if (o->max_vertices < 3 || (uint64_t)o->max_vertices > UINT32_MAX)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: max_vertices %zu is not in 3 to "
                         "2^32 - 1", fn, o->max_vertices);
    t = o->transform;
    for (i = 0; i < 6; i++)
        if (!isfinite(t[i]))
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: transform[%zu] is not "
                             "finite (%g)", fn, i, t[i]);
    det = t[0] * t[3] - t[1] * t[2];
    if (det == 0 || !isfinite(det))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: transform (%g, %g, %g, %g) is "
                         "not invertible", fn, t[0], t[1], t[2], t[3]);
    /* The largest singular value of the linear part: how far a picture
     * unit can stretch on the device. */
    s2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2] + t[3] * t[3];
    *scale = sqrt((s2 + sqrt(fmax(s2 * s2 - 4 * det * det, 0))) / 2);
    return SCM_OK;
}

scm_status scm_display_list_flatten(const scm_display_list *list, size_t index,
                                    const scm_mesh_options *opts, scm_polyline *out,
                                    scm_error *err)
{
    static const char fn[] = "scm_display_list_flatten";
    scm_display_item it = scm_display_item_init();
    scm_mesh_options o;
    scm__polyline p;
    scm_polyline full;
    double scale = 1;
    size_t i, stored;
    scm_status st;
    SCM__CHECK_ARG(err, fn, list);
    SCM__CHECK_ARG(err, fn, out);
    if ((st = scm__check_def(out->struct_size, sizeof(size_t), sizeof *out, fn, err)) != SCM_OK)
        return st;
    memset(&full, 0, sizeof full);
    memcpy(&full, out, out->struct_size < sizeof full ? out->struct_size : sizeof full);
    if ((full.xy == NULL && full.cap_points > 0) || (full.ends == NULL && full.cap_subpaths > 0))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: out's %s is NULL with a capacity "
                         "above 0", fn, full.xy == NULL && full.cap_points > 0 ? "xy" : "ends");
    if ((st = check_options(opts, &o, &scale, fn, err)) != SCM_OK)
        return st;
    if ((st = scm_display_list_item(list, index, &it, err)) != SCM_OK)
        return scm__within(err, st, fn);
    if (it.kind != SCM_ITEM_PATH)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: item %zu is a group %s, not a "
                         "path", fn, index, it.kind == SCM_ITEM_GROUP_BEGIN ? "begin" : "end");
    memset(&p, 0, sizeof p);
    p.fixed = 1;
    p.xy = full.xy;
    p.cap_points = full.cap_points;
    p.ends = full.ends;
    p.closed = full.closed;
    p.cap_ends = p.cap_closed = full.cap_subpaths;
    full.n_curves = full.n_limited = 0;
    scm__flatten(&p, &it, o.tolerance / scale, &full.n_curves, &full.n_limited);
    /* to device pixels, as far as the points were stored */
    stored = p.n_points < p.cap_points ? p.n_points : p.cap_points;
    for (i = 0; i < stored; i++)
        scm__affine_apply(o.transform, p.xy[2 * i], p.xy[2 * i + 1], p.xy + 2 * i);
    full.n_points = p.n_points;
    full.n_subpaths = p.n_sub;
    scm__def_write(out, &full, sizeof full, fn, err);
    if (p.n_points > p.cap_points || p.n_sub > p.cap_ends)
        return scm__fail(err, SCM_ERR_SIZE, "%s: item %zu needs %zu points and %zu subpaths "
                         "(room for %zu and %zu)", fn, index, p.n_points, p.n_sub,
                         p.cap_points, p.cap_ends);
    return scm__ok(err);
}

static void clear(scm_mesh *m)
{
    scm__mesh_buffer_clear(&m->buf);
    m->n_batches = 0;
    m->n_gradients = 0;
    m->n_groups = 0;
    memset(&m->report, 0, sizeof m->report);
    m->report.struct_size = sizeof m->report;
}

static scm_status build(scm_mesh *m, const scm_display_list *list, double tolerance,
                        const char *fn, scm_error *err)
{
    size_t i, n = scm_display_list_count(list);
    for (i = 0; i < n; i++) {
        scm_display_item it = scm_display_item_init();
        scm_status st;
        scm_display_list_item(list, i, &it, NULL);
        st = it.kind == SCM_ITEM_PATH ? add_path(m, i, &it, tolerance, err)
                                      : add_group(m, i, &it);
        if (st == SCM_OK)
            st = m->buf.failure;
        if (st == SCM_ERR_LIMIT && m->buf.failure == SCM_ERR_LIMIT)
            return scm__fail(err, st, "%s: item %zu: the mesh reached max_vertices (%zu)", fn,
                             i, m->buf.max_vertices);
        if (st == SCM_ERR_NO_MEMORY && m->buf.failure == SCM_ERR_NO_MEMORY)
            return scm__fail(err, st, "%s: item %zu: out of memory", fn, i);
        if (st != SCM_OK) {
            char reason[SCM_ERROR_MESSAGE_SIZE] = "";
            if (err != NULL)
                memcpy(reason, err->message, sizeof reason);
            return scm__fail(err, st, "%s: item %zu (path %zu): %s", fn, i, it.path, reason);
        }
    }
    return SCM_OK;
}

scm_status scm_mesh_build(scm_mesh *m, const scm_display_list *list,
                          const scm_mesh_options *opts, scm_mesh_report *report,
                          scm_error *err)
{
    static const char fn[] = "scm_mesh_build";
    scm_mesh_options o;
    double scale = 1;
    size_t i;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, m, "mesh");
    SCM__CHECK_ARG(err, fn, list);
    if (report != NULL &&
        (st = scm__check_def(report->struct_size, sizeof(size_t), sizeof *report, fn, err)) !=
            SCM_OK)
        return st;
    if ((st = check_options(opts, &o, &scale, fn, err)) != SCM_OK)
        return st;
    clear(m);
    memcpy(m->buf.transform, o.transform, sizeof o.transform);
    m->buf.max_vertices = o.max_vertices;
    if ((st = build(m, list, o.tolerance / scale, fn, err)) != SCM_OK) {
        clear(m);
        return st;
    }
    m->report.n_vertices = m->buf.n_vertices;
    m->report.n_triangles = m->buf.n_indices / 3;
    m->report.n_batches = m->n_batches;
    for (i = 0; i < m->n_batches; i++) {
        m->report.n_layers += m->batches[i].kind == SCM_MESH_LAYER_BEGIN;
        m->report.n_offscreen_layers +=
            m->batches[i].kind == SCM_MESH_LAYER_BEGIN && m->batches[i].offscreen;
    }
    if (report != NULL)
        scm__def_write(report, &m->report, sizeof m->report, fn, err);
    return scm__ok(err);
}
