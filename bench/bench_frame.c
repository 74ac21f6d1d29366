/* bench_frame: the interactive budget and crowds, from the samples' files.
 *
 * 1. The cartoon character (examples/cartoon.json, 14 models): a frame is a
 *    drag of a tug point toward a moving hand (scm_scene_request_tug), a
 *    step of 1/60 s and the display list rendered -- the time a frame, the
 *    goal under 1 ms; and, separately, drawing that list with cairo at
 *    1024 x 1024.
 * 2. Crowds: N trapeze guys (examples/trapeze.json, mass-spring), each a
 *    clone of one loaded scene (scm_scene_clone) with scratch of its own
 *    or shared in one family (share_scratch), and for comparison each its
 *    own loaded file: the bytes each takes (live allocations, counted
 *    by the allocator), and the time to step every one by 1/60 s and
 *    evaluate its models -- how many fit a 16.7 ms frame; and, for the
 *    family, the same frames with every spring switched off: what the
 *    spring's tugs cost of a frame, and what 5000 a frame would leave them.
 *
 *    bench_frame EXAMPLES_DIR
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm.h>
#if SCM_HAS_CAIRO
#include <scm/scm_cairo.h>
#endif

#include "os.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* An allocator that counts live bytes (a size header before each block). */
typedef struct counter {
    size_t live;
} counter;

static void *counted_alloc(size_t size, void *user)
{
    counter *c = user;
    size_t *p = malloc(size + sizeof(size_t) * 2);
    if (p == NULL)
        return NULL;
    p[0] = size;
    c->live += size;
    return p + 2; /* 16 bytes: keeps malloc's alignment */
}

static void counted_free(void *ptr, void *user)
{
    counter *c = user;
    size_t *p = ptr;
    if (p == NULL)
        return;
    c->live -= p[-2];
    free(p - 2);
}

static int load(const char *dir, const char *name, scm_file_def *def, scm_file **out)
{
    char path[4096];
    scm_error err;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (scm_file_load(def, path, out, &err) != SCM_OK) {
        fprintf(stderr, "bench_frame: %s\n", err.message);
        return 1;
    }
    return 0;
}

/* How a goal's line ends. */
static const char *verdict(int met) { return met ? "met" : "not met"; }

static int cartoon(const char *dir)
{
    scm_file *f = NULL;
    scm_scene *sc;
    scm_display_list *dl = NULL;
    size_t point, frames = 600, i;
    double start[2], t0, per_frame;
    if (load(dir, "cartoon.json", NULL, &f) != 0)
        return 1;
    sc = scm_file_scene(f);
    scm_display_list_create(NULL, &dl, NULL);
    point = 0; /* the first tug point the file names */
    scm_scene_tug_point_position(sc, point, start, NULL);
    t0 = clock_now();
    for (i = 0; i < frames; i++) {
        double a = 2 * M_PI * (double)i / 120, goal[2];
        goal[0] = start[0] + 40 * cos(a) - 40;
        goal[1] = start[1] + 30 * sin(a);
        if (scm_scene_request_tug(sc, point, goal, NULL) != SCM_OK ||
            scm_scene_step(sc, 1.0 / 60, NULL) != SCM_OK ||
            scm_scene_render(sc, dl, NULL) != SCM_OK) {
            fprintf(stderr, "bench_frame: the cartoon's frame %zu failed\n", i);
            return 1;
        }
    }
    per_frame = (clock_now() - t0) / (double)frames;
    printf("cartoon (%zu models, %zu display items): drag + step + render %.3f ms a frame "
           "(goal < 1 ms: %s)\n",
           scm_scene_model_count(sc), scm_display_list_count(dl), per_frame * 1e3,
           verdict(per_frame < 1e-3));
#if SCM_HAS_CAIRO
    {
        scm_render_options ro = scm_render_default_options();
        size_t bytes = 1024 * 1024 * 4, reps = 20;
        unsigned char *rgba = malloc(bytes);
        ro.width = ro.height = 1024;
        t0 = clock_now();
        for (i = 0; i < reps; i++)
            scm_cairo_render_rgba(dl, &ro, rgba, bytes, NULL);
        printf("cartoon drawn by cairo at 1024 x 1024: %.2f ms a frame\n",
               (clock_now() - t0) / (double)reps * 1e3);
        free(rgba);
    }
#endif
    scm_display_list_destroy(dl);
    scm_file_destroy(f);
    return 0;
}

/* Steps every scene by 1/60 s and evaluates its models, `frames` times:
 * the time a frame. */
static double step_all(scm_scene **scenes, size_t n, size_t frames)
{
    static double out[4096];
    double t0 = clock_now();
    size_t i, m, fr;
    for (fr = 0; fr < frames; fr++)
        for (i = 0; i < n; i++) {
            scm_scene_step(scenes[i], 1.0 / 60, NULL);
            for (m = 0; m < scm_scene_model_count(scenes[i]); m++) {
                size_t P = scm_model_param_count(
                    scm_instance_model(scm_scene_model_instance(scenes[i], m)));
                if (P <= sizeof out / sizeof out[0])
                    scm_scene_model_eval(scenes[i], m, out, P, NULL);
            }
        }
    return (clock_now() - t0) / (double)frames;
}

static void crowd_line(const char *how, size_t n, double bytes, double per_frame)
{
    double kb = bytes / (double)n / 1024, fit = (1.0 / 60) / (per_frame / (double)n);
    printf("crowd of %zu trapeze guys %s: %.1f KB each, step + eval %.2f us each: %.0f fit a "
           "16.7 ms frame (goals: 5000 %s, 8 KB %s)\n",
           n, how, kb, per_frame / (double)n * 1e6, fit, verdict(fit >= 5000),
           verdict(kb <= 8));
}

/* The same frames with every guy's spring switched off: what the spring
 * (its substeps' tugs) costs of a guy's frame (per_guy), and what 5000
 * guys a frame would leave it. */
static void spring_line(scm_scene **scenes, size_t n, double per_guy)
{
    double without;
    size_t i;
    for (i = 0; i < n; i++)
        scm_scene_enable_behavior(scenes[i], 0, 0, NULL);
    without = step_all(scenes, n, 60) / (double)n;
    for (i = 0; i < n; i++)
        scm_scene_enable_behavior(scenes[i], 0, 1, NULL);
    printf("of which the spring (its substeps' tugs) %.2f us, the rest %.2f us; 5000 a frame "
           "would leave %.2f us for the spring\n",
           (per_guy - without) * 1e6, without * 1e6, ((1.0 / 60) / 5000 - without) * 1e6);
}

/* The crowd as n loaded files (each keeps its JSON tree, for saving), the
 * way before scm_scene_clone. */
static int crowd_of_files(const char *dir, size_t n)
{
    counter count = {0};
    scm_allocator hooks = {counted_alloc, counted_free, &count};
    scm_file_def def = scm_file_default_def();
    scm_file **files = calloc(n, sizeof *files);
    scm_scene **scenes = calloc(n, sizeof *scenes);
    size_t i;
    def.allocator = &hooks;
    for (i = 0; i < n; i++) {
        if (load(dir, "trapeze.json", &def, &files[i]) != 0)
            return 1;
        scenes[i] = scm_file_scene(files[i]);
    }
    crowd_line("each loaded from its file", n, (double)count.live, step_all(scenes, n, 60));
    for (i = 0; i < n; i++)
        scm_file_destroy(files[i]);
    free(files);
    free(scenes);
    return 0;
}

/* The crowd as n clones of one loaded scene, each bar pushed a little
 * differently so that they swing apart: bytes after cloning (models,
 * graphics and complexes shared) and after their first steps (which make
 * each clone's tugger and chains). */
static int crowd_of_clones(const char *dir, size_t n, int family)
{
    counter count = {0};
    scm_allocator hooks = {counted_alloc, counted_free, &count};
    scm_scene_def def = scm_scene_default_def();
    scm_scene **scenes = calloc(n, sizeof *scenes);
    scm_file *f = NULL;
    size_t i, bar = 0;
    double cloned, xy[2], per_frame;
    if (load(dir, "trapeze.json", NULL, &f) != 0)
        return 1;
    /* One step of the source first: its tug points' chains then exist,
     * and every clone shares their spaces. */
    scm_scene_step(scm_file_scene(f), 1.0 / 60, NULL);
    def.allocator = &hooks;
    def.share_scratch = family; /* the first clone begins the family */
    for (i = 0; i < n; i++)
        if (scm_scene_clone(family && i > 0 ? scenes[0] : scm_file_scene(f), &def,
                            &scenes[i], NULL) != SCM_OK) {
            fprintf(stderr, "bench_frame: clone %zu failed\n", i);
            return 1;
        }
    cloned = (double)count.live;
    scm_scene_tug_point_index(scenes[0], "bar", &bar, NULL);
    for (i = 0; i < n; i++) {
        scm_scene_tug_point_position(scenes[i], bar, xy, NULL);
        xy[0] += (double)(i % 17) * 3;
        scm_scene_request_tug(scenes[i], bar, xy, NULL);
    }
    step_all(scenes, n, 2);
    printf("crowd of %zu clones%s: %.1f KB each when cloned\n", n,
           family ? " in one family" : "", cloned / (double)n / 1024);
    per_frame = step_all(scenes, n, 60);
    crowd_line(family ? "cloned, sharing their scratch" : "cloned, scratch their own", n,
               (double)count.live, per_frame);
    if (family)
        spring_line(scenes, n, per_frame / (double)n);
    for (i = 0; i < n; i++)
        scm_scene_destroy(scenes[i]);
    free(scenes);
    scm_file_destroy(f);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_frame EXAMPLES_DIR\n");
        return 2;
    }
    return cartoon(argv[1]) || crowd_of_files(argv[1], 200) ||
           crowd_of_clones(argv[1], 5000, 0) || crowd_of_clones(argv[1], 5000, 1);
}
