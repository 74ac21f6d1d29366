/* test_render.c: the cairo backend against reference images. Each scene is
 * rendered to PNG and compared with tests/reference/NAME.png: a pixel
 * differs when a channel is off by more than TOLERANCE, and at most BUDGET
 * of the pixels may differ. On failure NAME-diff.png (differing pixels in
 * red) lands beside the rendered image in the output folder.
 *
 * Usage: test_render REFERENCE_DIR OUTPUT_DIR. With SCM_UPDATE_REFERENCES=1
 * in the environment the rendered images replace the references (look at
 * them before committing). */
#include "support.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm_cairo.h>

#include "scenes.h"

#define SIZE 96
#define TOLERANCE 8
#define BUDGET 0.005

static const char *reference_dir, *output_dir;

static scm_display_list *render(const scene *s)
{
    scm_display_list *dl = NULL;
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_graphic_render(s->graphic, s->config, s->n_config,
                                 s->n_order ? s->order : NULL, s->n_order, dl, NULL));
    return dl;
}

static scm_render_options options(const scene *s)
{
    scm_render_options o = scm_render_default_options();
    o.width = o.height = SIZE;
    o.fit = s->fit; /* most scenes are drawn in pixel units */
    o.margin = 4;
    o.background[0] = o.background[1] = o.background[2] = o.background[3] = 1.0;
    return o;
}

static int channel_off(uint32_t a, uint32_t b, int shift)
{
    int ca = (int)((a >> shift) & 255), cb = (int)((b >> shift) & 255);
    return abs(ca - cb) > TOLERANCE;
}

static void compare(const char *name, const char *rendered, const char *reference)
{
    cairo_surface_t *got = cairo_image_surface_create_from_png(rendered);
    cairo_surface_t *want = cairo_image_surface_create_from_png(reference);
    cairo_surface_t *diff;
    int x, y, w, h, differing = 0;
    char path[1024];
    if (cairo_surface_status(want) != CAIRO_STATUS_SUCCESS)
        fail_msg("%s: no reference image %s (render it with SCM_UPDATE_REFERENCES=1)",
                 name, reference);
    assert_int_equal(cairo_surface_status(got), CAIRO_STATUS_SUCCESS);
    w = cairo_image_surface_get_width(got);
    h = cairo_image_surface_get_height(got);
    assert_int_equal(w, cairo_image_surface_get_width(want));
    assert_int_equal(h, cairo_image_surface_get_height(want));
    diff = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    cairo_surface_flush(got);
    cairo_surface_flush(want);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            uint32_t a, b, mark;
            memcpy(&a, cairo_image_surface_get_data(got) +
                           y * cairo_image_surface_get_stride(got) + 4 * x, 4);
            memcpy(&b, cairo_image_surface_get_data(want) +
                           y * cairo_image_surface_get_stride(want) + 4 * x, 4);
            mark = 0xffffffffu;
            if (channel_off(a, b, 0) || channel_off(a, b, 8) || channel_off(a, b, 16) ||
                channel_off(a, b, 24)) {
                differing++;
                mark = 0xffff0000u;
            }
            memcpy(cairo_image_surface_get_data(diff) + y * cairo_image_surface_get_stride(diff) +
                       4 * x,
                   &mark, 4);
        }
    cairo_surface_mark_dirty(diff);
    if (differing > BUDGET * w * h) {
        snprintf(path, sizeof path, "%s/%s-diff.png", output_dir, name);
        cairo_surface_write_to_png(diff, path);
        fail_msg("%s: %d of %d pixels differ from %s by more than %d (budget %.1f%%); "
                 "see %s", name, differing, w * h, reference, TOLERANCE, 100 * BUDGET, path);
    }
    cairo_surface_destroy(diff);
    cairo_surface_destroy(got);
    cairo_surface_destroy(want);
}

static void scenes_match_their_references(void **unused)
{
    const char *update = getenv("SCM_UPDATE_REFERENCES");
    size_t i;
    (void)unused;
    for (i = 0; i < scene_count(); i++) {
        scene s;
        scm_display_list *dl;
        scm_render_options o;
        char rendered[1024], reference[1024];
        scene_build(i, &s);
        o = options(&s);
        dl = render(&s);
        snprintf(rendered, sizeof rendered, "%s/%s.png", output_dir, s.name);
        snprintf(reference, sizeof reference, "%s/%s.png", reference_dir, s.name);
        expect_ok(scm_cairo_write_file(dl, SCM_FORMAT_PNG,
                                       update && *update == '1' ? reference : rendered, &o,
                                       NULL));
        if (!(update && *update == '1'))
            compare(s.name, rendered, reference);
        scm_display_list_destroy(dl);
        scene_free(&s);
    }
}

static void z_order_switches_at_the_zone_boundary(void **unused)
{
    /* The overlap's colour: red on top in zone 0, blue in zone 1. */
    scene s;
    unsigned char px[SIZE * SIZE * 4];
    scm_render_options o;
    int zone;
    (void)unused;
    for (zone = 0; zone < 2; zone++) {
        scm_display_list *dl;
        const unsigned char *at;
        scene_build(3 + (size_t)zone, &s);
        o = options(&s);
        dl = render(&s);
        expect_ok(scm_cairo_render_rgba(dl, &o, px, sizeof px, NULL));
        at = px + 4 * (45 * SIZE + 40); /* inside both squares */
        if (zone == 0)
            assert_true(at[0] > 180 && at[2] < 60);
        else
            assert_true(at[2] > 180 && at[0] < 60);
        assert_int_equal(at[3], 255);
        scm_display_list_destroy(dl);
        scene_free(&s);
    }
}

static int count_bytes(void *closure, const unsigned char *data, size_t len)
{
    (void)data;
    *(size_t *)closure += len;
    return 0;
}

static int refuse(void *closure, const unsigned char *data, size_t len)
{
    (void)closure;
    (void)data;
    (void)len;
    return 1;
}

static void streams_fit_and_errors(void **unused)
{
    scene s;
    scm_display_list *dl;
    scm_render_options o = scm_render_default_options();
    size_t bytes = 0;
    unsigned char small[4 * 4];
    scm_error err;
    (void)unused;
    scene_build(6, &s); /* the arm, fitted into the view */
    dl = render(&s);
    expect_ok(scm_cairo_write(dl, SCM_FORMAT_PNG, &o, count_bytes, &bytes, NULL));
    assert_true(bytes > 1000);
    bytes = 0;
    expect_ok(scm_cairo_write(dl, SCM_FORMAT_SVG, NULL, count_bytes, &bytes, NULL));
    assert_true(bytes > 500);
    expect_error(&err, scm_cairo_write(dl, SCM_FORMAT_PDF, NULL, refuse, NULL, &err),
                 SCM_ERR_IO, "cairo");
    expect_error(&err, scm_cairo_write(dl, (scm_image_format)7, NULL, count_bytes, &bytes,
                                       &err),
                 SCM_ERR_INVALID_ARGUMENT, "unknown image format 7");
    o.width = 0;
    expect_error(&err, scm_cairo_write(dl, SCM_FORMAT_PNG, &o, count_bytes, &bytes, &err),
                 SCM_ERR_INVALID_ARGUMENT, "size 0 x 256");
    o = scm_render_default_options();
    o.margin = 200;
    expect_error(&err, scm_cairo_write(dl, SCM_FORMAT_PNG, &o, count_bytes, &bytes, &err),
                 SCM_ERR_INVALID_ARGUMENT, "margin");
    o = scm_render_default_options();
    o.width = o.height = 2;
    o.margin = 0;
    expect_error(&err, scm_cairo_render_rgba(dl, &o, small, 15, &err), SCM_ERR_SIZE,
                 "16 bytes");
    expect_error(&err, scm_cairo_write_file(dl, SCM_FORMAT_PNG, "/nonexistent/dir/x.png",
                                            NULL, &err),
                 SCM_ERR_IO, "cannot open");
    scm_display_list_destroy(dl);
    scene_free(&s);
}

/* How many entries of output_dir begin with prefix. */
static int entries_starting(const char *prefix)
{
    DIR *d = opendir(output_dir);
    struct dirent *e;
    int n = 0;
    assert_non_null(d);
    while ((e = readdir(d)) != NULL)
        n += strncmp(e->d_name, prefix, strlen(prefix)) == 0;
    closedir(d);
    return n;
}

/* A refused option or format is the option's error before any file is
 * touched: where the folder cannot hold a temporary file (it does not
 * exist: independent of permissions, root included) it was an I/O error,
 * and where it can, nothing is left beside the target. */
static void write_file_checks_options_first(void **unused)
{
    scene s;
    scm_display_list *dl;
    scm_render_options bad_size = scm_render_default_options(),
                       bad_margin = scm_render_default_options();
    char beside[1024];
    const char *paths[2];
    int i;
    scm_error err;
    (void)unused;
    bad_size.width = 0;
    bad_margin.margin = 200;
    snprintf(beside, sizeof beside, "%s/refused-option.png", output_dir);
    paths[0] = "/nonexistent/dir/x.png";
    paths[1] = beside;
    scene_build(6, &s);
    dl = render(&s);
    for (i = 0; i < 2; i++) {
        expect_error(&err, scm_cairo_write_file(dl, SCM_FORMAT_PNG, paths[i], &bad_size, &err),
                     SCM_ERR_INVALID_ARGUMENT, "scm_cairo_write_file: size 0 x 256");
        expect_error(&err, scm_cairo_write_file(dl, SCM_FORMAT_SVG, paths[i], &bad_margin,
                                                &err),
                     SCM_ERR_INVALID_ARGUMENT, "scm_cairo_write_file: margin 200");
        expect_error(&err, scm_cairo_write_file(dl, (scm_image_format)7, paths[i], NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "scm_cairo_write_file: unknown image format 7");
    }
    assert_int_equal(entries_starting("refused-option.png"), 0);
    scm_display_list_destroy(dl);
    scene_free(&s);
}

/* A list of one stroked line from (x0, y0) to (x1, y1). */
static scm_display_list *line_list(double x0, double y0, double x1, double y1)
{
    static const scm_path_op ops[] = {SCM_PATH_MOVE, SCM_PATH_LINE};
    scm_binding pts[4];
    scm_path_def d = scm_path_def_init();
    scm_graphic *g = NULL;
    scm_display_list *dl = NULL;
    int i;
    pts[0] = scm_const(x0), pts[1] = scm_const(y0), pts[2] = scm_const(x1),
    pts[3] = scm_const(y1);
    d.n_ops = 2;
    d.ops = ops;
    d.n_points = 2;
    d.points = pts;
    d.stroke = 1;
    d.stroke_width = scm_const(1);
    for (i = 0; i < 4; i++)
        d.stroke_rgba[i] = scm_const(i == 3);
    expect_ok(scm_graphic_create(NULL, 0, &g, NULL));
    expect_ok(scm_graphic_add_path(g, &d, NULL, NULL));
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_graphic_render(g, NULL, 0, NULL, 0, dl, NULL));
    scm_graphic_destroy(g);
    return dl;
}

/* What cairo cannot draw is a refused argument or a limit, not a failed
 * write (scm render exits 1 for it, 3 only when the file fails): bounds
 * too wide to fit (the fitted scale's determinant underflows to 0), a view
 * that cannot be inverted, a context already in error. */
static void undrawable_lists_are_refused_not_io(void **unused)
{
    scm_display_list *huge = line_list(-1e300, 0, 3e300, 3e300), *fine = line_list(0, 0, 9, 9);
    scm_render_options o = scm_render_default_options();
    unsigned char rgba[256 * 256 * 4];
    size_t bytes = 0;
    int format;
    scm_error err;
    cairo_surface_t *surface;
    cairo_t *cr;
    (void)unused;
    for (format = SCM_FORMAT_PNG; format <= SCM_FORMAT_PDF; format++)
        expect_error(&err, scm_cairo_write(huge, (scm_image_format)format, NULL, count_bytes,
                                           &bytes, &err),
                     SCM_ERR_LIMIT, "scm_cairo_write: the picture's bounds [-1e+300, ",
                     "too large or too small to fit into 256 x 256");
    expect_error(&err, scm_cairo_render_rgba(huge, NULL, rgba, sizeof rgba, &err),
                 SCM_ERR_LIMIT, "scm_cairo_render_rgba: the picture's bounds");
    o.fit = 0;
    expect_ok(scm_cairo_render_rgba(huge, &o, rgba, sizeof rgba, NULL)); /* unfitted: drawn */
    o.view[0] = o.view[3] = 0;
    expect_error(&err, scm_cairo_write(fine, SCM_FORMAT_PNG, &o, count_bytes, &bytes, &err),
                 SCM_ERR_INVALID_ARGUMENT, "view [0, 0, 0, 0, 0, 0] cannot be inverted");
    o.view[0] = o.view[3] = 1e-200; /* a determinant of 1e-400: 0 */
    expect_error(&err, scm_cairo_render_rgba(fine, &o, rgba, sizeof rgba, &err),
                 SCM_ERR_INVALID_ARGUMENT, "cannot be inverted");
    surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8);
    cr = cairo_create(surface);
    cairo_scale(cr, 0, 0); /* puts cr in an error state */
    expect_error(&err, scm_cairo_draw(fine, cr, &err), SCM_ERR_INVALID_ARGUMENT,
                 "scm_cairo_draw: cairo: invalid matrix");
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
    scm_display_list_destroy(huge);
    scm_display_list_destroy(fine);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(scenes_match_their_references),
        cmocka_unit_test(z_order_switches_at_the_zone_boundary),
        cmocka_unit_test(streams_fit_and_errors),
        cmocka_unit_test(write_file_checks_options_first),
        cmocka_unit_test(undrawable_lists_are_refused_not_io),
    };
    reference_dir = argc > 1 ? argv[1] : "tests/reference";
    output_dir = argc > 2 ? argv[2] : ".";
    return cmocka_run_group_tests_name("render", tests, NULL, NULL);
}
