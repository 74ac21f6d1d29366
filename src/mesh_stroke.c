/* mesh_stroke.c: polylines to the triangles of their stroke, by cairo's
 * rules: a quadrilateral a segment, a join at every inner vertex (and all
 * round a closed subpath: miter, bevelled past the miter limit, round or
 * bevel), caps on open ends (butt, round, square), a subpath of one point
 * a dot for round caps (nothing for others, as in cairo). The
 * pieces overlap where they meet, which opaque paint does not show; the
 * mesh draws translucent strokes through a layer. */
#include <math.h>

#include "internal.h"
#include "mesh.h"

#define PI 3.14159265358979323846

typedef struct stroker {
    scm__mesh_buffer *b;
    const scm__stroke_style *s;
    double h; /* half the width */
    size_t *n_limited;
} stroker;

static void quad(scm__mesh_buffer *b, const double p[8])
{
    uint32_t a = scm__mesh_vertex(b, p[0], p[1]), c = scm__mesh_vertex(b, p[2], p[3]);
    uint32_t d = scm__mesh_vertex(b, p[4], p[5]), e = scm__mesh_vertex(b, p[6], p[7]);
    scm__mesh_triangle(b, a, c, d);
    scm__mesh_triangle(b, a, d, e);
}

/* A fan round (cx, cy) at radius h from direction angle a0 through sweep
 * radians, in chords no farther than the tolerance from the arc. */
static void fan(stroker *st, double cx, double cy, double a0, double sweep)
{
    double h = st->h, tol = st->s->tolerance, step, n;
    uint32_t centre, prev;
    size_t i, count;
    /* a chord of angle step strays h (1 - cos(step / 2)) from its arc */
    step = tol < h ? 2 * acos(1 - tol / h) : PI / 2;
    n = ceil(fabs(sweep) / step);
    if (!(n <= SCM_MESH_MAX_SEGMENTS)) {
        ++*st->n_limited;
        n = SCM_MESH_MAX_SEGMENTS;
    }
    count = n < 1 ? 1 : (size_t)n;
    centre = scm__mesh_vertex(st->b, cx, cy);
    prev = scm__mesh_vertex(st->b, cx + h * cos(a0), cy + h * sin(a0));
    for (i = 1; i <= count; i++) {
        double a = a0 + sweep * (double)i / (double)count;
        uint32_t next = scm__mesh_vertex(st->b, cx + h * cos(a), cy + h * sin(a));
        scm__mesh_triangle(st->b, centre, prev, next);
        prev = next;
    }
}

static void unit(const double *from, const double *to, double d[2])
{
    double dx = to[0] - from[0], dy = to[1] - from[1], len = sqrt(dx * dx + dy * dy);
    d[0] = dx / len;
    d[1] = dy / len;
}

static void segment(stroker *st, const double *a, const double *b)
{
    double d[2], nx, ny, h = st->h, q[8];
    unit(a, b, d);
    nx = -d[1] * h;
    ny = d[0] * h;
    q[0] = a[0] + nx, q[1] = a[1] + ny, q[2] = b[0] + nx, q[3] = b[1] + ny;
    q[4] = b[0] - nx, q[5] = b[1] - ny, q[6] = a[0] - nx, q[7] = a[1] - ny;
    quad(st->b, q);
}

/* The join at p between the segments from prev and to next. */
static void join(stroker *st, const double *prev, const double *p, const double *next)
{
    double d0[2], d1[2], cross, dot, side, h = st->h;
    double a0[2], a1[2];
    uint32_t c, v0, v1;
    unit(prev, p, d0);
    unit(p, next, d1);
    cross = d0[0] * d1[1] - d0[1] * d1[0];
    dot = d0[0] * d1[0] + d0[1] * d1[1];
    if (fabs(cross) < 1e-12 && dot > 0)
        return; /* straight on */
    side = cross > 0 ? -1 : 1; /* the outer side: away from the turn */
    a0[0] = p[0] - side * d0[1] * h, a0[1] = p[1] + side * d0[0] * h;
    a1[0] = p[0] - side * d1[1] * h, a1[1] = p[1] + side * d1[0] * h;
    if (st->s->join == SCM_JOIN_ROUND) {
        double start = atan2(a0[1] - p[1], a0[0] - p[0]);
        double sweep = atan2(a1[1] - p[1], a1[0] - p[0]) - start;
        /* the outer arc, through the direction the path came along */
        while (sweep > PI)
            sweep -= 2 * PI;
        while (sweep < -PI)
            sweep += 2 * PI;
        if (fabs(fabs(sweep) - PI) < 1e-9 &&
            cos(start + sweep / 2) * d0[0] + sin(start + sweep / 2) * d0[1] < 0)
            sweep = -sweep;
        fan(st, p[0], p[1], start, sweep);
        return;
    }
    c = scm__mesh_vertex(st->b, p[0], p[1]);
    v0 = scm__mesh_vertex(st->b, a0[0], a0[1]);
    v1 = scm__mesh_vertex(st->b, a1[0], a1[1]);
    /* cairo's test: the miter's length over the width, 1 / sin(angle / 2),
     * at most the limit */
    if (st->s->join == SCM_JOIN_MITER && 2 <= st->s->miter_limit * st->s->miter_limit * (1 + dot)) {
        double k = side * h / (1 + dot);
        uint32_t m = scm__mesh_vertex(st->b, p[0] - k * (d0[1] + d1[1]), p[1] + k * (d0[0] + d1[0]));
        scm__mesh_triangle(st->b, c, v0, m);
        scm__mesh_triangle(st->b, c, m, v1);
    } else {
        scm__mesh_triangle(st->b, c, v0, v1);
    }
}

/* The cap at end p of an open subpath, e the unit direction out of it. */
static void cap(stroker *st, const double *p, const double e[2])
{
    double h = st->h, mx = -e[1] * h, my = e[0] * h, q[8];
    if (st->s->cap == SCM_CAP_ROUND) {
        fan(st, p[0], p[1], atan2(my, mx), -PI);
    } else if (st->s->cap == SCM_CAP_SQUARE) {
        q[0] = p[0] + mx, q[1] = p[1] + my;
        q[2] = p[0] + mx + e[0] * h, q[3] = p[1] + my + e[1] * h;
        q[4] = p[0] - mx + e[0] * h, q[5] = p[1] - my + e[1] * h;
        q[6] = p[0] - mx, q[7] = p[1] - my;
        quad(st->b, q);
    }
}

/* A subpath of one point: a dot with round caps; nothing with butt or
 * square ones, as cairo draws it (SVG would draw a square). */
static void dot_at(stroker *st, const double *p)
{
    if (st->s->cap == SCM_CAP_ROUND)
        fan(st, p[0], p[1], 0, 2 * PI);
}

static void subpath(stroker *st, const double *xy, size_t n, int closed)
{
    size_t i;
    /* a closed subpath ending where it began closes with no extra segment */
    if (closed && n > 1 && xy[0] == xy[2 * n - 2] && xy[1] == xy[2 * n - 1])
        n--;
    if (n == 1) {
        dot_at(st, xy);
        return;
    }
    for (i = 0; i + 1 < n; i++)
        segment(st, xy + 2 * i, xy + 2 * i + 2);
    for (i = 1; i + 1 < n; i++)
        join(st, xy + 2 * i - 2, xy + 2 * i, xy + 2 * i + 2);
    if (closed) {
        segment(st, xy + 2 * n - 2, xy);
        join(st, xy + 2 * n - 4, xy + 2 * n - 2, xy);
        join(st, xy + 2 * n - 2, xy, xy + 2);
    } else {
        double e[2];
        unit(xy + 2, xy, e);
        cap(st, xy, e);
        unit(xy + 2 * n - 4, xy + 2 * n - 2, e);
        cap(st, xy + 2 * n - 2, e);
    }
}

void scm__stroke(scm__mesh_buffer *b, const scm__polyline *p, const scm__stroke_style *s,
                 size_t *n_limited)
{
    stroker st;
    size_t i, begin = 0;
    st.b = b;
    st.s = s;
    st.h = s->width / 2;
    st.n_limited = n_limited;
    for (i = 0; i < p->n_sub; i++) {
        size_t n = p->ends[i] - begin;
        if (n > 0)
            subpath(&st, p->xy + 2 * begin, n, p->closed[i]);
        begin = p->ends[i];
    }
}
