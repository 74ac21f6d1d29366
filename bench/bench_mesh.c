/* bench_mesh: meshes of the samples (scm_mesh.h) for GPU hosts.
 *
 * For every sample scene at 1024 x 1024 (fitted) and tolerances of 1,
 * 0.25 and 0.1 pixels: the triangles and vertices of its mesh, the time to
 * build it from the display list (the cartoon's goal: under 1 ms a frame),
 * and beside it, measured in the same run over the same list, the time
 * cairo takes to draw it (scm_cairo_render_rgba, anti-aliased, at the same
 * size), so the ratio says what the mesh costs against the renderer it
 * replaces (the GPU then draws it). Best of 5 runs; asserts nothing.
 *
 *    bench_mesh EXAMPLES_DIR
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm.h>
#if SCM_HAS_CAIRO
#include <scm/scm_cairo.h>
#endif

#include "os.h"

#define SIZE 1024

static double best_of(double (*run)(void *), void *closure)
{
    double best = 1e300;
    int k;
    for (k = 0; k < 5; k++) {
        double t = run(closure);
        best = t < best ? t : best;
    }
    return best;
}

typedef struct job {
    scm_display_list *list;
    scm_mesh *mesh;
    scm_mesh_options opts;
    unsigned char *rgba;
    int reps;
} job;

static double mesh_once(void *closure)
{
    job *j = closure;
    double t0 = clock_now();
    int r;
    for (r = 0; r < j->reps; r++)
        scm_mesh_build(j->mesh, j->list, &j->opts, NULL, NULL);
    return (clock_now() - t0) / j->reps;
}

#if SCM_HAS_CAIRO
static double cairo_once(void *closure)
{
    job *j = closure;
    scm_render_options ro = scm_render_default_options();
    double t0 = clock_now();
    int r;
    ro.width = ro.height = SIZE;
    ro.margin = 16;
    for (r = 0; r < j->reps; r++)
        scm_cairo_render_rgba(j->list, &ro, j->rgba, (size_t)SIZE * SIZE * 4, NULL);
    return (clock_now() - t0) / j->reps;
}
#endif

int main(int argc, char **argv)
{
    static const char *names[] = {"cartoon", "trapeze", "fern", "beach", "bounce",
                                  "walker",  "wheel",   "arm"};
    static const double tolerances[] = {1, 0.25, 0.1};
    const char *dir = argc > 1 ? argv[1] : "examples";
    size_t i, t;
    job j;
    memset(&j, 0, sizeof j);
    j.rgba = malloc((size_t)SIZE * SIZE * 4);
    if (j.rgba == NULL || scm_mesh_create(NULL, &j.mesh, NULL) != SCM_OK ||
        scm_display_list_create(NULL, &j.list, NULL) != SCM_OK)
        return 1;
    printf("%-8s %6s %9s %9s %8s %11s %11s %9s\n", "sample", "tol px", "triangles", "vertices",
           "batches", "mesh ms", "cairo ms", "x cairo");
    for (i = 0; i < sizeof names / sizeof *names; i++) {
        char path[4096];
        scm_file *f;
        scm_error err;
        snprintf(path, sizeof path, "%s/%s.json", dir, names[i]);
        if (scm_file_load(NULL, path, &f, &err) != SCM_OK ||
            scm_scene_render(scm_file_scene(f), j.list, &err) != SCM_OK) {
            fprintf(stderr, "bench_mesh: %s\n", err.message);
            return 1;
        }
        j.opts = scm_mesh_default_options();
        scm_display_list_fit(j.list, SIZE, SIZE, 16, j.opts.transform, NULL);
#if SCM_HAS_CAIRO
        j.reps = 3;
        double drawn = best_of(cairo_once, &j);
#else
        double drawn = 0;
#endif
        for (t = 0; t < sizeof tolerances / sizeof *tolerances; t++) {
            scm_mesh_report r;
            double built;
            r.struct_size = sizeof r;
            j.opts.tolerance = tolerances[t];
            if (scm_mesh_build(j.mesh, j.list, &j.opts, &r, &err) != SCM_OK) {
                fprintf(stderr, "bench_mesh: %s\n", err.message);
                return 1;
            }
            j.reps = 20;
            built = best_of(mesh_once, &j);
            printf("%-8s %6.2f %9zu %9zu %8zu %11.3f %11.3f %8.2fx%s\n", names[i],
                   tolerances[t], r.n_triangles, r.n_vertices, r.n_batches, built * 1e3,
                   drawn * 1e3, drawn > 0 ? built / drawn : 0,
                   r.n_limited ? " (segment limit hit)" : "");
        }
        scm_file_destroy(f);
    }
    printf("(x cairo: the mesh's build time over cairo's anti-aliased draw of the same list "
           "at %d x %d; the cartoon's goal is under 1 ms a frame)\n", SIZE, SIZE);
    scm_mesh_destroy(j.mesh);
    scm_display_list_destroy(j.list);
    free(j.rgba);
    return 0;
}
