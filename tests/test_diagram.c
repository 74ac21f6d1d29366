/* scm-view's state-space diagrams (src/cli/diagram.c): the names of the
 * symbols, written where the viewer writes them and measured by cairo as it
 * draws them, never overlap, in every factor of every sample, at the
 * window sizes the viewer opens with and smaller; and they stay readable. */
#include <math.h>
#include <stdio.h>

#include "support.h"

#include "diagram.h"

static const char *examples;
static const char *const samples[] = {"arm",  "beach",   "bounce", "cartoon", "fern",
                                      "s1xs2", "trapeze", "walker", "wheel"};

static int ink_overlaps(const double *a, const double *b)
{
    return a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
}

/* Every label of every diagram in a panel of w x h: inside its cell, apart
 * from the others; returns the smallest font used. */
static double check_panel(scm_scene *sc, const char *sample, double w, double h, cairo_t *cr)
{
    diagrams dg = {NULL, 0};
    diagram_label l[64];
    double smallest = 1e300;
    size_t i, j, k;
    diagrams_layout(&dg, sc, 744, 0, w, h);
    assert_int_equal(dg.n, scm_scene_factor_count(sc));
    for (i = 0; i < dg.n; i++) {
        const diagram *d = &dg.d[i];
        const scm_complex *c = scm_scene_factor_complex(sc, d->factor);
        assert_true(d->n_symbols <= 64);
        for (j = 0; j < d->n_symbols; j++) {
            const char *name = scm_complex_symbol_name(c, j);
            diagram_label_place(d, name, j, cr, &l[j]);
            smallest = fmin(smallest, l[j].size);
            if (l[j].box[0] < d->cell[0] || l[j].box[2] > d->cell[0] + d->cell[2] ||
                l[j].box[1] < d->cell[1] || l[j].box[3] > d->cell[1] + d->cell[3])
                fail_msg("%s, %s in %gx%g: %s leaves its cell", sample,
                         scm_scene_factor_name(sc, d->factor), w, h, name);
            for (k = 0; k < j; k++)
                if (ink_overlaps(l[j].box, l[k].box))
                    fail_msg("%s, %s in %gx%g: %s (%.1f %.1f %.1f %.1f) overlaps %s "
                             "(%.1f %.1f %.1f %.1f)", sample,
                             scm_scene_factor_name(sc, d->factor), w, h, name, l[j].box[0],
                             l[j].box[1], l[j].box[2], l[j].box[3],
                             scm_complex_symbol_name(c, k), l[k].box[0], l[k].box[1],
                             l[k].box[2], l[k].box[3]);
        }
    }
    diagrams_free(&dg);
    return smallest;
}

static void names_never_overlap(void **unused)
{
    cairo_surface_t *surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
    cairo_t *cr = cairo_create(surface);
    size_t s;
    (void)unused;
    for (s = 0; s < sizeof samples / sizeof *samples; s++) {
        char name[32];
        scm_file *f;
        snprintf(name, sizeof name, "%s.json", samples[s]);
        f = load_example_file(examples, name);
        /* The panel (280 wide) of the default window (1024 x 768): readable. */
        if (check_panel(scm_file_scene(f), samples[s], 280, 768, cr) < 7)
            fail_msg("%s: names below 7 px in the default window", samples[s]);
        check_panel(scm_file_scene(f), samples[s], 280, 640, cr); /* the tests' window */
        check_panel(scm_file_scene(f), samples[s], 200, 300, cr); /* cramped */
        scm_file_destroy(f);
    }
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(names_never_overlap),
    };
    examples = argc > 1 ? argv[1] : "examples";
    return cmocka_run_group_tests(tests, NULL, NULL);
}
