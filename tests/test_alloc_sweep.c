/* Allocation failure everywhere a host goes: loading a sample, saving it,
 * tugging every tug point, playing its clips, stepping its behaviours with
 * a dragged point, rendering, reading and setting its state -- with the
 * N-th allocation failing, for every N until the run needs no more, in
 * both modes:
 *  - persistent (every allocation from the N-th fails): the run stops at
 *    the first refusal, which must be SCM_ERR_NO_MEMORY with a message;
 *    after destroying everything nothing has leaked;
 *  - transient (only the N-th fails): the refused call left its object as
 *    it was (the same state), the object stays usable -- the same call
 *    succeeds when retried -- and the run goes on to the end.
 * Each sample exercises different parts: walker (clips, hysteresis),
 * trapeze (a mass-spring riding on a dragged bar), bounce (squash and
 * stretch), beach (gradients, an oscillator, attachments).
 *   test_alloc_sweep EXAMPLES_DIR [STRIDE [MODE [I/N]]]   (STRIDE: every
 *   STRIDE-th site, the environment's SCM_SWEEP_STRIDE overrides it; MODE:
 *   persistent, transient or both, the default; I/N: shard I of N, the I-th
 *   of every N of those sites, so that N tests cover them side by side) */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include <scm/scm_clip.h>
#include <scm/scm_file.h>

static const char *examples;
/* Every stride-th allocation site from `first` (1 and 0: all; sanitizer
 * builds sample, shards take their share). */
static long stride = 1, first = 0;

static char *read_example(const char *name, size_t *len)
{
    char path[1024];
    FILE *f;
    char *text;
    long size;
    snprintf(path, sizeof path, "%s/%s", examples, name);
    f = fopen(path, "rb");
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    size = ftell(f);
    assert_true(size > 0);
    rewind(f);
    text = malloc((size_t)size + 1);
    assert_non_null(text);
    assert_int_equal(fread(text, 1, (size_t)size, f), (size_t)size);
    fclose(f);
    *len = (size_t)size;
    return text;
}

typedef struct run {
    test_allocator t;
    scm_file *file;
    scm_display_list *dl;
    long refusals;   /* calls refused with SCM_ERR_NO_MEMORY */
    int stopped;     /* persistent mode: the run ended at a refusal */
    char where[128]; /* the step that was refused, for failure messages */
} run;

static void spec_of(const scm_file *f, char *buf, size_t cap)
{
    expect_ok(scm_scene_get_spec(scm_file_scene(f), buf, cap, NULL, NULL));
}

/* The result of one call of the run. A refusal must be SCM_ERR_NO_MEMORY
 * with a message and leave the scene's state as it was; in transient mode
 * the call is made again (repeat) and must then succeed. Returns 1 when the
 * run goes on. */
#define STEP(r, what, call)                                                              \
    do {                                                                                 \
        char before_[8192], after_[8192];                                                \
        scm_error err_;                                                                  \
        scm_status st_;                                                                  \
        if ((r)->file)                                                                   \
            spec_of((r)->file, before_, sizeof before_);                                 \
        st_ = (call);                                                                    \
        if (st_ != SCM_OK) {                                                             \
            snprintf((r)->where, sizeof (r)->where, "%s", what);                         \
            if (st_ != SCM_ERR_NO_MEMORY)                                                \
                fail_msg("%s at allocation %ld: %s", what, (r)->t.fail_at,               \
                         scm_status_name(st_));                                          \
            (r)->refusals++;                                                             \
            if ((r)->file) {                                                             \
                spec_of((r)->file, after_, sizeof after_);                               \
                if (strcmp(before_, after_) != 0)                                        \
                    fail_msg("%s refused at allocation %ld changed the state", what,     \
                             (r)->t.fail_at);                                            \
            }                                                                            \
            if (!(r)->t.transient) {                                                     \
                (r)->stopped = 1;                                                        \
                return;                                                                  \
            }                                                                            \
            st_ = (call); /* transient: the object is still usable */                    \
            if (st_ != SCM_OK)                                                           \
                fail_msg("%s retried after a transient failure: %s", what,               \
                         scm_status_name(st_));                                          \
        }                                                                                \
        (void)err_;                                                                      \
    } while (0)

static scm_status message_says_out_of_memory(scm_status st, const scm_error *err)
{
    if (st == SCM_ERR_NO_MEMORY && strstr(err->message, "out of memory") == NULL)
        fail_msg("SCM_ERR_NO_MEMORY without saying so: '%s'", err->message);
    return st;
}

static scm_status load(run *r, const char *text, size_t len)
{
    scm_file_def def = scm_file_default_def();
    scm_error err;
    scm_status st;
    def.allocator = &r->t.hooks;
    st = scm_file_load_buffer(&def, text, len, "sample", &r->file, &err);
    if (st != SCM_OK && r->file != NULL)
        fail_msg("a failed load left a file");
    return message_says_out_of_memory(st, &err);
}

static scm_status save(run *r)
{
    memory_sink b = {NULL, 0, 0};
    scm_error err;
    scm_status st = scm_file_write(r->file, memory_sink_write, &b, &err);
    free(b.data);
    return message_says_out_of_memory(st, &err);
}

static scm_status tug_point(run *r, size_t p)
{
    scm_scene *sc = scm_file_scene(r->file);
    double goal[2];
    scm_error err;
    expect_ok(scm_scene_tug_point_position(sc, p, goal, NULL));
    goal[0] += 5.0 + (double)p;
    goal[1] -= 4.0;
    return message_says_out_of_memory(scm_scene_tug(sc, p, goal, NULL, 0, NULL, NULL, &err),
                                      &err);
}

static scm_status play(run *r, size_t c)
{
    scm_scene *sc = scm_file_scene(r->file);
    scm_error err;
    return message_says_out_of_memory(scm_scene_play_clip(sc, scm_file_clip(r->file, c), NULL,
                                                          NULL, scm_scene_time(sc), 1, NULL,
                                                          &err),
                                      &err);
}

static scm_status step(run *r, int k)
{
    scm_scene *sc = scm_file_scene(r->file);
    scm_error err;
    if (scm_scene_tug_point_count(sc) > 0) {
        double goal[2];
        expect_ok(scm_scene_tug_point_position(sc, 0, goal, NULL));
        goal[0] += 2.0 * k;
        expect_ok(scm_scene_request_tug(sc, 0, goal, NULL));
    }
    return message_says_out_of_memory(scm_scene_step(sc, 1.0 / 30.0, &err), &err);
}

static scm_status make_list(run *r)
{
    scm_error err;
    return message_says_out_of_memory(scm_display_list_create(&r->t.hooks, &r->dl, &err), &err);
}

static scm_status render(run *r)
{
    scm_error err;
    return message_says_out_of_memory(scm_scene_render(scm_file_scene(r->file), r->dl, &err),
                                      &err);
}

static scm_status respec(run *r)
{
    char spec[8192];
    scm_error err;
    spec_of(r->file, spec, sizeof spec);
    return message_says_out_of_memory(scm_scene_set_spec(scm_file_scene(r->file), spec, &err),
                                      &err);
}

static void scenario(run *r, const char *text, size_t len)
{
    size_t p, c;
    int k;
    scm_scene *sc;
    STEP(r, "load", load(r, text, len));
    STEP(r, "save", save(r));
    sc = scm_file_scene(r->file);
    for (p = 0; p < scm_scene_tug_point_count(sc); p++)
        STEP(r, "tug", tug_point(r, p));
    for (c = 0; c < scm_file_clip_count(r->file); c++)
        STEP(r, "play a clip", play(r, c));
    for (k = 0; k < 4; k++)
        STEP(r, "step", step(r, k));
    STEP(r, "create a display list", make_list(r));
    STEP(r, "render", render(r));
    STEP(r, "set the spec", respec(r));
    STEP(r, "save again", save(r));
}

/* Sweeps N for one sample in one mode; returns the allocations the run
 * makes (where the sweep ended). */
static long sweep(const char *name, int transient)
{
    size_t len;
    char *text = read_example(name, &len);
    long n;
    for (n = first;; n += stride) {
        run r;
        memset(&r, 0, sizeof r);
        test_allocator_init(&r.t, n);
        r.t.transient = transient;
        scenario(&r, text, len);
        scm_display_list_destroy(r.dl);
        scm_file_destroy(r.file);
        if (r.t.allocs != r.t.frees)
            fail_msg("%s, %s failure at allocation %ld (%s): %ld blocks leaked", name,
                     transient ? "a transient" : "a persistent", n, r.where,
                     r.t.allocs - r.t.frees);
        if (r.t.failures == 0) { /* the run made fewer than n allocations */
            free(text);
            return n;
        }
        if (r.refusals == 0)
            fail_msg("%s: allocation %ld failed and no call said so", name, n);
    }
}

static void persistent(void **unused)
{
    const char *const names[] = {"walker.json", "trapeze.json", "bounce.json", "beach.json"};
    size_t i;
    (void)unused;
    for (i = 0; i < sizeof names / sizeof names[0]; i++)
        print_message("%s: %ld allocations, every %ld%s from #%ld failed for good in turn\n",
                      names[i], sweep(names[i], 0), stride, stride == 1 ? "" : "th", first);
}

static void transient(void **unused)
{
    const char *const names[] = {"walker.json", "trapeze.json", "bounce.json", "beach.json"};
    size_t i;
    (void)unused;
    for (i = 0; i < sizeof names / sizeof names[0]; i++)
        print_message("%s: %ld allocations, every %ld%s from #%ld failed once in turn, the "
                      "run going on\n",
                      names[i], sweep(names[i], 1), stride, stride == 1 ? "" : "th", first);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest both[] = {
        cmocka_unit_test(persistent),
        cmocka_unit_test(transient),
    };
    const struct CMUnitTest persistent_only[] = {cmocka_unit_test(persistent)};
    const struct CMUnitTest transient_only[] = {cmocka_unit_test(transient)};
    const char *mode = argc > 3 ? argv[3] : "both";
    long shard = 0, shards = 1;
    examples = argc > 1 ? argv[1] : "examples";
    if (argc > 2)
        stride = atol(argv[2]) > 0 ? atol(argv[2]) : 1;
    if (getenv("SCM_SWEEP_STRIDE") != NULL && atol(getenv("SCM_SWEEP_STRIDE")) > 0)
        stride = atol(getenv("SCM_SWEEP_STRIDE")); /* scripts/test's second builds */
    if (argc > 4 && (sscanf(argv[4], "%ld/%ld", &shard, &shards) != 2 || shards < 1 ||
                     shard < 0 || shard >= shards)) {
        fprintf(stderr, "test_alloc_sweep: shard '%s': expected I/N with 0 <= I < N\n",
                argv[4]);
        return 2;
    }
    first = shard * stride; /* shard I of N: the I-th of each N sites swept */
    stride *= shards;
    /* One mode, or one shard of it: meson runs them side by side. */
    if (strcmp(mode, "persistent") == 0)
        return cmocka_run_group_tests_name("persistent", persistent_only, NULL, NULL);
    if (strcmp(mode, "transient") == 0)
        return cmocka_run_group_tests_name("transient", transient_only, NULL, NULL);
    if (strcmp(mode, "both") != 0) {
        fprintf(stderr, "test_alloc_sweep: mode '%s': expected persistent, transient or "
                        "both\n", mode);
        return 2;
    }
    return cmocka_run_group_tests(both, NULL, NULL);
}
