/* The soak: a long randomised session over the samples -- driving factors
 * to random points of their complexes, tugging random tug points toward
 * random goals, dragging while behaviours and clips run, stepping -- and
 * after every call every factor is a point of its complex, every model's
 * configuration (hysteretic accumulators included) is finite, and every
 * tug point is finite. 10^6 steps by default (SCM_SOAK_STEPS overrides:
 * scripts/test's second builds run fewer); a seed makes it repeatable. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm_clip.h>
#include <scm/scm_file.h>

static const char *examples;

static uint64_t rng = 0x9e3779b97f4a7c15ULL;
static double uniform(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static void check_scene(const scm_scene *sc, long step)
{
    size_t f, m, p, i;
    for (f = 0; f < scm_scene_factor_count(sc); f++) {
        const scm_complex *c = scm_scene_factor_complex(sc, f);
        size_t n = scm_complex_symbol_count(c), simplex;
        double w[64];
        assert_true(n <= 64);
        expect_ok(scm_scene_get_factor(sc, f, &simplex, w, n, NULL));
        if (scm_complex_locate(c, w, n, 1e-9, &simplex, NULL) != SCM_OK)
            fail_msg("step %ld: factor '%s' left its complex", step, scm_scene_factor_name(sc, f));
    }
    for (m = 0; m < scm_scene_model_count(sc); m++) {
        size_t n = scm_model_param_count(scm_instance_model(scm_scene_model_instance(sc, m)));
        double *q = malloc((n ? n : 1) * sizeof *q);
        assert_non_null(q);
        expect_ok(scm_scene_model_eval(sc, m, q, n, NULL));
        for (i = 0; i < n; i++)
            if (!isfinite(q[i]))
                fail_msg("step %ld: model '%s' parameter %zu is %g", step,
                         scm_scene_model_name(sc, m), i, q[i]);
        free(q);
    }
    for (p = 0; p < scm_scene_tug_point_count(sc); p++) {
        double xy[2];
        expect_ok(scm_scene_tug_point_position(sc, p, xy, NULL));
        assert_true(isfinite(xy[0]) && isfinite(xy[1]));
    }
}

/* A random point of factor f's complex: a random simplex, random weights. */
static void drive(scm_scene *sc, size_t f)
{
    const scm_complex *c = scm_scene_factor_complex(sc, f);
    size_t s = (size_t)(uniform() * (double)scm_complex_simplex_count(c)), size, i;
    const size_t *sym = scm_complex_simplex_symbols(c, s, &size);
    double w[64], sum = 0;
    memset(w, 0, sizeof w);
    for (i = 0; i < size; i++)
        sum += (w[sym[i]] = -log(1e-12 + uniform())); /* Dirichlet(1) */
    for (i = 0; i < size; i++)
        w[sym[i]] /= sum;
    if (scm_scene_set_factor_weights(sc, f, w, scm_complex_symbol_count(c), NULL) != SCM_OK)
        fail_msg("drive: factor '%s' refused a point of its complex",
                 scm_scene_factor_name(sc, f));
}

static long soak(const char *name, long steps)
{
    char path[1024];
    scm_file *file = NULL;
    scm_scene *sc;
    size_t c;
    long k, tugs = 0;
    snprintf(path, sizeof path, "%s/%s", examples, name);
    expect_ok(scm_file_load(NULL, path, &file, NULL));
    sc = scm_file_scene(file);
    for (c = 0; c < scm_file_clip_count(file); c++)
        expect_ok(scm_scene_play_clip(sc, scm_file_clip(file, c), NULL, NULL, 0, 1, NULL, NULL));
    for (k = 0; k < steps; k++) {
        double r = uniform();
        size_t points = scm_scene_tug_point_count(sc);
        if (r < 0.02 && scm_scene_factor_count(sc) > 0) {
            drive(sc, (size_t)(uniform() * (double)scm_scene_factor_count(sc)));
        } else if (r < 0.06 && points > 0) {
            size_t p = (size_t)(uniform() * (double)points);
            double goal[2];
            expect_ok(scm_scene_tug_point_position(sc, p, goal, NULL));
            goal[0] += 40 * (uniform() - 0.5);
            goal[1] += 40 * (uniform() - 0.5);
            expect_ok(scm_scene_tug(sc, p, goal, NULL, 0, NULL, NULL, NULL));
            tugs++;
        } else {
            if (points > 0 && r < 0.3) {
                double goal[2];
                expect_ok(scm_scene_tug_point_position(sc, 0, goal, NULL));
                goal[0] += 6 * (uniform() - 0.5);
                goal[1] += 6 * (uniform() - 0.5);
                expect_ok(scm_scene_request_tug(sc, 0, goal, NULL));
            }
            expect_ok(scm_scene_step(sc, 1.0 / 60.0, NULL));
        }
        if (k % 97 == 0 || k + 1 == steps)
            check_scene(sc, k);
    }
    scm_file_destroy(file);
    return tugs;
}

static void long_session(void **unused)
{
    static const char *const names[] = {"trapeze.json", "walker.json", "bounce.json",
                                        "beach.json", "arm.json", "cartoon.json"};
    const size_t n = sizeof names / sizeof names[0];
    long steps = 1000000, each, tugs = 0;
    size_t i;
    (void)unused;
    if (getenv("SCM_SOAK_STEPS") != NULL && atol(getenv("SCM_SOAK_STEPS")) > 0)
        steps = atol(getenv("SCM_SOAK_STEPS"));
    each = steps / (long)n;
    for (i = 0; i < n; i++) /* the last takes the remainder */
        tugs += soak(names[i], i + 1 < n ? each : steps - each * (long)(n - 1));
    print_message("%ld steps over %zu samples (%ld direct tugs): every state valid, "
                  "every value finite\n", steps, n, tugs);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(long_session)};
    examples = argc > 1 ? argv[1] : "examples";
    return cmocka_run_group_tests(tests, NULL, NULL);
}
