/* The documented thread rules (scm_common.h), under ThreadSanitizer in
 * scripts/test: immutable objects (complexes, spaces) used by many threads
 * at once, references taken and dropped among them; concurrent read-only
 * calls on a model nobody changes; and each thread's own states, tuggers
 * and instances. Plain builds run it too (then it checks the results). */
#include "support.h"

#include <pthread.h>
#include <stdlib.h>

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

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(shared_objects_many_threads)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
