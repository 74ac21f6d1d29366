/* render_cairo.c: the optional cairo backend for display lists. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include "graphic.h"
#include "internal.h"
#include "scm_cairo.h"

scm_render_options scm_render_default_options(void)
{
    scm_render_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.width = o.height = 256;
    o.fit = 1;
    o.margin = 8;
    o.view[0] = o.view[3] = 1;
    return o;
}

/* The rule's name (docs/design.md); scm_render_default_options stays for 0.1's hosts. */
scm_render_options scm_render_options_init(void)
{
    return scm_render_default_options();
}

static void trace(cairo_t *cr, const scm_display_item *it)
{
    size_t i, p = 0;
    cairo_new_path(cr);
    for (i = 0; i < it->n_ops; i++) {
        const double *pt = it->points + 2 * p;
        switch (it->ops[i]) {
        case SCM_PATH_MOVE:
            cairo_move_to(cr, pt[0], pt[1]);
            p += 1;
            break;
        case SCM_PATH_LINE:
            cairo_line_to(cr, pt[0], pt[1]);
            p += 1;
            break;
        case SCM_PATH_CURVE:
            cairo_curve_to(cr, pt[0], pt[1], pt[2], pt[3], pt[4], pt[5]);
            p += 3;
            break;
        case SCM_PATH_CLOSE:
            cairo_close_path(cr);
            break;
        }
    }
}

/* A drawn gradient as a cairo pattern, its stops' alpha times `alpha`. */
static cairo_pattern_t *gradient_pattern(const scm_display_gradient *g, double alpha)
{
    static const cairo_extend_t extends[] = {CAIRO_EXTEND_PAD, CAIRO_EXTEND_REPEAT,
                                             CAIRO_EXTEND_REFLECT};
    const double *p = g->points;
    cairo_pattern_t *pat = g->kind == SCM_GRADIENT_LINEAR
                               ? cairo_pattern_create_linear(p[0], p[1], p[2], p[3])
                               : cairo_pattern_create_radial(p[3], p[4], p[5], p[0], p[1],
                                                             p[2]);
    size_t i;
    for (i = 0; i < g->n_stops; i++)
        cairo_pattern_add_color_stop_rgba(pat, g->stops[i][0], g->stops[i][1], g->stops[i][2],
                                          g->stops[i][3], g->stops[i][4] * alpha);
    cairo_pattern_set_extend(pat, extends[g->extend]);
    return pat;
}

/* Sets a paint as the source: a gradient, else the colour. */
static void set_paint(cairo_t *cr, const scm_display_gradient *g, const double *rgba,
                      double alpha)
{
    if (g != NULL) {
        cairo_pattern_t *pat = gradient_pattern(g, alpha);
        cairo_set_source(cr, pat);
        cairo_pattern_destroy(pat);
    } else {
        cairo_set_source_rgba(cr, rgba[0], rgba[1], rgba[2], rgba[3] * alpha);
    }
}

static void paint_path(cairo_t *cr, const scm_display_item *it)
{
    static const cairo_line_join_t joins[] = {CAIRO_LINE_JOIN_MITER, CAIRO_LINE_JOIN_ROUND,
                                            CAIRO_LINE_JOIN_BEVEL};
    static const cairo_line_cap_t caps[] = {CAIRO_LINE_CAP_BUTT, CAIRO_LINE_CAP_ROUND,
                                          CAIRO_LINE_CAP_SQUARE};
    /* Opacity as a whole when both fill and stroke show, so the stroke's
     * inner half does not darken the fill; else folded into the alpha. */
    int as_group = it->opacity < 1.0 && it->fill && it->stroke;
    double alpha = as_group ? 1.0 : it->opacity;
    if (as_group)
        cairo_push_group(cr);
    trace(cr, it);
    if (it->fill) {
        set_paint(cr, it->fill_gradient, it->fill_rgba, alpha);
        cairo_set_fill_rule(cr, it->fill_rule == SCM_FILL_EVEN_ODD ? CAIRO_FILL_RULE_EVEN_ODD
                                                                   : CAIRO_FILL_RULE_WINDING);
        cairo_fill_preserve(cr);
    }
    if (it->stroke && it->stroke_width > 0) {
        set_paint(cr, it->stroke_gradient, it->stroke_rgba, alpha);
        cairo_set_line_width(cr, it->stroke_width);
        cairo_set_line_join(cr, joins[it->join]);
        cairo_set_line_cap(cr, caps[it->cap]);
        cairo_set_miter_limit(cr, it->miter_limit);
        cairo_set_dash(cr, it->dashes, (int)it->n_dashes, it->dash_offset);
        cairo_stroke_preserve(cr);
    }
    cairo_new_path(cr);
    if (as_group) {
        cairo_pop_group_to_source(cr);
        cairo_paint_with_alpha(cr, it->opacity);
    }
}

/* cairo's failures as statuses: its memory running out, the stream it
 * writes failing (SCM_ERR_IO), and the rest -- a context already in error,
 * what cairo cannot draw -- a refused argument, not reading or writing. */
static scm_status cairo_failure(cairo_status_t cs, const char *fn, scm_error *err)
{
    scm_status st = SCM_ERR_INVALID_ARGUMENT;
    if (cs == CAIRO_STATUS_NO_MEMORY)
        st = SCM_ERR_NO_MEMORY;
    else if (cs == CAIRO_STATUS_WRITE_ERROR || cs == CAIRO_STATUS_READ_ERROR ||
             cs == CAIRO_STATUS_FILE_NOT_FOUND || cs == CAIRO_STATUS_TEMP_FILE_ERROR)
        st = SCM_ERR_IO;
    return scm__fail(err, st, "%s: cairo: %s", fn, cairo_status_to_string(cs));
}

scm_status scm_cairo_draw(const scm_display_list *dl, cairo_t *cr, scm_error *err)
{
    static const char fn[] = "scm_cairo_draw";
    double group_opacity[16];
    size_t i, depth = 0, n;
    cairo_status_t cs;
    SCM__CHECK_PARAM(err, fn, dl, "list");
    SCM__CHECK_ARG(err, fn, cr);
    if ((cs = cairo_status(cr)) != CAIRO_STATUS_SUCCESS)
        return cairo_failure(cs, fn, err);
    cairo_save(cr);
    n = scm_display_list_count(dl);
    for (i = 0; i < n; i++) {
        scm_display_item it = scm_display_item_init();
        scm_display_list_item(dl, i, &it, NULL);
        if (it.kind == SCM_ITEM_PATH) {
            paint_path(cr, &it);
        } else if (it.kind == SCM_ITEM_GROUP_BEGIN && depth < 16) {
            group_opacity[depth++] = it.opacity;
            cairo_push_group(cr);
        } else if (it.kind == SCM_ITEM_GROUP_END && depth > 0) {
            cairo_pop_group_to_source(cr);
            cairo_paint_with_alpha(cr, group_opacity[--depth]);
        }
    }
    cairo_restore(cr);
    if ((cs = cairo_status(cr)) != CAIRO_STATUS_SUCCESS)
        return cairo_failure(cs, fn, err);
    return scm__ok(err);
}

static scm_status read_options(const scm_render_options *in, scm_render_options *o,
                               const char *fn, scm_error *err)
{
    scm_status st;
    *o = scm_render_default_options();
    if ((st = scm__def_read(o, in, sizeof *o, fn, err)) != SCM_OK)
        return st;
    if (o->width <= 0 || o->height <= 0 || o->width > 32768 || o->height > 32768)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: size %d x %d is not in 1 to "
                         "32768", fn, o->width, o->height);
    if (!(o->margin >= 0) || 2 * o->margin >= o->width || 2 * o->margin >= o->height)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: margin %g does not fit %d x %d",
                         fn, o->margin, o->width, o->height);
    return SCM_OK;
}

/* cairo draws only through a view it can invert: a list too large to fit
 * (bounds 1e300 wide scale by 1e-298, whose determinant is 0) is refused
 * here, naming its bounds, rather than by cairo's "invalid matrix". */
static scm_status check_view(const double v[6], int fitted, const scm_display_list *dl,
                             const scm_render_options *o, const char *fn, scm_error *err)
{
    double det = v[0] * v[3] - v[1] * v[2], box[4] = {0, 0, 0, 0};
    int finite = isfinite(det) && det != 0 && isfinite(1 / det), i;
    for (i = 0; i < 6; i++)
        finite = finite && isfinite(v[i]);
    if (finite)
        return SCM_OK;
    if (!fitted)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: view [%g, %g, %g, %g, %g, %g] "
                         "cannot be inverted", fn, v[0], v[1], v[2], v[3], v[4], v[5]);
    scm_display_list_bounds(dl, box, NULL);
    return scm__fail(err, SCM_ERR_LIMIT, "%s: the picture's bounds [%g, %g, %g, %g] are too "
                     "large or too small to fit into %d x %d", fn, box[0], box[1], box[2],
                     box[3], o->width, o->height);
}

/* Background, view transform (fit or given), then the list. */
static scm_status draw_view(const scm_display_list *dl, cairo_t *cr,
                            const scm_render_options *o, const char *fn, scm_error *err)
{
    double fit[6];
    /* an empty list has no bounds to fit and draws nothing anyway */
    int fitted =
        o->fit && scm_display_list_fit(dl, o->width, o->height, o->margin, fit, NULL) == SCM_OK;
    const double *v = fitted ? fit : o->view;
    cairo_matrix_t m;
    scm_status st = check_view(v, fitted, dl, o, fn, err);
    if (st != SCM_OK)
        return st;
    cairo_set_source_rgba(cr, o->background[0], o->background[1], o->background[2],
                          o->background[3]);
    cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
    cairo_paint(cr);
    cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
    cairo_matrix_init(&m, v[0], v[1], v[2], v[3], v[4], v[5]);
    cairo_transform(cr, &m);
    return scm_cairo_draw(dl, cr, err);
}

typedef struct stream {
    scm_write_fn fn;
    void *closure;
} stream;

static cairo_status_t to_stream(void *closure, const unsigned char *data, unsigned int len)
{
    stream *s = closure;
    return s->fn(s->closure, data, len) == 0 ? CAIRO_STATUS_SUCCESS
                                             : CAIRO_STATUS_WRITE_ERROR;
}

scm_status scm_cairo_write(const scm_display_list *dl, scm_image_format format,
                           const scm_render_options *opts, scm_write_fn fn, void *closure,
                           scm_error *err)
{
    static const char fn_name[] = "scm_cairo_write";
    scm_render_options o;
    cairo_surface_t *surface;
    cairo_t *cr;
    cairo_status_t cs;
    stream out;
    scm_status st;
    SCM__CHECK_PARAM(err, fn_name, dl, "list");
    SCM__CHECK_ARG(err, fn_name, fn);
    st = read_options(opts, &o, fn_name, err);
    if (st != SCM_OK)
        return st;
    out.fn = fn;
    out.closure = closure;
    switch (format) {
    case SCM_FORMAT_PNG:
        surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, o.width, o.height);
        break;
    case SCM_FORMAT_SVG:
        surface = cairo_svg_surface_create_for_stream(to_stream, &out, o.width, o.height);
        break;
    case SCM_FORMAT_PDF:
        surface = cairo_pdf_surface_create_for_stream(to_stream, &out, o.width, o.height);
        break;
    default:
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: unknown image format %d",
                         fn_name, (int)format);
    }
    cr = cairo_create(surface);
    st = draw_view(dl, cr, &o, fn_name, err);
    cairo_destroy(cr);
    if (st == SCM_OK && format == SCM_FORMAT_PNG) {
        cs = cairo_surface_write_to_png_stream(surface, to_stream, &out);
        if (cs != CAIRO_STATUS_SUCCESS)
            st = cairo_failure(cs, fn_name, err);
    }
    cairo_surface_finish(surface); /* vector formats write out here */
    cs = cairo_surface_status(surface);
    if (st == SCM_OK && cs != CAIRO_STATUS_SUCCESS)
        st = cairo_failure(cs, fn_name, err);
    cairo_surface_destroy(surface);
    return st == SCM_OK ? scm__ok(err) : st;
}

static int to_file(void *closure, const unsigned char *data, size_t len)
{
    return fwrite(data, 1, len, (FILE *)closure) == len ? 0 : 1;
}

typedef struct image_job {
    const scm_display_list *dl;
    scm_image_format format;
    const scm_render_options *opts;
} image_job;

static scm_status image_body(void *closure, FILE *out, scm_error *err)
{
    const image_job *job = closure;
    return scm_cairo_write(job->dl, job->format, job->opts, to_file, out, err);
}

scm_status scm_cairo_write_file(const scm_display_list *dl, scm_image_format format,
                                const char *path, const scm_render_options *opts,
                                scm_error *err)
{
    static const char fn[] = "scm_cairo_write_file";
    image_job job;
    scm_render_options o;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, dl, "list");
    SCM__CHECK_ARG(err, fn, path);
    /* Every option is checked before the temporary file is made: a refused
     * one is the option's error, wherever path points, and leaves nothing. */
    if ((st = read_options(opts, &o, fn, err)) != SCM_OK)
        return st;
    if (format != SCM_FORMAT_PNG && format != SCM_FORMAT_SVG && format != SCM_FORMAT_PDF)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: unknown image format %d", fn,
                         (int)format);
    job.dl = dl;
    job.format = format;
    job.opts = &o;
    st = scm__write_file(scm__display_list_allocator(dl), path, image_body, &job, fn, err);
    return st == SCM_OK ? st : scm__within(err, st, fn);
}

scm_status scm_cairo_render_rgba(const scm_display_list *dl, const scm_render_options *opts,
                                 unsigned char *rgba, size_t len, scm_error *err)
{
    static const char fn[] = "scm_cairo_render_rgba";
    scm_render_options o;
    cairo_surface_t *surface;
    cairo_t *cr;
    scm_status st;
    int x, y, stride;
    const unsigned char *data;
    SCM__CHECK_PARAM(err, fn, dl, "list");
    SCM__CHECK_ARG(err, fn, rgba);
    st = read_options(opts, &o, fn, err);
    if (st != SCM_OK)
        return st;
    if (len != (size_t)o.width * (size_t)o.height * 4)
        return scm__fail(err, SCM_ERR_SIZE, "%s: %d x %d x 4 = %zu bytes needed, buffer "
                         "holds %zu", fn, o.width, o.height,
                         (size_t)o.width * (size_t)o.height * 4, len);
    surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, o.width, o.height);
    cr = cairo_create(surface);
    st = draw_view(dl, cr, &o, fn, err);
    cairo_destroy(cr);
    cairo_surface_flush(surface);
    if (st == SCM_OK && cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS)
        st = cairo_failure(cairo_surface_status(surface), fn, err);
    if (st == SCM_OK) {
        /* cairo's ARGB32: native-endian premultiplied words; unpremultiply. */
        data = cairo_image_surface_get_data(surface);
        stride = cairo_image_surface_get_stride(surface);
        for (y = 0; y < o.height; y++)
            for (x = 0; x < o.width; x++) {
                uint32_t px;
                unsigned a, r, g, b;
                unsigned char *out = rgba + 4 * ((size_t)y * o.width + x);
                memcpy(&px, data + (size_t)y * stride + 4 * x, 4);
                a = px >> 24, r = (px >> 16) & 255, g = (px >> 8) & 255, b = px & 255;
                out[0] = (unsigned char)(a ? (r * 255 + a / 2) / a : 0);
                out[1] = (unsigned char)(a ? (g * 255 + a / 2) / a : 0);
                out[2] = (unsigned char)(a ? (b * 255 + a / 2) / a : 0);
                out[3] = (unsigned char)a;
            }
    }
    cairo_surface_destroy(surface);
    return st == SCM_OK ? scm__ok(err) : st;
}
