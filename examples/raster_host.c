/* raster_host.c: a host that draws libscm's display list without cairo, as
 * a game toolkit with its own renderer does. It loads a scene file, tugs a
 * point if asked, flattens every cubic segment into a polyline (within a
 * quarter pixel), fills by scanlines with the item's rule, strokes each
 * segment as a quadrilateral with round joins and caps approximated by
 * discs, and writes a binary PPM image.
 *
 *   raster_host SCENE.json OUT.ppm [WIDTH HEIGHT]
 *
 * It is an example of reading the display list (scm_display_list_item),
 * not a renderer: no antialiasing, group opacity is multiplied into the
 * paths, miter joins are drawn round, dashes are drawn solid and a
 * gradient by its first stop. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm.h>

typedef struct image {
    int width, height;
    unsigned char *rgb;
} image;

typedef struct polyline {
    double *xy;
    size_t n, cap;
    size_t *starts; /* where each subpath begins */
    size_t n_sub, sub_cap;
} polyline;

static int push_point(polyline *p, double x, double y)
{
    if (p->n == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 64;
        double *grown = realloc(p->xy, 2 * cap * sizeof(double));
        if (grown == NULL)
            return 0;
        p->xy = grown;
        p->cap = cap;
    }
    p->xy[2 * p->n] = x;
    p->xy[2 * p->n + 1] = y;
    p->n++;
    return 1;
}

static int begin_subpath(polyline *p)
{
    if (p->n_sub == p->sub_cap) {
        size_t cap = p->sub_cap ? 2 * p->sub_cap : 8;
        size_t *grown = realloc(p->starts, cap * sizeof(size_t));
        if (grown == NULL)
            return 0;
        p->starts = grown;
        p->sub_cap = cap;
    }
    p->starts[p->n_sub++] = p->n;
    return 1;
}

/* A cubic from (x0, y0) through controls to (x3, y3), into segments short
 * enough that the curve stays within a quarter pixel of them: the control
 * polygon's deviation bounds the flattening error (Wang's formula). */
static int flatten_cubic(polyline *p, const double *c, double x0, double y0, double scale)
{
    double ddx = fmax(fabs(x0 - 2 * c[0] + c[2]), fabs(c[0] - 2 * c[2] + c[4]));
    double ddy = fmax(fabs(y0 - 2 * c[1] + c[3]), fabs(c[1] - 2 * c[3] + c[5]));
    double dev = 0.75 * scale * hypot(ddx, ddy); /* 3/4 max second difference */
    int n = (int)ceil(sqrt(dev / 0.25)), i;
    if (n < 1)
        n = 1;
    if (n > 1000)
        n = 1000;
    for (i = 1; i <= n; i++) {
        double t = (double)i / n, u = 1 - t;
        double x = u * u * u * x0 + 3 * u * u * t * c[0] + 3 * u * t * t * c[2] + t * t * t * c[4];
        double y = u * u * u * y0 + 3 * u * u * t * c[1] + 3 * u * t * t * c[3] + t * t * t * c[5];
        if (!push_point(p, x, y))
            return 0;
    }
    return 1;
}

/* The item's path in pixels (view: picture -> pixels, s x + tx). */
static int flatten(const scm_display_item *it, const double view[3], polyline *p)
{
    size_t op, k = 0;
    double x = 0, y = 0;
    p->n = p->n_sub = 0;
    for (op = 0; op < it->n_ops; op++) {
        const double *q = it->points + 2 * k;
        switch (it->ops[op]) {
        case SCM_PATH_MOVE:
            x = view[0] * q[0] + view[1];
            y = view[0] * q[1] + view[2];
            if (!begin_subpath(p) || !push_point(p, x, y))
                return 0;
            k += 1;
            break;
        case SCM_PATH_LINE:
            x = view[0] * q[0] + view[1];
            y = view[0] * q[1] + view[2];
            if (!push_point(p, x, y))
                return 0;
            k += 1;
            break;
        case SCM_PATH_CURVE: {
            double c[6];
            int j;
            for (j = 0; j < 3; j++) {
                c[2 * j] = view[0] * q[2 * j] + view[1];
                c[2 * j + 1] = view[0] * q[2 * j + 1] + view[2];
            }
            if (!flatten_cubic(p, c, x, y, 1.0))
                return 0;
            x = c[4];
            y = c[5];
            k += 3;
            break;
        }
        case SCM_PATH_CLOSE:
            if (p->n_sub > 0) {
                size_t s = p->starts[p->n_sub - 1];
                if (!push_point(p, p->xy[2 * s], p->xy[2 * s + 1]))
                    return 0;
                x = p->xy[2 * s];
                y = p->xy[2 * s + 1];
            }
            break;
        }
    }
    return 1;
}

static void blend(image *im, int x, int y, const double rgba[4], double opacity)
{
    unsigned char *px;
    double a = rgba[3] * opacity;
    int c;
    if (x < 0 || y < 0 || x >= im->width || y >= im->height)
        return;
    px = im->rgb + 3 * ((size_t)y * im->width + x);
    for (c = 0; c < 3; c++) {
        double v = rgba[c] < 0 ? 0 : (rgba[c] > 1 ? 1 : rgba[c]);
        px[c] = (unsigned char)lround(px[c] * (1 - a) + 255 * v * a);
    }
}

/* The item's fill rule over every subpath (each closed back to its start):
 * nonzero, or even-odd (holes). */
static void fill_polygon(image *im, const polyline *p, scm_fill_rule rule,
                         const double rgba[4], double opacity)
{
    int y;
    for (y = 0; y < im->height; y++) {
        double sy = y + 0.5, xs[4096];
        int dirs[4096], n = 0, i, j, x;
        size_t s;
        for (s = 0; s < p->n_sub; s++) {
            size_t a = p->starts[s], b = s + 1 < p->n_sub ? p->starts[s + 1] : p->n, k;
            for (k = a; k < b && n < 4096; k++) {
                size_t next = k + 1 < b ? k + 1 : a; /* closed */
                double x0 = p->xy[2 * k], y0 = p->xy[2 * k + 1];
                double x1 = p->xy[2 * next], y1 = p->xy[2 * next + 1];
                if ((y0 <= sy && y1 > sy) || (y1 <= sy && y0 > sy)) {
                    xs[n] = x0 + (sy - y0) / (y1 - y0) * (x1 - x0);
                    dirs[n++] = y1 > y0 ? 1 : -1;
                }
            }
        }
        for (i = 1; i < n; i++) /* sort crossings by x */
            for (j = i; j > 0 && xs[j - 1] > xs[j]; j--) {
                double tx = xs[j];
                int td = dirs[j];
                xs[j] = xs[j - 1];
                dirs[j] = dirs[j - 1];
                xs[j - 1] = tx;
                dirs[j - 1] = td;
            }
        for (i = 0, j = 0; i + 1 < n; i++) {
            j += dirs[i];
            if (rule == SCM_FILL_EVEN_ODD ? (j & 1) != 0 : j != 0)
                for (x = (int)ceil(xs[i] - 0.5); x + 0.5 <= xs[i + 1]; x++)
                    blend(im, x, y, rgba, opacity);
        }
    }
}

/* Each segment as a band of the stroke's width, discs at the vertices for
 * joins and caps (the band's pixels by distance to the segment). */
static void stroke_polyline(image *im, const polyline *p, double width, const double rgba[4],
                            double opacity)
{
    double r = width / 2 > 0.5 ? width / 2 : 0.5;
    size_t k;
    unsigned char *hit = calloc((size_t)im->width * im->height, 1);
    if (hit == NULL)
        return;
    for (k = 0; k + 1 < p->n; k++) {
        size_t s;
        int skip = 0, x, y;
        double x0 = p->xy[2 * k], y0 = p->xy[2 * k + 1], x1 = p->xy[2 * k + 2],
               y1 = p->xy[2 * k + 3], dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
        for (s = 1; s < p->n_sub; s++)
            skip |= p->starts[s] == k + 1; /* no segment between subpaths */
        if (skip)
            continue;
        for (y = (int)floor(fmin(y0, y1) - r); y <= (int)ceil(fmax(y0, y1) + r); y++)
            for (x = (int)floor(fmin(x0, x1) - r); x <= (int)ceil(fmax(x0, x1) + r); x++) {
                double px = x + 0.5, py = y + 0.5, t, ex, ey;
                if (x < 0 || y < 0 || x >= im->width || y >= im->height)
                    continue;
                t = len2 > 0 ? ((px - x0) * dx + (py - y0) * dy) / len2 : 0;
                t = t < 0 ? 0 : (t > 1 ? 1 : t);
                ex = x0 + t * dx - px;
                ey = y0 + t * dy - py;
                if (ex * ex + ey * ey <= r * r && !hit[(size_t)y * im->width + x]) {
                    hit[(size_t)y * im->width + x] = 1; /* each pixel once a path */
                    blend(im, x, y, rgba, opacity);
                }
            }
    }
    free(hit);
}

/* Fits the list's bounds into the image, as `scm render` does (a margin of
 * 5% of the smaller side). */
static void fit_view(const scm_display_list *dl, const image *im, double view[3])
{
    double box[4], margin = 0.05 * (im->width < im->height ? im->width : im->height), s;
    view[0] = 1;
    view[1] = view[2] = 0;
    if (scm_display_list_bounds(dl, box, NULL) != SCM_OK)
        return;
    s = fmin((im->width - 2 * margin) / fmax(box[2] - box[0], 1e-9),
             (im->height - 2 * margin) / fmax(box[3] - box[1], 1e-9));
    view[0] = s;
    view[1] = im->width / 2.0 - s * (box[0] + box[2]) / 2;
    view[2] = im->height / 2.0 - s * (box[1] + box[3]) / 2;
}

static int draw(const scm_display_list *dl, image *im)
{
    polyline p;
    double view[3], opacity[64];
    size_t i, depth = 0, n = scm_display_list_count(dl);
    memset(&p, 0, sizeof p);
    opacity[0] = 1;
    fit_view(dl, im, view);
    for (i = 0; i < n; i++) {
        scm_display_item it = scm_display_item_init();
        if (scm_display_list_item(dl, i, &it, NULL) != SCM_OK)
            continue;
        if (it.kind == SCM_ITEM_GROUP_BEGIN && depth + 1 < 64) {
            opacity[depth + 1] = opacity[depth] * it.opacity;
            depth++;
        } else if (it.kind == SCM_ITEM_GROUP_END && depth > 0) {
            depth--;
        } else if (it.kind == SCM_ITEM_PATH) {
            double a = opacity[depth] * it.opacity;
            if (!flatten(&it, view, &p)) {
                free(p.xy);
                free(p.starts);
                return 0;
            }
            /* A gradient is drawn in its first stop's colour. */
            const double *fill = it.fill_gradient ? it.fill_gradient->stops[0] + 1
                                                  : it.fill_rgba;
            const double *stroke = it.stroke_gradient ? it.stroke_gradient->stops[0] + 1
                                                      : it.stroke_rgba;
            if (it.fill)
                fill_polygon(im, &p, it.fill_rule, fill, a);
            if (it.stroke)
                stroke_polyline(im, &p, it.stroke_width * view[0], stroke, a);
        }
    }
    free(p.xy);
    free(p.starts);
    return 1;
}

int main(int argc, char **argv)
{
    scm_file *file = NULL;
    scm_display_list *dl = NULL;
    scm_error err;
    image im;
    FILE *out;
    int status = 1;
    if (argc != 3 && argc != 5) {
        fprintf(stderr, "usage: raster_host SCENE.json OUT.ppm [WIDTH HEIGHT]\n");
        return 2;
    }
    im.width = argc == 5 ? atoi(argv[3]) : 256;
    im.height = argc == 5 ? atoi(argv[4]) : 256;
    if (im.width <= 0 || im.height <= 0 || im.width > 8192 || im.height > 8192) {
        fprintf(stderr, "raster_host: WIDTH and HEIGHT from 1 to 8192\n");
        return 2;
    }
    im.rgb = malloc((size_t)im.width * im.height * 3);
    if (im.rgb == NULL)
        return 1;
    memset(im.rgb, 255, (size_t)im.width * im.height * 3); /* white */
    if (scm_file_load(NULL, argv[1], &file, &err) != SCM_OK ||
        scm_display_list_create(NULL, &dl, &err) != SCM_OK ||
        scm_scene_render(scm_file_scene(file), dl, &err) != SCM_OK) {
        fprintf(stderr, "raster_host: %s\n", err.message);
    } else if (!draw(dl, &im)) {
        fprintf(stderr, "raster_host: out of memory\n");
    } else if ((out = fopen(argv[2], "wb")) == NULL) {
        fprintf(stderr, "raster_host: cannot write %s\n", argv[2]);
    } else {
        fprintf(out, "P6\n%d %d\n255\n", im.width, im.height);
        status = fwrite(im.rgb, 3, (size_t)im.width * im.height, out) !=
                         (size_t)im.width * im.height;
        status |= fclose(out) != 0;
        if (status)
            fprintf(stderr, "raster_host: writing %s failed\n", argv[2]);
    }
    scm_display_list_destroy(dl);
    scm_file_destroy(file);
    free(im.rgb);
    return status;
}
