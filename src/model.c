/* model.c: the multilinear re-parameterization map and per-zone values. */
#include <math.h>
#include <string.h>

#include "model.h"
#include "scm_hysteresis.h"

scm_model_def scm_model_default_def(void)
{
    scm_model_def def;
    memset(&def, 0, sizeof def);
    def.struct_size = sizeof def;
    return def;
}

/* The rule's name (docs/design.md); scm_model_default_def stays for 0.1's hosts. */
scm_model_def scm_model_def_init(void)
{
    return scm_model_default_def();
}

static void model_free(scm_model *m)
{
    size_t i;
    scm_allocator a = m->alloc;
    if (m->param_names != NULL)
        for (i = 0; i < m->n_params; i++)
            scm__free(&a, m->param_names[i]);
    scm__free(&a, m->param_names);
    scm__free(&a, m->param_sorted);
    scm__free(&a, m->configs);
    scm__free(&a, m->discrete_default);
    scm__free(&a, m->zone_discrete_zone);
    scm__free(&a, m->zone_discrete_values);
    for (i = 0; i < m->n_hyst; i++)
        scm__free(&a, m->hyst[i].data);
    scm__free(&a, m->hyst);
    scm__free(&a, m->param_mode);
    scm_space_destroy(m->space);
    scm__free(&a, m);
}

static scm_status check_param_names(size_t n, const char *const *names, const char *fn,
                                    scm_error *err)
{
    size_t i;
    for (i = 0; i < n; i++) {
        scm_status st = scm__check_name(names[i], "parameter", i, fn, err);
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}

/* m->param_sorted from the model's names; refuses a name given twice
 * (sorted, that is O(P log P): a pairwise check took minutes at 10^6). */
static scm_status sort_param_names(scm_model *m, const char *fn, scm_error *err)
{
    const scm__named *dup;
    size_t i;
    for (i = 0; i < m->n_params; i++) {
        m->param_sorted[i].name = m->param_names[i];
        m->param_sorted[i].index = i;
    }
    scm__names_sort(m->param_sorted, m->n_params);
    dup = scm__names_duplicate(m->param_sorted, m->n_params);
    if (dup != NULL)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: parameters %zu and %zu are both "
                         "named '%s'", fn, dup[0].index, dup[1].index, dup[0].name);
    return SCM_OK;
}

scm_status scm_model_create(const scm_model_def *def, scm_space *space, size_t n_params,
                            const char *const *param_names, scm_model **out,
                            scm_error *err)
{
    static const char fn[] = "scm_model_create";
    scm_allocator alloc;
    scm_model *m;
    scm_status st;
    size_t i, n_values, discrete = 0;

    SCM__CHECK_ARG(err, fn, space);
    SCM__CHECK_ARG(err, fn, param_names);
    SCM__CHECK_ARG(err, fn, out);
    st = SCM__DEF_ALLOCATOR(def, &space->alloc, &alloc, fn, err);
    if (st != SCM_OK)
        return st;
    if (def != NULL && SCM__DEF_HAS(def, scm_model_def, discrete_count))
        discrete = def->discrete_count;
    if (n_params == 0)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: a model needs at least one "
                         "parameter", fn);
    if (!scm__mul(space->vertex_count, n_params, &n_values) ||
        !scm__mul(n_values, sizeof(double), &i) ||
        !scm__mul(discrete, sizeof(int32_t), &i))
        return scm__fail(err, SCM_ERR_LIMIT, "%s: %zu vertices x %zu parameters is too "
                         "large", fn, space->vertex_count, n_params);
    st = check_param_names(n_params, param_names, fn, err);
    if (st != SCM_OK)
        return st;

    m = scm__calloc(&alloc, 1, sizeof *m);
    if (m == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    m->alloc = alloc;
    m->id = scm__unique_id();
    m->space = scm_space_reference(space);
    m->n_params = n_params;
    m->discrete_count = discrete;
    m->param_names = scm__calloc(&alloc, n_params, sizeof(char *));
    m->param_sorted = scm__calloc(&alloc, n_params, sizeof *m->param_sorted);
    m->configs = scm__calloc(&alloc, n_values, sizeof(double));
    m->discrete_default = scm__calloc(&alloc, discrete, sizeof(int32_t));
    m->param_mode = scm__calloc(&alloc, n_params, 1);
    st = (m->param_names && m->param_sorted && m->configs && m->discrete_default &&
          m->param_mode)
             ? SCM_OK : SCM_ERR_NO_MEMORY;
    for (i = 0; i < n_params && st == SCM_OK; i++) {
        m->param_names[i] = scm__strdup(&alloc, param_names[i]);
        if (m->param_names[i] == NULL)
            st = SCM_ERR_NO_MEMORY;
    }
    if (st != SCM_OK) {
        model_free(m);
        return scm__fail(err, st, "%s: out of memory", fn);
    }
    st = sort_param_names(m, fn, err);
    if (st != SCM_OK) {
        model_free(m);
        return st;
    }
    scm__ref_init(&m->refs);
    *out = m;
    return scm__ok(err);
}

scm_model *scm_model_reference(scm_model *m)
{
    if (m != NULL)
        scm__ref_inc(&m->refs);
    return m;
}

void scm_model_destroy(scm_model *m)
{
    if (m != NULL && scm__ref_dec(&m->refs))
        model_free(m);
}

scm_space *scm_model_space(const scm_model *m) { return m ? m->space : NULL; }
size_t scm_model_param_count(const scm_model *m) { return m ? m->n_params : 0; }

const char *scm_model_param_name(const scm_model *m, size_t param)
{
    return (m != NULL && param < m->n_params) ? m->param_names[param] : NULL;
}

scm_status scm_model_param_index(const scm_model *m, const char *name, size_t *param,
                                 scm_error *err)
{
    static const char fn[] = "scm_model_param_index";
    const scm__named *found;
    SCM__CHECK_PARAM(err, fn, m, "model");
    SCM__CHECK_ARG(err, fn, name);
    SCM__CHECK_ARG(err, fn, param);
    found = scm__names_find(m->param_sorted, m->n_params, name);
    if (found == NULL)
        return scm__fail(err, SCM_ERR_UNKNOWN_NAME, "%s: no parameter named '%s'", fn, name);
    *param = found->index;
    return scm__ok(err);
}

/* ---- vertex configurations --------------------------------------------- */

/* NaN/Inf check over count configurations starting at vertex first. */
static scm_status check_finite(const scm_model *m, const double *values, size_t count,
                               size_t first, const char *fn, scm_error *err)
{
    size_t i;
    for (i = 0; i < count * m->n_params; i++)
        if (!isfinite(values[i])) {
            char name[256];
            scm__vertex_name(m->space, first + i / m->n_params, name, sizeof name);
            return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: vertex %s (%zu), parameter '%s' "
                             "is %g", fn, name, first + i / m->n_params,
                             m->param_names[i % m->n_params], values[i]);
        }
    return SCM_OK;
}

static scm_status check_config_len(const scm_model *m, size_t n, const char *fn,
                                   scm_error *err)
{
    if (n != m->n_params)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the model has %zu parameters, %zu "
                         "values given", fn, m->n_params, n);
    return SCM_OK;
}

static scm_status set_vertex(scm_model *m, size_t vertex, const double *config, size_t n,
                             const char *fn, scm_error *err)
{
    scm_status st;
    SCM__CHECK_ARG(err, fn, config);
    st = check_config_len(m, n, fn, err);
    if (st == SCM_OK)
        st = check_finite(m, config, 1, vertex, fn, err);
    if (st != SCM_OK)
        return st;
    memcpy(m->configs + vertex * m->n_params, config, n * sizeof(double));
    scm__model_changed(m);
    return scm__ok(err);
}

scm_status scm_model_set_vertex(scm_model *m, const size_t *symbols, size_t n_symbols,
                                const double *config, size_t n, scm_error *err)
{
    static const char fn[] = "scm_model_set_vertex";
    size_t vertex;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, m, "model");
    SCM__CHECK_ARG(err, fn, symbols);
    SCM__CHECK_ARG(err, fn, config);
    st = scm_space_vertex_index(m->space, symbols, n_symbols, &vertex, err);
    if (st != SCM_OK)
        return scm__within(err, st, fn);
    return set_vertex(m, vertex, config, n, fn, err);
}

scm_status scm_model_set_vertex_named(scm_model *m, const char *const *symbols,
                                      size_t n_symbols, const double *config, size_t n,
                                      scm_error *err)
{
    static const char fn[] = "scm_model_set_vertex_named";
    size_t vertex;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, m, "model");
    SCM__CHECK_ARG(err, fn, symbols);
    SCM__CHECK_ARG(err, fn, config);
    st = scm_space_vertex_index_named(m->space, symbols, n_symbols, &vertex, err);
    if (st != SCM_OK)
        return scm__within(err, st, fn);
    return set_vertex(m, vertex, config, n, fn, err);
}

scm_status scm_model_set_vertices(scm_model *m, const double *configs, size_t n,
                                  scm_error *err)
{
    static const char fn[] = "scm_model_set_vertices";
    size_t total;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, m, "model");
    SCM__CHECK_ARG(err, fn, configs);
    total = m->space->vertex_count * m->n_params;
    if (n != total)
        return scm__fail(err, SCM_ERR_SIZE, "%s: %zu vertices x %zu parameters = %zu "
                         "values expected, %zu given", fn, m->space->vertex_count,
                         m->n_params, total, n);
    st = check_finite(m, configs, m->space->vertex_count, 0, fn, err);
    if (st != SCM_OK)
        return st;
    memcpy(m->configs, configs, n * sizeof(double));
    scm__model_changed(m);
    return scm__ok(err);
}

scm_status scm_model_get_vertex(const scm_model *m, size_t vertex, double *config,
                                size_t n, scm_error *err)
{
    static const char fn[] = "scm_model_get_vertex";
    scm_status st;
    SCM__CHECK_PARAM(err, fn, m, "model");
    SCM__CHECK_ARG(err, fn, config);
    if (vertex >= m->space->vertex_count)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: vertex %zu is out of range "
                         "(%zu vertices)", fn, vertex, m->space->vertex_count);
    st = check_config_len(m, n, fn, err);
    if (st != SCM_OK)
        return st;
    memcpy(config, m->configs + vertex * m->n_params, n * sizeof(double));
    return scm__ok(err);
}

scm_status scm_model_get_vertices(const scm_model *m, double *configs, size_t n,
                                  scm_error *err)
{
    static const char fn[] = "scm_model_get_vertices";
    SCM__CHECK_PARAM(err, fn, m, "model");
    SCM__CHECK_ARG(err, fn, configs);
    if (n != m->space->vertex_count * m->n_params)
        return scm__fail(err, SCM_ERR_SIZE, "%s: %zu values expected, buffer holds %zu",
                         fn, m->space->vertex_count * m->n_params, n);
    memcpy(configs, m->configs, n * sizeof(double));
    return scm__ok(err);
}

/* ---- zone data (hysteresis.c sets it) ---------------------------------- */

size_t scm__model_find_zone_data(const scm_model *m, size_t param, size_t zone, int *found)
{
    size_t lo = 0, hi = m->n_hyst;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        const struct scm__hyst_entry *e = &m->hyst[mid];
        if (e->param < param || (e->param == param && e->zone < zone))
            lo = mid + 1;
        else
            hi = mid;
    }
    *found = lo < m->n_hyst && m->hyst[lo].param == param && m->hyst[lo].zone == zone;
    return lo;
}

const double *scm__model_zone_data(const scm_model *m, size_t param, size_t zone)
{
    int found;
    size_t at = scm__model_find_zone_data(m, param, zone, &found);
    return found ? m->hyst[at].data : NULL;
}

const double *scm__model_relative_data(const scm_model *m, const scm_state *s,
                                      const size_t *params, size_t r, size_t *zone)
{
    size_t p = params ? params[r] : r;
    if (m->n_hyst == 0 || m->param_mode[p] != SCM_PARAM_SEMI_CONSERVATIVE)
        return NULL;
    if (*zone == SCM__NONE)
        *zone = scm_state_zone(s);
    return scm__model_zone_data(m, p, *zone);
}

/* grad (the zone's weight count, overwritten) = the gradient of
 * sum_c lambda(corner c) data[c] at s, columns as scm_model_jacobian's. */
static void corner_data_gradient(const scm_state *s, const double *data, double *grad)
{
    scm__zone_walk z;
    size_t c = 0;
    memset(grad, 0, scm_state_zone_weight_count(s) * sizeof(double));
    scm__walk_start(&z, s);
    do
        scm__walk_add_gradient(&z, data[c++], grad);
    while (scm__walk_next(&z));
}

/* ---- zone kernels ------------------------------------------------------ */

/* Corners gathered before a sweep over out[], and how much of out[] a
 * sweep keeps in the first-level cache while every gathered corner adds
 * to it: out[] is read and written once per EVAL_GATHER corners rather
 * than once per corner, and the configurations are read once. */
#define EVAL_GATHER 32
#define EVAL_CHUNK 512

/* The terms of a group of corners at entry i of their configurations, one
 * expression for every path (all rows or a few, fresh or not), so that a
 * compiler allowed to fuse multiplications and additions (the FMA build of
 * scripts/cross) fuses them alike: the rows' values are then the same bits
 * whichever call asked for them. C adds left to right: corner order. */
#define TERMS1(i) w[0] * x0[i]
#define TERMS2(i) TERMS1(i) + w[1] * x1[i]
#define TERMS3(i) TERMS2(i) + w[2] * x2[i]
#define TERMS4(i) TERMS3(i) + w[3] * x3[i]
#define TERMS5(i) TERMS4(i) + w[4] * x4[i]
#define TERMS6(i) TERMS5(i) + w[5] * x5[i]
#define TERMS7(i) TERMS6(i) + w[6] * x6[i]
#define TERMS8(i) TERMS7(i) + w[7] * x7[i]

/* One pass of a group of g (1 to 8) corners over out[lo, hi), entry i of
 * row r (r, or params[r]), each sum starting from `start` (out[r], or 0.0
 * for the first corners). */
#define ADD_GROUP(start, i)                                                       \
    do {                                                                          \
        switch (g) {                                                              \
        case 8: for (r = lo; r < hi; r++) out[r] = (start) + TERMS8(i); break;    \
        case 7: for (r = lo; r < hi; r++) out[r] = (start) + TERMS7(i); break;    \
        case 6: for (r = lo; r < hi; r++) out[r] = (start) + TERMS6(i); break;    \
        case 5: for (r = lo; r < hi; r++) out[r] = (start) + TERMS5(i); break;    \
        case 4: for (r = lo; r < hi; r++) out[r] = (start) + TERMS4(i); break;    \
        case 3: for (r = lo; r < hi; r++) out[r] = (start) + TERMS3(i); break;    \
        case 2: for (r = lo; r < hi; r++) out[r] = (start) + TERMS2(i); break;    \
        default: for (r = lo; r < hi; r++) out[r] = (start) + TERMS1(i);          \
        }                                                                         \
    } while (0)

/* The most corners one pass over out[] adds: each pass reads and writes
 * out[] once, so more corners a pass is fewer bytes moved a corner; eight
 * pointers and weights still fit x86-64's and AArch64's registers. */
#define EVAL_GROUP 8

/* out[r] += w[c] x[c][r] (x[c][params[r]] with params) for the nc corners,
 * or, when fresh, out[r] = the sum from 0: in corner order for each r, so
 * the sums are those of one corner at a time to the last bit. Up to
 * EVAL_GROUP corners a pass over a chunk of out[], their pointers and
 * weights in locals (restrict: out[] is none of them) so that the pass
 * vectorises, with AVX2 where the processor has it. */
SCM__VECTOR_CLONES
static void add_corners(double *restrict out, size_t n, const size_t *params,
                        const double *weights, const double *const *x, size_t nc, int fresh)
{
    size_t lo, r, c, g, j;
    for (lo = 0; lo < n; lo += EVAL_CHUNK) {
        size_t hi = n - lo < EVAL_CHUNK ? n : lo + EVAL_CHUNK;
        for (c = 0; c < nc; c += g) {
            const double *restrict x0, *restrict x1, *restrict x2, *restrict x3;
            const double *restrict x4, *restrict x5, *restrict x6, *restrict x7;
            double w[EVAL_GROUP];
            int first = fresh && c == 0;
            g = nc - c < EVAL_GROUP ? nc - c : EVAL_GROUP;
            for (j = 0; j < EVAL_GROUP; j++) /* unused ones: a real pointer, weight 0 */
                w[j] = j < g ? weights[c + j] : 0.0;
            x0 = x[c];
            x1 = g > 1 ? x[c + 1] : x0;
            x2 = g > 2 ? x[c + 2] : x0;
            x3 = g > 3 ? x[c + 3] : x0;
            x4 = g > 4 ? x[c + 4] : x0;
            x5 = g > 5 ? x[c + 5] : x0;
            x6 = g > 6 ? x[c + 6] : x0;
            x7 = g > 7 ? x[c + 7] : x0;
            if (params != NULL && first)
                ADD_GROUP(0.0, params[r]);
            else if (params != NULL)
                ADD_GROUP(out[r], params[r]);
            else if (first)
                ADD_GROUP(0.0, r);
            else
                ADD_GROUP(out[r], r);
        }
    }
}

/* Rows few enough (a tug's few parameters) that add_corners' set-up for
 * sweeping long rows costs more than the sums. */
#define EVAL_FEW_ROWS 8

/* add_corners, or for a few rows one sum a row over the gathered corners,
 * in corner order as add_corners adds them, and so the same bits. */
static void add_gathered(double *out, size_t n, const size_t *params, const double *w,
                         const double *const *x, size_t nc, int fresh)
{
    size_t r, c;
    if (n > EVAL_FEW_ROWS) {
        add_corners(out, n, params, w, x, nc, fresh);
        return;
    }
    for (r = 0; r < n; r++) {
        size_t i = params != NULL ? params[r] : r;
        double sum = fresh ? 0.0 : out[r];
        for (c = 0; c < nc; c++)
            sum = sum + w[c] * x[c][i];
        out[r] = sum;
    }
}

void scm__model_eval_zone(const scm_model *m, const scm_state *s, const size_t *params,
                          size_t n, double *out)
{
    scm__corner_walk cw;
    scm__zone_walk z;
    size_t r, zone = SCM__NONE, nc = 0;
    double w[EVAL_GATHER];
    const double *x[EVAL_GATHER];
    int fresh = 1; /* out[] holds nothing yet */
    scm__corner_start(&cw, s);
    do {
        double wc = cw.prod[cw.z.k];
        if (wc == 0.0)
            continue; /* most corners, at a vertex or on a face */
        w[nc] = wc;
        x[nc++] = m->configs + cw.off[cw.z.k] * m->n_params;
        if (nc == EVAL_GATHER) {
            add_gathered(out, n, params, w, x, nc, fresh);
            nc = 0;
            fresh = 0;
        }
    } while (scm__corner_next(&cw));
    if (nc > 0)
        add_gathered(out, n, params, w, x, nc, fresh);
    else if (fresh) /* not reached: a zone has a corner of positive weight */
        memset(out, 0, n * sizeof(double));
    for (r = 0; r < n && m->n_hyst > 0; r++) { /* relative values of the zone's own */
        const double *data = scm__model_relative_data(m, s, params, r, &zone);
        size_t c = 0;
        if (data == NULL)
            continue;
        out[r] = 0.0;
        scm__walk_start(&z, s);
        do
            out[r] += scm__walk_weight(&z) * data[c++];
        while (scm__walk_next(&z));
    }
}

/* Rows the depth-first Jacobian takes (a tug's few tugged quantities); more
 * rows (a whole model's Jacobian) walk the corners instead. */
#define JAC_TREE_ROWS 16

/* The zone's corners as a tree, factor 0 at the root: for the subtree at
 * depth i reached with prefix = prod_{j<i} w_j and vertex offset `base`,
 * val[r] = sum over its corners of x_r(corner) prod_{j>=i} w_j, and every
 * column (i, a) gains prefix x (the value below a): the sum over corners
 * with c_i = a of x_r prod_{j!=i} w_j, which is d lambda . x / d w_i(a).
 * Each subtree's value is computed once, so a row costs a few operations a
 * corner rather than the 2K products of a corner's prefix and suffix. */
typedef struct jac_tree {
    const scm_model *m;
    scm__zone_walk z;
    const size_t *params;
    size_t n, cols, col_start[SCM_MAX_FACTORS];
    double *out;
    double scratch[(SCM_MAX_FACTORS + 1) * JAC_TREE_ROWS]; /* a value per depth */
} jac_tree;

static void jac_subtree(jac_tree *t, size_t i, size_t base, double prefix, double *val)
{
    const scm__zone_walk *z = &t->z;
    double *child = t->scratch + (i + 1) * t->n;
    size_t a, r;
    if (i == z->k) { /* a corner */
        const double *x = t->m->configs + base * t->m->n_params;
        for (r = 0; r < t->n; r++)
            val[r] = x[t->params ? t->params[r] : r];
        return;
    }
    for (r = 0; r < t->n; r++)
        val[r] = 0.0;
    for (a = 0; a < z->size[i]; a++) {
        double w = z->weights[i][a], *col = t->out + t->col_start[i] + a;
        jac_subtree(t, i + 1, base + z->symbols[i][a] * z->stride[i], prefix * w, child);
        for (r = 0; r < t->n; r++) {
            if (prefix != 0.0)
                col[r * t->cols] += prefix * child[r];
            val[r] += w * child[r];
        }
    }
}

/* The same, corner by corner: each corner's coefficients from its prefix
 * and suffix products (no division by a weight that may be 0). */
static void jacobian_by_corners(const scm_model *m, scm__zone_walk *z, const size_t *params,
                                size_t n, size_t cols, const size_t *col_start, double *out)
{
    double prefix[SCM_MAX_FACTORS + 1], suffix[SCM_MAX_FACTORS + 1];
    size_t i, r;
    do {
        const double *x = m->configs + scm__walk_vertex(z) * m->n_params;
        prefix[0] = 1.0;
        for (i = 0; i < z->k; i++)
            prefix[i + 1] = prefix[i] * z->weights[i][z->corner[i]];
        suffix[z->k] = 1.0;
        for (i = z->k; i-- > 0;)
            suffix[i] = suffix[i + 1] * z->weights[i][z->corner[i]];
        for (i = 0; i < z->k; i++) {
            double coeff = prefix[i] * suffix[i + 1];
            double *col = out + col_start[i] + z->corner[i];
            if (coeff == 0.0)
                continue;
            for (r = 0; r < n; r++)
                col[r * cols] += coeff * x[params ? params[r] : r];
        }
    } while (scm__walk_next(z));
}

void scm__model_jacobian_zone(const scm_model *m, const scm_state *s,
                              const size_t *params, size_t n, double *out)
{
    jac_tree t;
    size_t i, r, cols = 0, zone = SCM__NONE;
    scm__walk_start(&t.z, s);
    for (i = 0; i < t.z.k; i++) {
        t.col_start[i] = cols;
        cols += t.z.size[i];
    }
    memset(out, 0, n * cols * sizeof(double));
    if (n <= JAC_TREE_ROWS) {
        t.m = m;
        t.params = params;
        t.n = n;
        t.cols = cols;
        t.out = out;
        jac_subtree(&t, 0, 0, 1.0, t.scratch);
    } else {
        jacobian_by_corners(m, &t.z, params, n, cols, t.col_start, out);
    }
    for (r = 0; r < n; r++) { /* relative values of the zone's own */
        const double *data = scm__model_relative_data(m, s, params, r, &zone);
        if (data != NULL)
            corner_data_gradient(s, data, out + r * cols);
    }
}

/* ---- evaluation -------------------------------------------------------- */

static scm_status check_eval(const scm_model *m, const scm_state *s, const char *fn,
                             scm_error *err)
{
    SCM__CHECK_PARAM(err, fn, m, "model");
    SCM__CHECK_PARAM(err, fn, s, "state");
    if (s->space != m->space)
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: the state belongs to another space "
                         "than the model", fn);
    return SCM_OK;
}

static scm_status check_params(const scm_model *m, const size_t *params, size_t n,
                               const char *fn, scm_error *err)
{
    size_t i;
    SCM__CHECK_ARG(err, fn, params);
    for (i = 0; i < n; i++)
        if (params[i] >= m->n_params)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: params[%zu] = %zu, but the "
                             "model has %zu parameters", fn, i, params[i], m->n_params);
    return SCM_OK;
}

scm_status scm_model_eval(const scm_model *m, const scm_state *s, double *out, size_t n,
                          scm_error *err)
{
    static const char fn[] = "scm_model_eval";
    scm_status st = check_eval(m, s, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, out);
    st = check_config_len(m, n, fn, err);
    if (st != SCM_OK)
        return st;
    scm__model_eval_zone(m, s, NULL, n, out);
    return scm__ok(err);
}

scm_status scm_model_eval_subset(const scm_model *m, const scm_state *s,
                                 const size_t *params, size_t n, double *out,
                                 scm_error *err)
{
    static const char fn[] = "scm_model_eval_subset";
    scm_status st = check_eval(m, s, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, out);
    st = check_params(m, params, n, fn, err);
    if (st != SCM_OK)
        return st;
    scm__model_eval_zone(m, s, params, n, out);
    return scm__ok(err);
}

scm_status scm_model_jacobian(const scm_model *m, const scm_state *s,
                              const size_t *params, size_t n, double *out,
                              size_t out_len, scm_error *err)
{
    static const char fn[] = "scm_model_jacobian";
    size_t cols, rows;
    scm_status st = check_eval(m, s, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, out);
    if (params != NULL) {
        st = check_params(m, params, n, fn, err);
        if (st != SCM_OK)
            return st;
    } else if (n != m->n_params) {
        return scm__fail(err, SCM_ERR_SIZE, "%s: params is NULL (all parameters), so n "
                         "must be %zu, not %zu", fn, m->n_params, n);
    }
    rows = n;
    cols = scm_state_zone_weight_count(s);
    if (out_len != rows * cols)
        return scm__fail(err, SCM_ERR_SIZE, "%s: %zu rows x %zu columns = %zu values, "
                         "buffer holds %zu", fn, rows, cols, rows * cols, out_len);
    scm__model_jacobian_zone(m, s, params, n, out);
    return scm__ok(err);
}

/* ---- discrete per-zone values ------------------------------------------ */

size_t scm_model_discrete_count(const scm_model *m) { return m ? m->discrete_count : 0; }

static scm_status check_discrete(const scm_model *m, const void *values, size_t n,
                                 const char *fn, scm_error *err)
{
    SCM__CHECK_PARAM(err, fn, m, "model");
    SCM__CHECK_ARG(err, fn, values);
    if (n != m->discrete_count)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the model has %zu discrete values per "
                         "zone, %zu given", fn, m->discrete_count, n);
    return SCM_OK;
}

static scm_status check_zone(const scm_model *m, size_t zone, const char *fn,
                             scm_error *err)
{
    if (zone >= m->space->zone_count)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: zone %zu is out of range (%zu "
                         "zones)", fn, zone, m->space->zone_count);
    return SCM_OK;
}

/* Index of zone's entry, or of where it would be inserted; *found says which. */
static size_t find_zone_entry(const scm_model *m, size_t zone, int *found)
{
    size_t lo = 0, hi = m->n_zone_discrete;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (m->zone_discrete_zone[mid] < zone)
            lo = mid + 1;
        else
            hi = mid;
    }
    *found = lo < m->n_zone_discrete && m->zone_discrete_zone[lo] == zone;
    return lo;
}

/* Doubles the entry arrays; leaves the model as it was on failure. */
static int grow_zone_entries(scm_model *m)
{
    size_t cap = m->zone_discrete_capacity ? 2 * m->zone_discrete_capacity : 8;
    size_t d = m->discrete_count;
    size_t *zones = scm__calloc(&m->alloc, cap, sizeof(size_t));
    int32_t *values = scm__calloc(&m->alloc, cap * d, sizeof(int32_t));
    if (zones == NULL || values == NULL || cap * d / (d ? d : 1) != cap) {
        scm__free(&m->alloc, zones);
        scm__free(&m->alloc, values);
        return 0;
    }
    if (m->n_zone_discrete > 0) {
        memcpy(zones, m->zone_discrete_zone, m->n_zone_discrete * sizeof(size_t));
        memcpy(values, m->zone_discrete_values, m->n_zone_discrete * d * sizeof(int32_t));
    }
    scm__free(&m->alloc, m->zone_discrete_zone);
    scm__free(&m->alloc, m->zone_discrete_values);
    m->zone_discrete_zone = zones;
    m->zone_discrete_values = values;
    m->zone_discrete_capacity = cap;
    return 1;
}

scm_status scm_model_set_discrete_default(scm_model *m, const int32_t *values, size_t n,
                                          scm_error *err)
{
    scm_status st = check_discrete(m, values, n, "scm_model_set_discrete_default", err);
    if (st != SCM_OK)
        return st;
    memcpy(m->discrete_default, values, n * sizeof(int32_t));
    return scm__ok(err);
}

scm_status scm_model_set_zone_discrete(scm_model *m, size_t zone, const int32_t *values,
                                       size_t n, scm_error *err)
{
    static const char fn[] = "scm_model_set_zone_discrete";
    size_t at, d;
    int found;
    scm_status st = check_discrete(m, values, n, fn, err);
    if (st == SCM_OK)
        st = check_zone(m, zone, fn, err);
    if (st != SCM_OK)
        return st;
    d = m->discrete_count;
    at = find_zone_entry(m, zone, &found);
    if (!found) {
        if (m->n_zone_discrete == m->zone_discrete_capacity && !grow_zone_entries(m))
            return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
        memmove(m->zone_discrete_zone + at + 1, m->zone_discrete_zone + at,
                (m->n_zone_discrete - at) * sizeof(size_t));
        memmove(m->zone_discrete_values + (at + 1) * d, m->zone_discrete_values + at * d,
                (m->n_zone_discrete - at) * d * sizeof(int32_t));
        m->zone_discrete_zone[at] = zone;
        m->n_zone_discrete++;
    }
    if (d > 0)
        memcpy(m->zone_discrete_values + at * d, values, d * sizeof(int32_t));
    return scm__ok(err);
}

scm_status scm_model_clear_zone_discrete(scm_model *m, size_t zone, scm_error *err)
{
    static const char fn[] = "scm_model_clear_zone_discrete";
    size_t at, d;
    int found;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, m, "model");
    st = check_zone(m, zone, fn, err);
    if (st != SCM_OK)
        return st;
    d = m->discrete_count;
    at = find_zone_entry(m, zone, &found);
    if (found) {
        m->n_zone_discrete--;
        memmove(m->zone_discrete_zone + at, m->zone_discrete_zone + at + 1,
                (m->n_zone_discrete - at) * sizeof(size_t));
        memmove(m->zone_discrete_values + at * d, m->zone_discrete_values + (at + 1) * d,
                (m->n_zone_discrete - at) * d * sizeof(int32_t));
    }
    return scm__ok(err);
}

scm_status scm_model_zone_discrete(const scm_model *m, size_t zone, int32_t *values,
                                   size_t n, scm_error *err)
{
    static const char fn[] = "scm_model_zone_discrete";
    size_t at;
    int found;
    scm_status st = check_discrete(m, values, n, fn, err);
    if (st == SCM_OK)
        st = check_zone(m, zone, fn, err);
    if (st != SCM_OK)
        return st;
    at = find_zone_entry(m, zone, &found);
    if (n > 0)
        memcpy(values, found ? m->zone_discrete_values + at * n : m->discrete_default,
               n * sizeof(int32_t));
    return scm__ok(err);
}

scm_status scm_model_discrete(const scm_model *m, const scm_state *s, int32_t *values,
                              size_t n, scm_error *err)
{
    static const char fn[] = "scm_model_discrete";
    scm_status st = check_eval(m, s, fn, err);
    if (st != SCM_OK)
        return st;
    return scm__within(err, scm_model_zone_discrete(m, scm_state_zone(s), values, n, err), fn);
}
