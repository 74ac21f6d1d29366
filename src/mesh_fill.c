/* mesh_fill.c: polylines to the triangles of their interior, through the
 * GLU tessellator (Debian's libglu1-mesa, SGI's sweep-line code): it
 * honours the nonzero and even-odd rules across any number of contours,
 * holes and self-intersections included, and puts a vertex at every
 * crossing. Built only with GLU (SCM_HAS_GLU). */
#include <stdint.h>

#include <GL/glu.h>

#include "internal.h"
#include "mesh.h"

#ifndef CALLBACK
#define CALLBACK
#endif

struct scm__filler {
    const scm_allocator *alloc;
    GLUtesselator *tess;
    double *coords;      /* x, y, 0 a point: GLU keeps pointers until the end */
    size_t cap_coords;
    /* during a fill */
    scm__mesh_buffer *b;
    uint32_t corner[3];
    int n_corner;
    GLenum error;
};

/* GLU hands vertex data back as pointers: ours are vertex indices + 1. */
static void *as_data(uint32_t v)
{
    return (void *)((uintptr_t)v + 1);
}

static uint32_t as_vertex(void *data)
{
    return (uint32_t)((uintptr_t)data - 1);
}

static void CALLBACK on_begin(GLenum type, void *closure)
{
    scm__filler *f = closure;
    (void)type; /* always GL_TRIANGLES: the edge-flag callback asks for them */
    f->n_corner = 0;
}

static void CALLBACK on_edge_flag(GLboolean flag, void *closure)
{
    (void)flag;
    (void)closure;
}

static void CALLBACK on_vertex(void *data, void *closure)
{
    scm__filler *f = closure;
    f->corner[f->n_corner++] = as_vertex(data);
    if (f->n_corner == 3) {
        scm__mesh_triangle(f->b, f->corner[0], f->corner[1], f->corner[2]);
        f->n_corner = 0;
    }
}

static void CALLBACK on_combine(GLdouble coords[3], void *data[4], GLfloat weight[4],
                                void **out, void *closure)
{
    scm__filler *f = closure;
    (void)data;
    (void)weight;
    /* where edges cross: a new vertex, painted there */
    *out = as_data(scm__mesh_vertex(f->b, coords[0], coords[1]));
}

static void CALLBACK on_error(GLenum code, void *closure)
{
    scm__filler *f = closure;
    if (f->error == 0)
        f->error = code;
}

scm__filler *scm__filler_create(const scm_allocator *a)
{
    scm__filler *f = scm__calloc(a, 1, sizeof *f);
    if (f == NULL)
        return NULL;
    f->alloc = a;
    f->tess = gluNewTess();
    if (f->tess == NULL) {
        scm__free(a, f);
        return NULL;
    }
    gluTessCallback(f->tess, GLU_TESS_BEGIN_DATA, (void(CALLBACK *)(void))on_begin);
    gluTessCallback(f->tess, GLU_TESS_EDGE_FLAG_DATA, (void(CALLBACK *)(void))on_edge_flag);
    gluTessCallback(f->tess, GLU_TESS_VERTEX_DATA, (void(CALLBACK *)(void))on_vertex);
    gluTessCallback(f->tess, GLU_TESS_COMBINE_DATA, (void(CALLBACK *)(void))on_combine);
    gluTessCallback(f->tess, GLU_TESS_ERROR_DATA, (void(CALLBACK *)(void))on_error);
    gluTessNormal(f->tess, 0, 0, 1);
    return f;
}

void scm__filler_destroy(scm__filler *f)
{
    if (f == NULL)
        return;
    gluDeleteTess(f->tess);
    scm__free(f->alloc, f->coords);
    scm__free(f->alloc, f);
}

scm_status scm__fill(scm__filler *f, scm__mesh_buffer *b, const scm__polyline *p,
                     scm_fill_rule rule, scm_error *err)
{
    size_t i, j, begin = 0, first = b->n_vertices;
    if (p->n_points < 3)
        return SCM_OK;
    if (p->n_points > f->cap_coords) {
        double *grown = scm__calloc(f->alloc, p->n_points, 3 * sizeof(double));
        if (grown == NULL)
            return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory for the fill's outline");
        scm__free(f->alloc, f->coords);
        f->coords = grown;
        f->cap_coords = p->n_points;
    }
    /* every outline point a vertex, in order, so GLU's data is an index */
    for (i = 0; i < p->n_points; i++) {
        f->coords[3 * i] = p->xy[2 * i];
        f->coords[3 * i + 1] = p->xy[2 * i + 1];
        f->coords[3 * i + 2] = 0;
        scm__mesh_vertex(b, p->xy[2 * i], p->xy[2 * i + 1]);
    }
    if (b->failure != SCM_OK)
        return b->failure;
    f->b = b;
    f->error = 0;
    gluTessProperty(f->tess, GLU_TESS_WINDING_RULE,
                    rule == SCM_FILL_EVEN_ODD ? GLU_TESS_WINDING_ODD : GLU_TESS_WINDING_NONZERO);
    gluTessBeginPolygon(f->tess, f);
    for (i = 0; i < p->n_sub; i++) {
        gluTessBeginContour(f->tess);
        for (j = begin; j < p->ends[i]; j++)
            gluTessVertex(f->tess, f->coords + 3 * j, as_data((uint32_t)(first + j)));
        gluTessEndContour(f->tess);
        begin = p->ends[i];
    }
    gluTessEndPolygon(f->tess);
    f->b = NULL;
    if (f->error == GLU_OUT_OF_MEMORY)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "the GLU tessellator ran out of memory");
    if (f->error != 0)
        return scm__fail(err, SCM_ERR_NUMERIC, "the GLU tessellator refused the outline: %s",
                         (const char *)gluErrorString(f->error));
    return b->failure;
}
