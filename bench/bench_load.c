/* bench_load: models of many parameters -- a path-heavy character.
 * Creating a model of P = 10^4 to 10^6 named parameters (their names
 * checked for duplicates), and loading a scene file of one model of P =
 * 10^4 and 10^5 parameters (paths of P / 2 points, each bound to two of
 * them) on a chain of two vertices: the seconds each takes, best of 3. The
 * goals: under 1 s for either at its largest.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm.h>

#include "os.h"

/* Appends printf-formatted text to a growing buffer. */
typedef struct text {
    char *s;
    size_t len, cap;
} text;

static void add(text *t, const char *fmt, size_t a, size_t b)
{
    size_t n = (size_t)snprintf(NULL, 0, fmt, a, b);
    if (t->cap - t->len <= n) {
        t->cap = 2 * t->cap + n + 1;
        t->s = realloc(t->s, t->cap);
        if (t->s == NULL)
            exit(1);
    }
    snprintf(t->s + t->len, t->cap - t->len, fmt, a, b);
    t->len += n;
}

static text scene(size_t P)
{
    text t = {NULL, 0, 0};
    size_t i, v, p;
    add(&t, "{\"format\": \"scm-scene\", \"version\": 1, \"factors\": [{\"name\": \"f\", "
            "\"symbols\": [\"a\", \"b\"], \"simplices\": [[\"a\", \"b\"]]}], \"models\": "
            "[{\"name\": \"m\", \"factors\": [\"f\"], \"parameters\": [", 0, 0);
    for (i = 0; i < P; i++)
        add(&t, i ? ", \"p%zu\"" : "\"p%zu\"", i, 0);
    add(&t, "], \"vertices\": [", 0, 0);
    for (v = 0; v < 2; v++) {
        add(&t, v ? ", [" : "[", 0, 0);
        for (i = 0; i < P; i++)
            add(&t, i ? ", %zu" : "%zu", (i + v) % 97, 0);
        add(&t, "]", 0, 0);
    }
    /* Paths of 1000 points (a file's path holds at most 4096 segments). */
    add(&t, "], \"graphic\": {\"items\": [", 0, 0);
    for (p = 0; p < P / 2; p += 1000) {
        add(&t, p ? ", {\"path\": {\"ops\": \"M" : "{\"path\": {\"ops\": \"M", 0, 0);
        for (i = 1; i < 1000; i++)
            add(&t, " L", 0, 0);
        add(&t, "\", \"points\": [", 0, 0);
        for (i = p; i < p + 1000; i++)
            add(&t, i > p ? ", [\"p%zu\", \"p%zu\"]" : "[\"p%zu\", \"p%zu\"]", 2 * i, 2 * i + 1);
        add(&t, "], \"stroke\": [0, 0, 0, 1]}}", 0, 0);
    }
    add(&t, "], \"tug_points\": [{\"name\": \"t\", \"path\": 0, "
            "\"point\": 0}]}}], \"tug_points\": [{\"name\": \"t\", \"model\": \"m\", "
            "\"point\": \"t\"}]}", 0, 0);
    return t;
}

/* Seconds to create a model of P parameters named out of order. */
static double create(size_t P)
{
    char (*names)[24] = malloc(P * sizeof *names);
    const char **ptrs = malloc(P * sizeof *ptrs), *syms[] = {"a", "b"};
    const size_t size[] = {2}, simplex[] = {0, 1};
    scm_complex *c = NULL;
    scm_space *sp = NULL;
    scm_model *m = NULL;
    size_t i;
    double t0, t;
    for (i = 0; i < P; i++) {
        snprintf(names[i], sizeof names[i], "p%zu", (i * 7919) % P);
        ptrs[i] = names[i];
    }
    scm_complex_create(NULL, 2, syms, 1, size, simplex, &c, NULL);
    scm_space_create(NULL, 1, &c, NULL, &sp, NULL);
    t0 = clock_now();
    if (scm_model_create(NULL, sp, P, ptrs, &m, NULL) != SCM_OK)
        t0 = -1e300; /* said below */
    t = clock_now() - t0;
    scm_model_destroy(m);
    scm_space_destroy(sp);
    scm_complex_destroy(c);
    free(names);
    free(ptrs);
    return t;
}

int main(void)
{
    static const size_t sizes[] = {10000, 100000}, many[] = {10000, 100000, 1000000};
    size_t k, rep;
    printf("%8s %10s\n", "P", "create s");
    for (k = 0; k < sizeof many / sizeof many[0]; k++) {
        double t = create(many[k]);
        if (t > 1e299) {
            fprintf(stderr, "bench_load: creating a model of %zu parameters failed\n", many[k]);
            return 1;
        }
        printf("%8zu %10.3f\n", many[k], t);
    }
    printf("%8s %10s %10s\n", "P", "file KiB", "load s");
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        text t = scene(sizes[k]);
        double best = 1e300;
        for (rep = 0; rep < 3; rep++) {
            scm_file *f = NULL;
            scm_error err;
            double t0 = clock_now();
            if (scm_file_load_buffer(NULL, t.s, t.len, "bench", &f, &err) != SCM_OK) {
                fprintf(stderr, "bench_load: %s\n", err.message);
                return 1;
            }
            t0 = clock_now() - t0;
            best = t0 < best ? t0 : best;
            scm_file_destroy(f);
        }
        printf("%8zu %10zu %10.3f\n", sizes[k], t.len / 1024, best);
        free(t.s);
    }
    return 0;
}
