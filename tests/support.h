/* support.h: helpers shared by the CMocka tests. */
#ifndef SCM_TEST_SUPPORT_H
#define SCM_TEST_SUPPORT_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include <scm/scm.h>

/* memory_sink and memory_sink_write: a growing, NUL-terminated byte buffer
 * for scm_write_fn callbacks (a failed realloc makes the write fail, as a
 * host's would). */
#include "../src/memory_sink.h"

/* An allocator that counts, and fails once `fail_at` allocations have
 * succeeded (fail_at < 0: never): every allocation from then on
 * (persistent, the default), or with `transient` set only that one, the
 * next ones succeeding again. `failures` counts the refusals. */
typedef struct test_allocator {
    scm_allocator hooks;
    long allocs, frees;
    long fail_at;
    int transient;
    long failures;
} test_allocator;

void test_allocator_init(test_allocator *t, long fail_at);

/* Asserts that a call failed with `status` and that the message contains
 * every one of the NULL-terminated fragments. */
void expect_error_(const scm_error *err, scm_status got, scm_status status,
                   const char *file, int line, ...);
#define expect_error(err, got, status, ...)                                   \
    expect_error_((err), (got), (status), __FILE__, __LINE__, __VA_ARGS__, NULL)
#define expect_ok(call)                                                       \
    do {                                                                      \
        scm_error ok_err_;                                                    \
        scm_status ok_st_ = (call);                                           \
        (void)ok_err_;                                                        \
        if (ok_st_ != SCM_OK)                                                 \
            fail_msg("%s returned %s", #call, scm_status_name(ok_st_));      \
    } while (0)

#if SCM_HAS_JSON
/* Loads examples_dir/name (a sample scene file), failing the test with the
 * loader's message on error. */
scm_file *load_example_file(const char *examples_dir, const char *name);
#endif

/* |got - want| <= tol * max(1, |want|), in double precision (cmocka 1.1's
 * float comparison is single precision). */
void assert_near_(double got, double want, double tol, const char *file, int line);
#define assert_near(got, want, tol) assert_near_((got), (want), (tol), __FILE__, __LINE__)

/* A complex from text: symbols "o p q r", simplices "o p q|q r". Fails the
 * test on error. */
scm_complex *make_complex(const char *symbols, const char *simplices);

/* The paper's S1 = {o,p,q,r}, {{o,p,q},{q,r}} and S2 = {u,v,w},
 * {{u,v},{v,w}}. */
scm_complex *make_s1(void);
scm_complex *make_s2(void);
/* The space of k factors f, which it takes: their references are dropped
 * (the space keeps its own). Fails the test on error. */
scm_space *make_space(size_t k, scm_complex **f);

/* Deterministic pseudo-random numbers (xorshift), so failures reproduce. */
typedef struct test_rng {
    uint64_t s;
} test_rng;
uint64_t rng_next(test_rng *r);
double rng_uniform(test_rng *r);             /* [0, 1) */
size_t rng_below(test_rng *r, size_t n);     /* [0, n) */

/* True when every one of the na symbols in a is among the nb in b. */
int is_subset(const size_t *a, size_t na, const size_t *b, size_t nb);

/* A random valid complex with 1..max_symbols symbols and simplices of up to
 * max_size symbols. */
scm_complex *random_complex(test_rng *r, size_t max_symbols, size_t max_size);
/* Puts every factor of state at a random point of a random simplex; with
 * probability 1/4 a weight is zeroed (faces and vertices get visited). */
void random_state(test_rng *r, scm_state *state);

#endif
