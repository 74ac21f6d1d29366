/* support.c: helpers shared by the CMocka tests. */
#include "support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void *counting_alloc(size_t size, void *user_data)
{
    test_allocator *t = user_data;
    if (t->fail_at >= 0 && t->allocs >= t->fail_at && !(t->transient && t->failures > 0)) {
        t->failures++;
        return NULL;
    }
    t->allocs++;
    return malloc(size);
}

static void counting_free(void *ptr, void *user_data)
{
    test_allocator *t = user_data;
    t->frees++;
    free(ptr);
}

void test_allocator_init(test_allocator *t, long fail_at)
{
    memset(t, 0, sizeof *t);
    t->hooks.alloc = counting_alloc;
    t->hooks.free = counting_free;
    t->hooks.user_data = t;
    t->fail_at = fail_at;
}

void expect_error_(const scm_error *err, scm_status got, scm_status status,
                   const char *file, int line, ...)
{
    va_list ap;
    const char *fragment;
    if (got != status)
        fail_msg("%s:%d: expected %s, got %s (%s)", file, line, scm_status_name(status),
                 scm_status_name(got), err->message);
    if (err->status != status)
        fail_msg("%s:%d: error struct holds %s, returned %s", file, line,
                 scm_status_name(err->status), scm_status_name(got));
    va_start(ap, line);
    while ((fragment = va_arg(ap, const char *)) != NULL)
        if (strstr(err->message, fragment) == NULL) {
            va_end(ap);
            fail_msg("%s:%d: message \"%s\" lacks \"%s\"", file, line, err->message,
                     fragment);
        }
    va_end(ap);
}

void assert_near_(double got, double want, double tol, const char *file, int line)
{
    double scale = fabs(want) > 1.0 ? fabs(want) : 1.0;
    if (!(fabs(got - want) <= tol * scale))
        fail_msg("%s:%d: got %.17g, want %.17g (tolerance %g)", file, line, got, want, tol);
}

/* Splits text at any of seps into at most cap words (the text is modified). */
static size_t split(char *text, const char *seps, char **words, size_t cap)
{
    size_t n = 0;
    char *tok = strtok(text, seps);
    while (tok != NULL && n < cap) {
        words[n++] = tok;
        tok = strtok(NULL, seps);
    }
    return n;
}

scm_complex *make_complex(const char *symbols, const char *simplices)
{
    char sym_buf[1024], simp_buf[1024];
    char *names[256], *groups[256], *members[4096];
    size_t sizes[256];
    size_t n_names, n_groups, g, total = 0;
    scm_complex *c = NULL;
    scm_error err;
    snprintf(sym_buf, sizeof sym_buf, "%s", symbols);
    snprintf(simp_buf, sizeof simp_buf, "%s", simplices);
    n_names = split(sym_buf, " ", names, 256);
    n_groups = split(simp_buf, "|", groups, 256);
    for (g = 0; g < n_groups; g++) {
        /* strtok is not re-entrant: split each group in its own pass. */
        char group[256];
        char *words[64];
        size_t i, n;
        snprintf(group, sizeof group, "%s", groups[g]);
        n = split(group, " ", words, 64);
        sizes[g] = n;
        for (i = 0; i < n; i++) {
            size_t j;
            for (j = 0; j < n_names; j++)
                if (strcmp(words[i], names[j]) == 0)
                    break;
            /* Point at the permanent copy of the name. */
            members[total++] = j < n_names ? names[j] : NULL;
        }
    }
    if (scm_complex_create_named(NULL, n_names, (const char *const *)names, n_groups,
                                 sizes, (const char *const *)members, &c, &err) != SCM_OK)
        fail_msg("make_complex(\"%s\", \"%s\"): %s", symbols, simplices, err.message);
    return c;
}

scm_complex *make_s1(void) { return make_complex("o p q r", "o p q|q r"); }
scm_complex *make_s2(void) { return make_complex("u v w", "u v|v w"); }

scm_space *make_space(size_t k, scm_complex **f)
{
    scm_space *sp = NULL;
    size_t i;
    expect_ok(scm_space_create(NULL, k, f, NULL, &sp, NULL));
    for (i = 0; i < k; i++)
        scm_complex_destroy(f[i]);
    return sp;
}

uint64_t rng_next(test_rng *r)
{
    uint64_t x = r->s ? r->s : 0x9e3779b97f4a7c15ull;
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    r->s = x;
    return x;
}

double rng_uniform(test_rng *r) { return (double)(rng_next(r) >> 11) / 9007199254740992.0; }

size_t rng_below(test_rng *r, size_t n) { return (size_t)(rng_next(r) % n); }

int is_subset(const size_t *a, size_t na, const size_t *b, size_t nb)
{
    size_t i, j;
    for (i = 0; i < na; i++) {
        for (j = 0; j < nb && b[j] != a[i]; j++)
            ;
        if (j == nb)
            return 0;
    }
    return 1;
}

scm_complex *random_complex(test_rng *r, size_t max_symbols, size_t max_size)
{
    size_t n = 1 + rng_below(r, max_symbols);
    size_t sizes[256], symbols[256 * 8], start[256];
    size_t n_simp = 0, total = 0, tries, i;
    int covered[64] = {0};
    char name_buf[64][8];
    const char *names[64];
    scm_complex *c = NULL;
    scm_error err;
    assert_true(n <= 64 && max_size <= 8);
    for (i = 0; i < n; i++) {
        snprintf(name_buf[i], sizeof name_buf[i], "s%zu", i);
        names[i] = name_buf[i];
    }
    for (tries = 0; tries < 3 * n && n_simp < 200; tries++) {
        size_t cand[8], k = 1 + rng_below(r, max_size < n ? max_size : n), m = 0, s;
        int ok = 1;
        while (m < k) { /* k distinct symbols */
            size_t x = rng_below(r, n), j;
            for (j = 0; j < m && cand[j] != x; j++)
                ;
            if (j == m)
                cand[m++] = x;
        }
        for (s = 0; s < n_simp && ok; s++)
            if (is_subset(cand, k, symbols + start[s], sizes[s]) ||
                is_subset(symbols + start[s], sizes[s], cand, k))
                ok = 0;
        if (!ok)
            continue;
        start[n_simp] = total;
        sizes[n_simp++] = k;
        for (i = 0; i < k; i++) {
            symbols[total++] = cand[i];
            covered[cand[i]] = 1;
        }
    }
    for (i = 0; i < n; i++)
        if (!covered[i]) { /* an isolated vertex is a simplex of its own */
            start[n_simp] = total;
            sizes[n_simp++] = 1;
            symbols[total++] = i;
        }
    if (scm_complex_create(NULL, n, names, n_simp, sizes, symbols, &c, &err) != SCM_OK)
        fail_msg("random_complex: %s", err.message);
    return c;
}

void random_state(test_rng *r, scm_state *state)
{
    scm_space *space = scm_state_space(state);
    size_t f, j;
    for (f = 0; f < scm_space_factor_count(space); f++) {
        scm_complex *c = scm_space_factor(space, f);
        size_t simplex = rng_below(r, scm_complex_simplex_count(c));
        size_t n = scm_complex_simplex_size(c, simplex);
        double w[SCM_MAX_SIMPLEX_SIZE], sum = 0.0;
        for (j = 0; j < n; j++) {
            w[j] = rng_below(r, 4) == 0 ? 0.0 : 0.05 + rng_uniform(r);
            sum += w[j];
        }
        if (sum == 0.0) {
            w[rng_below(r, n)] = 1.0;
            sum = 1.0;
        }
        for (j = 0; j < n; j++)
            w[j] /= sum;
        expect_ok(scm_state_set_factor(state, f, simplex, w, n, NULL));
    }
}

#if SCM_HAS_JSON
scm_file *load_example_file(const char *examples_dir, const char *name)
{
    char path[1024];
    scm_file *f = NULL;
    scm_error err;
    snprintf(path, sizeof path, "%s/%s", examples_dir, name);
    if (scm_file_load(NULL, path, &f, &err) != SCM_OK)
        fail_msg("%s", err.message);
    return f;
}
#endif
