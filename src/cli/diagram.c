/* diagram.c: state-space diagrams for scm-view (diagram.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "diagram.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- layout ------------------------------------------------------------ */

/* scm_complex_layout's label box for symbol i (scm_complex.h), in layout
 * units: x0, y0, x1, y1. */
static void layout_box(const double *p, const char *name, double *box)
{
    size_t chars = 0;
    const unsigned char *c;
    double w;
    for (c = (const unsigned char *)name; *c != '\0'; c++)
        chars += (*c & 0xC0) != 0x80; /* code points, as the library counts */
    w = (double)(chars < 2 ? 2 : chars) * SCM_LAYOUT_LABEL_CHAR;
    box[0] = p[0] - w / 2;
    box[1] = p[1] - SCM_LAYOUT_LABEL_HEIGHT / 4;
    box[2] = p[0] + w / 2;
    box[3] = p[1] + 1.25 * SCM_LAYOUT_LABEL_HEIGHT;
}

/* Scales the layout into the cell below its title, keeping the aspect
 * ratio: the label boxes, not only the dots, are fitted, so no name leaves
 * the cell. */
static void fit_cell(diagram *d, const scm_complex *c)
{
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, box[4], w, h, o[2];
    size_t i, a;
    for (i = 0; i < d->n_symbols; i++) {
        layout_box(d->pos[i], scm_complex_symbol_name(c, i), box);
        for (a = 0; a < 2; a++) {
            lo[a] = fmin(lo[a], box[a]);
            hi[a] = fmax(hi[a], box[a + 2]);
        }
    }
    w = fmax(d->cell[2] - 2 * DIAGRAM_PAD, 0);
    h = fmax(d->cell[3] - DIAGRAM_TITLE - 2 * DIAGRAM_PAD, 0);
    d->scale = fmin(w / fmax(hi[0] - lo[0], 1e-9), h / fmax(hi[1] - lo[1], 1e-9));
    o[0] = d->cell[0] + DIAGRAM_PAD + (w - d->scale * (hi[0] - lo[0])) / 2 - d->scale * lo[0];
    o[1] = d->cell[1] + DIAGRAM_TITLE + DIAGRAM_PAD + (h - d->scale * (hi[1] - lo[1])) / 2 -
           d->scale * lo[1];
    for (i = 0; i < d->n_symbols; i++)
        for (a = 0; a < 2; a++)
            d->pos[i][a] = o[a] + d->scale * d->pos[i][a];
}

void diagrams_free(diagrams *dg)
{
    size_t i;
    for (i = 0; i < dg->n; i++)
        free(dg->d[i].pos);
    free(dg->d);
    dg->d = NULL;
    dg->n = 0;
}

void diagrams_layout(diagrams *dg, const scm_scene *sc, double x, double y, double w,
                     double h)
{
    size_t n = scm_scene_factor_count(sc), i, cols = n > 6 ? 2 : 1;
    size_t rows = (n + cols - 1) / (cols ? cols : 1);
    diagrams_free(dg);
    dg->d = calloc(n + 1, sizeof *dg->d);
    if (dg->d == NULL)
        return;
    for (i = 0; i < n; i++) {
        diagram *d = &dg->d[dg->n];
        const scm_complex *c = scm_scene_factor_complex(sc, i);
        d->factor = i;
        d->n_symbols = scm_complex_symbol_count(c);
        d->pos = calloc(d->n_symbols + 1, sizeof *d->pos);
        if (d->pos == NULL)
            break;
        d->cell[0] = x + w * (double)(i % cols) / (double)cols;
        d->cell[1] = y + h * (double)(i / cols) / (double)rows;
        d->cell[2] = w / (double)cols;
        d->cell[3] = h / (double)rows;
        if (scm_complex_layout(c, &d->pos[0][0], 2 * d->n_symbols, NULL) != SCM_OK) {
            free(d->pos); /* past the layout's limit: no diagram for this factor */
            continue;
        }
        fit_cell(d, c);
        dg->n++;
    }
}

/* ---- drawing ----------------------------------------------------------- */

/* The simplex's symbols in angular order about their centroid (a filled
 * polygon, for simplices of three or more). */
static size_t hull_order(const diagram *d, const size_t *sym, size_t size, size_t *out)
{
    double cx = 0, cy = 0, ang[64];
    size_t i, j;
    if (size > 64)
        size = 64;
    for (i = 0; i < size; i++) {
        cx += d->pos[sym[i]][0] / (double)size;
        cy += d->pos[sym[i]][1] / (double)size;
    }
    for (i = 0; i < size; i++) {
        out[i] = sym[i];
        ang[i] = atan2(d->pos[sym[i]][1] - cy, d->pos[sym[i]][0] - cx);
    }
    for (i = 1; i < size; i++) /* insertion sort: a handful */
        for (j = i; j > 0 && ang[j - 1] > ang[j]; j--) {
            double ta = ang[j];
            size_t ts = out[j];
            ang[j] = ang[j - 1], out[j] = out[j - 1];
            ang[j - 1] = ta, out[j - 1] = ts;
        }
    return size;
}

void diagram_label_place(const diagram *d, const char *name, size_t i, cairo_t *cr,
                         diagram_label *out)
{
    double layout_units[2], room[4], size, top;
    cairo_text_extents_t e;
    int k;
    /* The symbol's box in pixels: its layout box scaled about the dot. */
    layout_units[0] = layout_units[1] = 0;
    layout_box(layout_units, name, room);
    for (k = 0; k < 4; k++)
        room[k] = d->pos[i][k % 2] + d->scale * room[k];
    top = d->pos[i][1] + d->scale * SCM_LAYOUT_LABEL_HEIGHT / 4; /* below the dot */
    size = fmin(DIAGRAM_FONT, d->scale * SCM_LAYOUT_LABEL_HEIGHT);
    for (k = 0; k < 6; k++) { /* extents are nearly linear in the size */
        double ink_top, ink_bottom, over;
        cairo_set_font_size(cr, size);
        cairo_text_extents(cr, name, &e);
        ink_top = top + 0.76 * size + e.y_bearing;
        ink_bottom = ink_top + e.height;
        over = fmax(e.width / (room[2] - room[0]),
                    fmax((ink_bottom - top) / (room[3] - top), (top - ink_top) / (top - room[1])));
        if (over <= 1)
            break;
        size *= 0.999 / over;
    }
    out->size = size;
    out->x = d->pos[i][0] - e.width / 2 - e.x_bearing;
    out->y = top + 0.76 * size;
    out->box[0] = out->x + e.x_bearing;
    out->box[1] = out->y + e.y_bearing;
    out->box[2] = out->box[0] + e.width;
    out->box[3] = out->box[1] + e.height;
}

static void draw_one(const diagram *d, const scm_scene *sc, int locked, cairo_t *cr)
{
    const scm_complex *c = scm_scene_factor_complex(sc, d->factor);
    size_t s, i, simplex, size;
    const size_t *sym;
    double w[256], dot[2] = {0, 0};
    cairo_set_source_rgba(cr, locked ? 0.93 : 0.97, 0.96, locked ? 0.9 : 0.97, 1);
    cairo_rectangle(cr, d->cell[0] + 2, d->cell[1] + 2, d->cell[2] - 4, d->cell[3] - 4);
    cairo_fill(cr);
    for (s = 0; s < scm_complex_simplex_count(c); s++) {
        size_t order[64], n;
        sym = scm_complex_simplex_symbols(c, s, &size);
        n = hull_order(d, sym, size, order);
        cairo_new_path(cr);
        for (i = 0; i < n; i++)
            cairo_line_to(cr, d->pos[order[i]][0], d->pos[order[i]][1]);
        cairo_close_path(cr);
        cairo_set_source_rgba(cr, 0.55, 0.7, 0.9, size >= 3 ? 0.35 : 0);
        cairo_fill_preserve(cr);
        cairo_set_source_rgba(cr, 0.35, 0.45, 0.6, 1);
        cairo_set_line_width(cr, 1.2);
        cairo_stroke(cr);
    }
    for (i = 0; i < d->n_symbols; i++) {
        cairo_new_path(cr);
        cairo_arc(cr, d->pos[i][0], d->pos[i][1], 2.5, 0, 2 * M_PI);
        cairo_set_source_rgba(cr, 0.3, 0.35, 0.45, 1);
        cairo_fill(cr);
    }
    for (i = 0; i < d->n_symbols; i++) {
        diagram_label l;
        const char *name = scm_complex_symbol_name(c, i);
        diagram_label_place(d, name, i, cr, &l);
        cairo_set_font_size(cr, l.size);
        cairo_new_path(cr);
        cairo_move_to(cr, l.x, l.y);
        cairo_text_path(cr, name);
        /* A halo of the cell's colour: the name reads over the edges. */
        cairo_set_source_rgba(cr, locked ? 0.93 : 0.97, 0.96, locked ? 0.9 : 0.97, 0.85);
        cairo_set_line_width(cr, 2.5);
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        cairo_stroke_preserve(cr);
        cairo_set_source_rgba(cr, 0.25, 0.3, 0.4, 1);
        cairo_fill(cr);
    }
    if (d->n_symbols <= 256 &&
        scm_scene_get_factor(sc, d->factor, &simplex, w, d->n_symbols, NULL) == SCM_OK)
        for (i = 0; i < d->n_symbols; i++) {
            dot[0] += w[i] * d->pos[i][0];
            dot[1] += w[i] * d->pos[i][1];
        }
    cairo_new_path(cr);
    cairo_arc(cr, dot[0], dot[1], 5, 0, 2 * M_PI);
    cairo_set_source_rgba(cr, 0.9, 0.3, 0.1, 1);
    cairo_fill(cr);
    cairo_set_source_rgba(cr, 0.15, 0.15, 0.15, 1);
    cairo_set_font_size(cr, 11);
    cairo_move_to(cr, d->cell[0] + 6, d->cell[1] + 14);
    cairo_show_text(cr, scm_scene_factor_name(sc, d->factor));
    if (locked)
        cairo_show_text(cr, " (locked)");
}

void diagrams_draw(const diagrams *dg, const scm_scene *sc, unsigned long locked, cairo_t *cr)
{
    size_t i;
    for (i = 0; i < dg->n; i++)
        draw_one(&dg->d[i], sc, dg->d[i].factor < 64 && (locked >> dg->d[i].factor & 1), cr);
}

/* ---- clicks back into states ------------------------------------------- */

/* The point of segment or triangle (k = 2 or 3 corners) nearest q, as
 * weights on the corners; returns its distance. */
static double nearest(const double (*corner)[2], size_t k, const double *q, double *w)
{
    if (k == 1) {
        w[0] = 1;
        return hypot(q[0] - corner[0][0], q[1] - corner[0][1]);
    }
    if (k == 2) {
        double dx = corner[1][0] - corner[0][0], dy = corner[1][1] - corner[0][1];
        double t = ((q[0] - corner[0][0]) * dx + (q[1] - corner[0][1]) * dy) /
                   fmax(dx * dx + dy * dy, 1e-12);
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
        w[0] = 1 - t, w[1] = t;
        return hypot(q[0] - corner[0][0] - t * dx, q[1] - corner[0][1] - t * dy);
    }
    {
        /* Inside the triangle: barycentric; outside: the nearest edge. */
        double x1 = corner[1][0] - corner[0][0], y1 = corner[1][1] - corner[0][1];
        double x2 = corner[2][0] - corner[0][0], y2 = corner[2][1] - corner[0][1];
        double qx = q[0] - corner[0][0], qy = q[1] - corner[0][1];
        double det = x1 * y2 - x2 * y1, a, b, best = 1e300, ew[2];
        size_t e;
        if (fabs(det) > 1e-12) {
            a = (qx * y2 - x2 * qy) / det;
            b = (x1 * qy - qx * y1) / det;
            if (a >= 0 && b >= 0 && a + b <= 1) {
                w[0] = 1 - a - b, w[1] = a, w[2] = b;
                return 0;
            }
        }
        for (e = 0; e < 3; e++) {
            double seg[2][2], d;
            size_t u = e, v = (e + 1) % 3;
            memcpy(seg[0], corner[u], sizeof seg[0]);
            memcpy(seg[1], corner[v], sizeof seg[1]);
            d = nearest((const double (*)[2])seg, 2, q, ew);
            if (d < best) {
                best = d;
                w[0] = w[1] = w[2] = 0;
                w[u] = ew[0];
                w[v] = ew[1];
            }
        }
        return best;
    }
}

/* The best point so far of a factor's complex for a click. */
typedef struct pick {
    double q[2], dist, w[64];
    size_t simplex;
} pick;

/* Tries the face of simplex s (symbols sym, size of them) whose corners
 * are the k positions `at` in it. */
static void try_face(const diagram *d, const size_t *sym, size_t size, size_t s,
                     const size_t *at, size_t k, pick *best)
{
    double corner[3][2], w[3], dist;
    size_t j;
    for (j = 0; j < k; j++)
        memcpy(corner[j], d->pos[sym[at[j]]], sizeof corner[j]);
    dist = nearest((const double (*)[2])corner, k, best->q, w);
    if (dist >= best->dist)
        return;
    best->dist = dist;
    best->simplex = s;
    memset(best->w, 0, size * sizeof *best->w);
    for (j = 0; j < k; j++)
        best->w[at[j]] = w[j];
}

void diagrams_set(const diagrams *dg, scm_scene *sc, size_t f, double x, double y)
{
    const diagram *d = NULL;
    const scm_complex *c;
    size_t i, s, size;
    pick best;
    for (i = 0; i < dg->n; i++)
        if (dg->d[i].factor == f)
            d = &dg->d[i];
    if (d == NULL)
        return;
    c = scm_scene_factor_complex(sc, f);
    best.q[0] = x, best.q[1] = y;
    best.dist = 1e300;
    best.simplex = 0;
    for (s = 0; s < scm_complex_simplex_count(c); s++) {
        const size_t *sym = scm_complex_simplex_symbols(c, s, &size);
        size_t at[3] = {0, 1, 2}, a, b, e;
        if (size > 64)
            continue;
        if (size <= 3) {
            try_face(d, sym, size, s, at, size, &best);
            continue;
        }
        /* Four corners or more: flattened, the best of its triangles. */
        for (a = 0; a < size; a++)
            for (b = a + 1; b < size; b++)
                for (e = b + 1; e < size; e++) {
                    at[0] = a, at[1] = b, at[2] = e;
                    try_face(d, sym, size, s, at, 3, &best);
                }
    }
    scm_complex_simplex_symbols(c, best.simplex, &size);
    scm_scene_set_factor(sc, f, best.simplex, best.w, size, NULL);
}

int diagrams_click(const diagrams *dg, scm_scene *sc, double x, double y)
{
    size_t i;
    for (i = 0; i < dg->n; i++) {
        const double *cell = dg->d[i].cell;
        if (x >= cell[0] && x < cell[0] + cell[2] && y >= cell[1] && y < cell[1] + cell[3]) {
            diagrams_set(dg, sc, dg->d[i].factor, x, y);
            return (int)dg->d[i].factor;
        }
    }
    return -1;
}
