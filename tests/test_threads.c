/* The documented thread rules (scm_common.h), under ThreadSanitizer in
 * scripts/test: immutable objects (complexes, spaces) used by many threads
 * at once, references taken and dropped among them; concurrent read-only
 * calls on a model nobody changes; and each thread's own states, tuggers
 * and instances. And each thread's own files: loaded (from a path and from
 * a buffer), cloned, tugged, stepped, rendered (into pixels where there is
 * cairo), meshed and saved into one folder at once, which shares the
 * loader's allocator hooks and the saver's temporary names among the
 * threads if anything does. Plain builds run it too (then it checks the
 * results). */
#include "support.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if SCM_HAS_CAIRO
#include <scm/scm_cairo.h>
#endif

enum { THREADS = 8, ROUNDS = 2000 };

/* cmocka's failures jump (longjmp) and belong to the main thread: workers
 * report instead, and the main thread asserts. */
#define T_OK(call)                                                               \
    do {                                                                         \
        if ((call) != SCM_OK)                                                    \
            return (void *)"" #call;                                             \
    } while (0)
#define T_TRUE(cond)                                                             \
    do {                                                                         \
        if (!(cond))                                                             \
            return (void *)"" #cond;                                             \
    } while (0)

typedef struct shared {
    scm_complex *complex;
    scm_space *space;
    scm_model *model;
} shared;

static void *worker(void *arg)
{
    const shared *sh = arg;
    scm_state *state = NULL;
    scm_tugger *tugger = NULL;
    scm_instance *inst = NULL;
    int i;
    T_OK(scm_state_create(NULL, sh->space, &state, NULL));
    T_OK(scm_tugger_create(NULL, sh->space, 2, &tugger, NULL));
    T_OK(scm_instance_create(NULL, sh->model, &inst, NULL));
    for (i = 0; i < ROUNDS; i++) {
        /* References to the shared immutable objects, taken and dropped. */
        scm_complex *c = scm_complex_reference(sh->complex);
        scm_space *sp = scm_space_reference(sh->space);
        scm_model *m = scm_model_reference(sh->model);
        double q[2], goal[2] = {1.0 + 0.001 * (i % 100), 0.5};
        size_t params[2] = {0, 1};
        T_OK(scm_model_eval(m, state, q, 2, NULL)); /* read-only, shared model */
        T_OK(scm_tugger_tug_params(tugger, state, m, params, 2, goal, NULL, NULL, NULL,
                                        NULL));
        T_OK(scm_instance_move(inst, state, NULL));
        T_TRUE(scm_space_factor_count(sp) == 2);
        T_TRUE(scm_complex_symbol_count(c) == 4);
        scm_model_destroy(m);
        scm_space_destroy(sp);
        scm_complex_destroy(c);
    }
    T_OK(scm_state_check(state, NULL));
    scm_instance_destroy(inst);
    scm_tugger_destroy(tugger);
    scm_state_destroy(state);
    return NULL;
}

static void shared_objects_many_threads(void **unused)
{
    shared sh;
    scm_complex *s2 = make_complex("u v w", "u v|v w");
    scm_complex *factors[2];
    pthread_t t[THREADS];
    int i;
    (void)unused;
    sh.complex = make_complex("o p q r", "o p q|q r");
    factors[0] = sh.complex;
    factors[1] = s2;
    expect_ok(scm_space_create(NULL, 2, factors, NULL, &sh.space, NULL));
    {
        const char *names[] = {"x", "y"};
        expect_ok(scm_model_create(NULL, sh.space, 2, names, &sh.model, NULL));
    }
    {
        size_t v, n = scm_space_vertex_count(sh.space);
        double *configs = malloc(2 * n * sizeof *configs);
        for (v = 0; v < n; v++) {
            configs[2 * v] = (double)(v % 4);
            configs[2 * v + 1] = (double)(v / 4) * 0.5;
        }
        expect_ok(scm_model_set_vertices(sh.model, configs, 2 * n, NULL));
        free(configs);
    }
    for (i = 0; i < THREADS; i++)
        assert_int_equal(pthread_create(&t[i], NULL, worker, &sh), 0);
    for (i = 0; i < THREADS; i++) {
        void *failed = NULL;
        assert_int_equal(pthread_join(t[i], &failed), 0);
        if (failed != NULL)
            fail_msg("thread %d: %s failed", i, (const char *)failed);
    }
    /* Every reference taken was dropped: one destroy each frees them. */
    scm_model_destroy(sh.model);
    scm_space_destroy(sh.space);
    scm_complex_destroy(sh.complex);
    scm_complex_destroy(s2);
}

#if SCM_HAS_JSON
enum { FILE_THREADS = 4, FILE_ROUNDS = 6 };

static const char *examples_dir, *out_dir;
/* Samples with tug points, clips and behaviours, one a thread. */
static const char *const samples[FILE_THREADS] = {"walker", "bounce", "trapeze", "cartoon"};

typedef struct file_job {
    int index;
    char path[4096], out[4096];
} file_job;

static int collect(void *closure, const unsigned char *data, size_t len)
{
    FILE *f = closure;
    return fwrite(data, 1, len, f) == len ? 0 : 1;
}

/* The text of a file this thread saved, loaded again from a buffer. */
static const char *reload(const char *path, scm_file **out)
{
    FILE *f = fopen(path, "rb");
    char *text;
    long n;
    scm_status st;
    if (f == NULL || fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) <= 0 ||
        fseek(f, 0, SEEK_SET) != 0) {
        if (f != NULL)
            fclose(f);
        return "cannot read back the saved file";
    }
    text = malloc((size_t)n);
    if (text == NULL || fread(text, 1, (size_t)n, f) != (size_t)n) {
        free(text);
        fclose(f);
        return "cannot read back the saved file";
    }
    fclose(f);
    st = scm_file_load_buffer(NULL, text, (size_t)n, path, out, NULL);
    free(text);
    return st == SCM_OK ? NULL : "scm_file_load_buffer of the saved file";
}

/* One round: load, clone, tug, step, render, mesh, save, load it back. */
static const char *file_round(const file_job *job, int round)
{
    scm_file *file = NULL, *again = NULL;
    scm_scene *clone = NULL;
    scm_display_list *list = NULL;
    scm_mesh *mesh = NULL;
    const char *failed = NULL;
    scm_error err;
    if (scm_file_load(NULL, job->path, &file, &err) != SCM_OK)
        return "scm_file_load";
    if (scm_scene_clone(scm_file_scene(file), NULL, &clone, &err) != SCM_OK)
        failed = "scm_scene_clone";
    if (failed == NULL && scm_scene_tug_point_count(clone) > 0) {
        double xy[2];
        if (scm_scene_tug_point_position(clone, 0, xy, &err) != SCM_OK)
            failed = "scm_scene_tug_point_position";
        xy[0] += 0.5 + 0.1 * round;
        xy[1] -= 0.25;
        if (failed == NULL &&
            scm_scene_tug(clone, 0, xy, NULL, 0, NULL, NULL, &err) != SCM_OK)
            failed = "scm_scene_tug";
    }
    if (failed == NULL && scm_scene_step(clone, 1.0 / 30.0, &err) != SCM_OK)
        failed = "scm_scene_step";
    if (failed == NULL && scm_scene_step(scm_file_scene(file), 1.0 / 30.0, &err) != SCM_OK)
        failed = "scm_scene_step (the file's)";
    if (failed == NULL && (scm_display_list_create(NULL, &list, &err) != SCM_OK ||
                           scm_scene_render(clone, list, &err) != SCM_OK))
        failed = "scm_scene_render";
#if SCM_HAS_CAIRO
    if (failed == NULL) {
        static const size_t side = 32;
        scm_render_options o = scm_render_default_options();
        unsigned char *rgba = malloc(side * side * 4);
        o.width = o.height = (int)side;
        if (rgba == NULL ||
            scm_cairo_render_rgba(list, &o, rgba, side * side * 4, &err) != SCM_OK)
            failed = "scm_cairo_render_rgba";
        free(rgba);
    }
#endif
    /* Without GLU the fills are refused, as documented (SCM_ERR_UNSUPPORTED). */
    if (failed == NULL && (scm_mesh_create(NULL, &mesh, &err) != SCM_OK ||
                           scm_mesh_build(mesh, list, NULL, NULL, &err) !=
                               (SCM_HAS_GLU ? SCM_OK : SCM_ERR_UNSUPPORTED)))
        failed = "scm_mesh_build";
    if (failed == NULL && scm_file_save(file, job->out, &err) != SCM_OK)
        failed = "scm_file_save";
    if (failed == NULL) {
        FILE *sink = fopen("/dev/null", "wb");
        if (sink == NULL || scm_file_write(file, collect, sink, &err) != SCM_OK)
            failed = "scm_file_write";
        if (sink != NULL)
            fclose(sink);
    }
    if (failed == NULL)
        failed = reload(job->out, &again);
    if (failed == NULL && scm_scene_tug_point_count(scm_file_scene(again)) !=
                              scm_scene_tug_point_count(scm_file_scene(file)))
        failed = "the saved file has other tug points";
    scm_file_destroy(again);
    scm_mesh_destroy(mesh);
    scm_display_list_destroy(list);
    scm_scene_destroy(clone);
    scm_file_destroy(file);
    return failed;
}

static void *file_worker(void *arg)
{
    const file_job *job = arg;
    int round;
    for (round = 0; round < FILE_ROUNDS; round++) {
        const char *failed = file_round(job, round);
        if (failed != NULL)
            return (void *)failed;
    }
    return NULL;
}

static void files_many_threads(void **unused)
{
    file_job jobs[FILE_THREADS];
    pthread_t t[FILE_THREADS];
    int i;
    (void)unused;
    for (i = 0; i < FILE_THREADS; i++) {
        jobs[i].index = i;
        snprintf(jobs[i].path, sizeof jobs[i].path, "%s/%s.json", examples_dir, samples[i]);
        /* One folder: every save's temporary file is a sibling of the
         * others'. */
        snprintf(jobs[i].out, sizeof jobs[i].out, "%s/threads-%s.json", out_dir, samples[i]);
    }
    for (i = 0; i < FILE_THREADS; i++)
        assert_int_equal(pthread_create(&t[i], NULL, file_worker, &jobs[i]), 0);
    for (i = 0; i < FILE_THREADS; i++) {
        void *failed = NULL;
        assert_int_equal(pthread_join(t[i], &failed), 0);
        if (failed != NULL)
            fail_msg("thread %d (%s): %s failed", i, samples[i], (const char *)failed);
    }
    for (i = 0; i < FILE_THREADS; i++)
        assert_int_equal(remove(jobs[i].out), 0);
    print_message("%d threads x %d rounds: load, clone, tug, step, render%s, mesh, save, "
                  "load again\n", FILE_THREADS, FILE_ROUNDS,
                  SCM_HAS_CAIRO ? " (pixels too)" : "");
}
#endif

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shared_objects_many_threads),
#if SCM_HAS_JSON
        cmocka_unit_test(files_many_threads),
#endif
    };
#if SCM_HAS_JSON
    if (argc < 3) {
        fprintf(stderr, "usage: %s EXAMPLES_DIR OUTPUT_DIR\n", argv[0]);
        return 2;
    }
    examples_dir = argv[1];
    out_dir = argv[2];
#else
    (void)argc, (void)argv;
#endif
    return cmocka_run_group_tests(tests, NULL, NULL);
}
