/* complex.c: simplicial complexes: construction, validation, adjacency. */
#include <math.h>
#include <string.h>

#include "complex.h"

#define FN_CREATE "scm_complex_create"

scm_complex_def scm_complex_default_def(void)
{
    scm_complex_def def;
    memset(&def, 0, sizeof def);
    def.struct_size = sizeof def;
    return def;
}

/* The rule's name (docs/design.md); scm_complex_default_def stays for 0.1's hosts. */
scm_complex_def scm_complex_def_init(void)
{
    return scm_complex_default_def();
}

static void complex_free(scm_complex *c)
{
    size_t i;
    scm_allocator a = c->alloc;
    if (c->symbol_names != NULL)
        for (i = 0; i < c->n_symbols; i++)
            scm__free(&a, c->symbol_names[i]);
    scm__free(&a, c->symbol_names);
    scm__free(&a, c->simplex_start);
    scm__free(&a, c->simplex_symbols);
    scm__free(&a, c->incidence_start);
    scm__free(&a, c->incidence);
    scm__free(&a, c);
}

void scm__format_simplex(const scm_complex *c, size_t simplex, char *buf, size_t cap)
{
    size_t i, len = 0;
    size_t begin = c->simplex_start[simplex], end = c->simplex_start[simplex + 1];
    buf[0] = '\0';
    scm__append(buf, cap, &len, "{");
    for (i = begin; i < end; i++)
        scm__append(buf, cap, &len, "%s%s", i > begin ? "," : "",
                    c->symbol_names[c->simplex_symbols[i]]);
    scm__append(buf, cap, &len, "}");
}

size_t scm__simplex_position(const scm_complex *c, size_t simplex, size_t symbol)
{
    size_t i, begin = c->simplex_start[simplex], end = c->simplex_start[simplex + 1];
    for (i = begin; i < end; i++)
        if (c->simplex_symbols[i] == symbol)
            return i - begin;
    return SCM__NONE;
}

static int simplex_contains_all(const scm_complex *c, size_t simplex,
                                const size_t *symbols, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (scm__simplex_position(c, simplex, symbols[i]) == SCM__NONE)
            return 0;
    return 1;
}

size_t scm__complex_find_simplex(const scm_complex *c, const size_t *symbols,
                                 size_t n, size_t prefer)
{
    size_t i, first = symbols[0];
    if (prefer < c->n_simplices && simplex_contains_all(c, prefer, symbols, n))
        return prefer;
    /* Every simplex containing the set contains its first symbol: only that
     * symbol's incidence list needs scanning. */
    for (i = c->incidence_start[first]; i < c->incidence_start[first + 1]; i++)
        if (simplex_contains_all(c, c->incidence[i], symbols, n))
            return c->incidence[i];
    return SCM__NONE;
}

/* ---- construction ------------------------------------------------------ */

static scm_status copy_names(scm_complex *c, const char *const *names, const char *fn,
                             scm_error *err)
{
    size_t i, j;
    for (i = 0; i < c->n_symbols; i++) {
        scm_status st = scm__check_name(names[i], "symbol", i, fn, err);
        if (st != SCM_OK)
            return st;
        for (j = 0; j < i; j++)
            if (strcmp(names[i], names[j]) == 0)
                return scm__fail(err, SCM_ERR_INVALID_COMPLEX,
                                 "symbols %zu and %zu are both named '%s'", j, i,
                                 names[i]);
    }
    for (i = 0; i < c->n_symbols; i++) {
        c->symbol_names[i] = scm__strdup(&c->alloc, names[i]);
        if (c->symbol_names[i] == NULL)
            return scm__fail(err, SCM_ERR_NO_MEMORY, FN_CREATE ": out of memory");
    }
    return SCM_OK;
}

static void sort_indices(size_t *v, size_t n)
{
    size_t i, j;
    for (i = 1; i < n; i++) { /* simplices are small: insertion sort */
        size_t x = v[i];
        for (j = i; j > 0 && v[j - 1] > x; j--)
            v[j] = v[j - 1];
        v[j] = x;
    }
}

static scm_status copy_simplices(scm_complex *c, const size_t *sizes,
                                 const size_t *symbols, scm_error *err)
{
    size_t s, i, at = 0;
    for (s = 0; s < c->n_simplices; s++) {
        size_t *mine = c->simplex_symbols + at;
        if (sizes[s] == 0)
            return scm__fail(err, SCM_ERR_INVALID_COMPLEX, "simplex %zu is empty", s);
        for (i = 0; i < sizes[s]; i++) {
            if (symbols[at + i] >= c->n_symbols)
                return scm__fail(err, SCM_ERR_INVALID_COMPLEX,
                                 "simplex %zu: symbol index %zu is out of range "
                                 "(%zu symbols)",
                                 s, symbols[at + i], c->n_symbols);
            mine[i] = symbols[at + i];
        }
        sort_indices(mine, sizes[s]);
        for (i = 1; i < sizes[s]; i++)
            if (mine[i] == mine[i - 1])
                return scm__fail(err, SCM_ERR_INVALID_COMPLEX,
                                 "simplex %zu: symbol '%s' appears more than once",
                                 s, c->symbol_names[mine[i]]);
        c->simplex_start[s] = at;
        at += sizes[s];
        if (sizes[s] > c->max_simplex_size)
            c->max_simplex_size = sizes[s];
    }
    c->simplex_start[c->n_simplices] = at;
    return SCM_OK;
}

static scm_status build_incidence(scm_complex *c, scm_error *err)
{
    size_t s, i, total = c->simplex_start[c->n_simplices];
    size_t *fill;
    c->incidence_start = scm__calloc(&c->alloc, c->n_symbols + 1, sizeof(size_t));
    c->incidence = scm__calloc(&c->alloc, total, sizeof(size_t));
    if (c->incidence_start == NULL || c->incidence == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, FN_CREATE ": out of memory");
    for (i = 0; i < total; i++)
        c->incidence_start[c->simplex_symbols[i] + 1]++;
    for (i = 0; i < c->n_symbols; i++) {
        if (c->incidence_start[i + 1] == 0)
            return scm__fail(err, SCM_ERR_INVALID_COMPLEX,
                             "symbol '%s' (%zu) belongs to no simplex",
                             c->symbol_names[i], i);
        c->incidence_start[i + 1] += c->incidence_start[i];
    }
    /* Second pass fills the lists; simplices go in increasing order. */
    fill = c->incidence_start; /* reuse as cursors, restored below */
    for (s = 0; s < c->n_simplices; s++)
        for (i = c->simplex_start[s]; i < c->simplex_start[s + 1]; i++)
            c->incidence[fill[c->simplex_symbols[i]]++] = s;
    for (i = c->n_symbols; i > 0; i--)
        fill[i] = fill[i - 1];
    fill[0] = 0;
    return SCM_OK;
}

/* Only top-level simplices are given (footnote 3 of the paper), so none may
 * lie inside another. Any simplex containing s contains s's first symbol:
 * scanning that symbol's incidence list finds them all. */
static scm_status check_no_faces(const scm_complex *c, scm_error *err)
{
    size_t s, i;
    for (s = 0; s < c->n_simplices; s++) {
        size_t begin = c->simplex_start[s], n = c->simplex_start[s + 1] - begin;
        size_t first = c->simplex_symbols[begin];
        for (i = c->incidence_start[first]; i < c->incidence_start[first + 1]; i++) {
            size_t t = c->incidence[i];
            size_t nt = c->simplex_start[t + 1] - c->simplex_start[t];
            char a[160], b[160];
            if (t == s || nt < n || (nt == n && t > s))
                continue;
            if (!simplex_contains_all(c, t, c->simplex_symbols + begin, n))
                continue;
            scm__format_simplex(c, s, a, sizeof a);
            scm__format_simplex(c, t, b, sizeof b);
            if (nt == n)
                return scm__fail(err, SCM_ERR_INVALID_COMPLEX,
                                 "simplex %zu %s repeats simplex %zu %s", s, a, t, b);
            return scm__fail(err, SCM_ERR_INVALID_COMPLEX,
                             "simplex %zu %s is a face of simplex %zu %s", s, a, t, b);
        }
    }
    return SCM_OK;
}

scm_status scm_complex_create(const scm_complex_def *def, size_t n_symbols,
                              const char *const *symbol_names, size_t n_simplices,
                              const size_t *simplex_sizes,
                              const size_t *simplex_symbols, scm_complex **out,
                              scm_error *err)
{
    scm_allocator alloc;
    scm_complex *c;
    scm_status st;
    size_t s, total = 0;

    SCM__CHECK_ARG(err, FN_CREATE, out);
    SCM__CHECK_ARG(err, FN_CREATE, symbol_names);
    SCM__CHECK_ARG(err, FN_CREATE, simplex_sizes);
    SCM__CHECK_ARG(err, FN_CREATE, simplex_symbols);
    st = SCM__DEF_ALLOCATOR(def, NULL, &alloc, FN_CREATE, err);
    if (st != SCM_OK)
        return st;
    if (n_symbols == 0)
        return scm__fail(err, SCM_ERR_INVALID_COMPLEX, FN_CREATE ": complex has no symbols");
    if (n_simplices == 0)
        return scm__fail(err, SCM_ERR_INVALID_COMPLEX, FN_CREATE ": complex has no simplices");
    for (s = 0; s < n_simplices; s++) {
        if (simplex_sizes[s] > SCM_MAX_SIMPLEX_SIZE)
            return scm__fail(err, SCM_ERR_LIMIT,
                             FN_CREATE ": simplex %zu has %zu symbols, more than "
                             "SCM_MAX_SIMPLEX_SIZE (%d)", s, simplex_sizes[s],
                             SCM_MAX_SIMPLEX_SIZE);
        total += simplex_sizes[s];
        if (total < simplex_sizes[s])
            return scm__fail(err, SCM_ERR_LIMIT, FN_CREATE ": too many simplices");
    }

    c = scm__calloc(&alloc, 1, sizeof *c);
    if (c == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, FN_CREATE ": out of memory");
    scm__ref_init(&c->refs);
    c->alloc = alloc;
    c->n_symbols = n_symbols;
    c->n_simplices = n_simplices;
    c->symbol_names = scm__calloc(&alloc, n_symbols, sizeof(char *));
    c->simplex_start = scm__calloc(&alloc, n_simplices + 1, sizeof(size_t));
    c->simplex_symbols = scm__calloc(&alloc, total, sizeof(size_t));
    if (c->symbol_names == NULL || c->simplex_start == NULL || c->simplex_symbols == NULL)
        st = scm__fail(err, SCM_ERR_NO_MEMORY, FN_CREATE ": out of memory");
    if (st == SCM_OK)
        st = copy_names(c, symbol_names, FN_CREATE, err);
    if (st == SCM_OK)
        st = copy_simplices(c, simplex_sizes, simplex_symbols, err);
    if (st == SCM_OK)
        st = build_incidence(c, err);
    if (st == SCM_OK)
        st = check_no_faces(c, err);
    if (st != SCM_OK) {
        complex_free(c);
        return st;
    }
    *out = c;
    return scm__ok(err);
}

scm_status scm_complex_create_named(const scm_complex_def *def, size_t n_symbols,
                                    const char *const *symbol_names,
                                    size_t n_simplices, const size_t *simplex_sizes,
                                    const char *const *simplex_symbol_names,
                                    scm_complex **out, scm_error *err)
{
    static const char fn[] = "scm_complex_create_named";
    scm_allocator alloc;
    size_t *indices;
    size_t s, i, j, at = 0, total = 0;
    scm_status st;

    SCM__CHECK_ARG(err, fn, symbol_names);
    SCM__CHECK_ARG(err, fn, simplex_sizes);
    SCM__CHECK_ARG(err, fn, simplex_symbol_names);
    SCM__CHECK_ARG(err, fn, out);
    for (s = 0; s < n_simplices; s++) {
        if (simplex_sizes[s] > SCM_MAX_SIMPLEX_SIZE)
            return scm__fail(err, SCM_ERR_LIMIT,
                             "%s: simplex %zu has %zu symbols, more than SCM_MAX_SIMPLEX_SIZE "
                             "(%d)", fn, s, simplex_sizes[s], SCM_MAX_SIMPLEX_SIZE);
        total += simplex_sizes[s];
    }
    st = SCM__DEF_ALLOCATOR(def, NULL, &alloc, fn, err);
    if (st != SCM_OK)
        return st;
    indices = scm__calloc(&alloc, total, sizeof(size_t));
    if (indices == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    for (s = 0; s < n_simplices && st == SCM_OK; s++) {
        for (i = 0; i < simplex_sizes[s] && st == SCM_OK; i++, at++) {
            const char *name = simplex_symbol_names[at];
            for (j = 0; j < n_symbols; j++)
                if (name != NULL && symbol_names[j] != NULL &&
                    strcmp(name, symbol_names[j]) == 0)
                    break;
            if (j == n_symbols)
                st = scm__fail(err, SCM_ERR_UNKNOWN_NAME,
                               "%s: simplex %zu: unknown symbol '%s'", fn, s,
                               name ? name : "(NULL)");
            indices[at] = j;
        }
    }
    if (st == SCM_OK)
        st = scm__within(err, scm_complex_create(def, n_symbols, symbol_names, n_simplices,
                                                 simplex_sizes, indices, out, err), fn);
    scm__free(&alloc, indices);
    return st;
}

scm_complex *scm_complex_reference(scm_complex *c)
{
    if (c != NULL)
        scm__ref_inc(&c->refs);
    return c;
}

void scm_complex_destroy(scm_complex *c)
{
    if (c != NULL && scm__ref_dec(&c->refs))
        complex_free(c);
}

/* ---- queries ----------------------------------------------------------- */

size_t scm_complex_symbol_count(const scm_complex *c) { return c ? c->n_symbols : 0; }

const char *scm_complex_symbol_name(const scm_complex *c, size_t symbol)
{
    return (c != NULL && symbol < c->n_symbols) ? c->symbol_names[symbol] : NULL;
}

size_t scm_complex_simplex_count(const scm_complex *c) { return c ? c->n_simplices : 0; }

size_t scm_complex_simplex_size(const scm_complex *c, size_t simplex)
{
    if (c == NULL || simplex >= c->n_simplices)
        return 0;
    return c->simplex_start[simplex + 1] - c->simplex_start[simplex];
}

const size_t *scm_complex_simplex_symbols(const scm_complex *c, size_t simplex,
                                          size_t *size)
{
    size_t n = scm_complex_simplex_size(c, simplex);
    if (size != NULL)
        *size = n;
    return n ? c->simplex_symbols + c->simplex_start[simplex] : NULL;
}

size_t scm_complex_max_simplex_size(const scm_complex *c)
{
    return c ? c->max_simplex_size : 0;
}

scm_status scm_complex_symbol_index(const scm_complex *c, const char *name,
                                    size_t *symbol, scm_error *err)
{
    static const char fn[] = "scm_complex_symbol_index";
    size_t i;
    SCM__CHECK_PARAM(err, fn, c, "complex");
    SCM__CHECK_ARG(err, fn, name);
    SCM__CHECK_ARG(err, fn, symbol);
    for (i = 0; i < c->n_symbols; i++)
        if (strcmp(c->symbol_names[i], name) == 0) {
            *symbol = i;
            return scm__ok(err);
        }
    return scm__fail(err, SCM_ERR_UNKNOWN_NAME, "no symbol named '%s'", name);
}

scm_status scm_complex_simplices_containing(const scm_complex *c, const size_t *face,
                                            size_t face_len, size_t *simplices,
                                            size_t capacity, size_t *count,
                                            scm_error *err)
{
    static const char fn[] = "scm_complex_simplices_containing";
    size_t i, j, found = 0;
    SCM__CHECK_PARAM(err, fn, c, "complex");
    SCM__CHECK_ARG(err, fn, face);
    SCM__CHECK_ARG(err, fn, count);
    if (capacity > 0)
        SCM__CHECK_ARG(err, fn, simplices);
    if (face_len == 0)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: the face is empty", fn);
    for (i = 0; i < face_len; i++) {
        if (face[i] >= c->n_symbols)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE,
                             "%s: face[%zu] = %zu, but the complex has %zu symbols",
                             fn, i, face[i], c->n_symbols);
        for (j = 0; j < i; j++)
            if (face[j] == face[i])
                return scm__fail(err, SCM_ERR_INVALID_ARGUMENT,
                                 "%s: symbol '%s' appears twice in the face", fn,
                                 c->symbol_names[face[i]]);
    }
    for (i = c->incidence_start[face[0]]; i < c->incidence_start[face[0] + 1]; i++)
        if (simplex_contains_all(c, c->incidence[i], face, face_len)) {
            if (found < capacity)
                simplices[found] = c->incidence[i];
            found++;
        }
    *count = found;
    return scm__ok(err);
}

/* ---- membership -------------------------------------------------------- */

/* True when every symbol weighing more than tol belongs to simplex. */
static int support_inside(const scm_complex *c, const double *w, double tol,
                          size_t simplex)
{
    size_t i;
    for (i = 0; i < c->n_symbols; i++)
        if (w[i] > tol && scm__simplex_position(c, simplex, i) == SCM__NONE)
            return 0;
    return 1;
}

static scm_status support_nowhere(const scm_complex *c, const double *w, double tol,
                                  const char *what, scm_error *err)
{
    char buf[200];
    size_t i, len = 0;
    buf[0] = '\0';
    for (i = 0; i < c->n_symbols; i++)
        if (w[i] > tol)
            scm__append(buf, sizeof buf, &len, "%s%s", len ? "," : "", c->symbol_names[i]);
    return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX,
                     "%s: the non-zero weights {%s} lie in no simplex", what, buf);
}

scm_status scm__complex_locate(const scm_complex *c, const double *w,
                               double tol, size_t prefer, const char *what,
                               size_t *simplex, scm_error *err)
{
    size_t i, first = SCM__NONE;
    double sum = 0.0;
    for (i = 0; i < c->n_symbols; i++) {
        const char *name = c->symbol_names[i];
        if (!isfinite(w[i]))
            return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: weight of symbol '%s' is %g",
                             what, name, w[i]);
        if (w[i] < -tol)
            return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX,
                             "%s: weight of symbol '%s' is %.17g, below 0", what, name,
                             w[i]);
        if (w[i] > 1.0 + tol)
            return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX,
                             "%s: weight of symbol '%s' is %.17g, above 1", what, name,
                             w[i]);
        if (w[i] > tol && first == SCM__NONE)
            first = i;
        sum += w[i];
    }
    if (fabs(sum - 1.0) > tol)
        return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX,
                         "%s: weights sum to %.17g, not 1", what, sum);
    if (first == SCM__NONE) /* only possible with a tolerance near 1/n */
        return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX,
                         "%s: no weight exceeds the tolerance %g", what, tol);
    if (prefer < c->n_simplices && support_inside(c, w, tol, prefer)) {
        *simplex = prefer;
        return SCM_OK;
    }
    /* Any simplex holding the support holds its first symbol. */
    for (i = c->incidence_start[first]; i < c->incidence_start[first + 1]; i++)
        if (support_inside(c, w, tol, c->incidence[i])) {
            *simplex = c->incidence[i];
            return SCM_OK;
        }
    return support_nowhere(c, w, tol, what, err);
}

scm_status scm_complex_locate(const scm_complex *c, const double *weights,
                              size_t n_weights, double tolerance, size_t *simplex,
                              scm_error *err)
{
    static const char fn[] = "scm_complex_locate";
    scm_status st;
    SCM__CHECK_PARAM(err, fn, c, "complex");
    SCM__CHECK_ARG(err, fn, weights);
    SCM__CHECK_ARG(err, fn, simplex);
    if (n_weights != c->n_symbols)
        return scm__fail(err, SCM_ERR_SIZE, "%s: %zu weights given, the complex has %zu "
                         "symbols", fn, n_weights, c->n_symbols);
    if (!(tolerance >= 0.0 && tolerance < 0.5))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT,
                         "%s: tolerance %g is not in [0, 0.5)", fn, tolerance);
    st = scm__complex_locate(c, weights, tolerance, SCM__NONE, fn, simplex, err);
    return st == SCM_OK ? scm__ok(err) : st;
}
