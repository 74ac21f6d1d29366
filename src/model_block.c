/* model_block.c: a zone's corner values of a few parameters, gathered once
 * and contracted factor by factor for values and Jacobian (see model.h).
 *
 * With corners in walk order (factor 0 the slowest digit) and R_i =
 * prod_{j>=i} size_j, level i holds, for each suffix s = (a_i .. a_{K-1}),
 * the sum over the prefixes of x(corner) prod_{j<i} w_j(a_j): level 0 is
 * the gathered block, and
 *
 *     L_{i+1}[s] = sum_a w_i(a) L_i[a R_{i+1} + s],     values = L_K,
 *
 * a sum of contiguous runs (the slowest digit first, so loops vectorise).
 * With the suffix weights Q_i[s] = prod_{j>i} w_j(a_j) over s = (a_{i+1}
 * .. a_{K-1}),
 *
 *     d values / d w_i(a) = sum_s Q_i[s] L_i[a R_{i+1} + s],
 *
 * a contiguous dot product. Both are about two operations a corner a row,
 * against the 2K products a corner of the straightforward sums. */
#include <string.h>

#include "model.h"
#include "space.h"

size_t scm__zone_block_doubles(const scm_space *sp, size_t n)
{
    size_t i = sp->n_factors, run = 1, runs = 1, x, need;
    while (i-- > 0) { /* runs: R_1 + ... + R_K, as levels and suffix weights */
        if (!scm__mul(run, sp->slot_offset[i + 1] - sp->slot_offset[i], &run) ||
            run > SCM__ZONE_BLOCK_MAX)
            return 0;
        if (i > 0)
            runs += run;
    }
    if (!scm__mul(run, n, &x) || x > SCM__ZONE_BLOCK_MAX)
        return 0;
    need = x + runs * n + runs + sp->slot_offset[sp->n_factors];
    return need <= SCM__ZONE_BLOCK_MAX ? need : 0;
}

void scm__zone_block_init(scm__zone_block *b, const scm_model *m, const size_t *params,
                          size_t n, double *mem, size_t *indices)
{
    size_t k = m->space->n_factors + 1;
    b->gathered = 0; /* the arrays are laid out at the first gather */
    b->contracted = 0;
    b->m = m;
    b->params = params;
    b->n = n;
    b->mem = mem;
    b->simplex = indices;
    b->size = indices + k;
    b->run = indices + 2 * k;
    b->level_start = indices + 3 * k;
    b->suffix_start = indices + 4 * k;
}

static int same_zone(const scm__zone_block *b, const scm_state *s)
{
    size_t i;
    if (!b->gathered)
        return 0;
    for (i = 0; i < b->k; i++)
        if (b->simplex[i] != s->simplex[i])
            return 0;
    return 1;
}

/* Lays out the arrays for s's zone in b->mem (it fits: the memory is for
 * the space's largest zone). */
static void lay_out(scm__zone_block *b, const scm_state *s)
{
    size_t i, levels = 0, suffixes = 0;
    b->k = s->space->n_factors;
    b->cols = 0;
    b->run[b->k] = 1;
    for (i = b->k; i-- > 0;) {
        b->simplex[i] = s->simplex[i];
        b->size[i] = SCM__STATE_SIMPLEX_SIZE(s, i);
        b->run[i] = b->run[i + 1] * b->size[i];
        b->cols += b->size[i];
    }
    for (i = 0; i < b->k; i++) {
        b->level_start[i + 1] = levels;
        b->suffix_start[i] = suffixes;
        levels += b->run[i + 1] * b->n;
        suffixes += b->run[i + 1];
    }
    b->x = b->mem;
    b->levels = b->x + b->run[0] * b->n;
    b->suffix = b->levels + levels;
    b->at = b->suffix + suffixes;
    b->gathered = 1;
    b->contracted = 0;
}

/* Corners of the trailing factors whose vertex offsets gather tabulates,
 * at most; the leading factors turn an odometer. */
#define GATHER_TAIL 64

/* x, row by row: row r's corner values in corner order. The corners'
 * configurations are at the trailing factors' offsets (a table, in doubles)
 * from the leading factors' (an odometer), so that the inner loop only
 * loads. */
static void gather(scm__zone_block *b, const scm_state *s)
{
    const scm_model *m = b->m;
    const size_t *stride = s->space->vertex_stride;
    size_t tail_off[GATHER_TAIL], digit[SCM_MAX_FACTORS] = {0};
    size_t head, n_tail = 1, i, q, a, r, c = 0, zone = SCM__NONE;
    lay_out(b, s);
    head = b->k;
    while (head > 0 && n_tail * b->size[head - 1] <= GATHER_TAIL)
        n_tail *= b->size[--head];
    tail_off[0] = 0;
    for (i = head, q = 1; i < b->k; i++) { /* factor i the faster digit */
        const size_t *sym = SCM__STATE_SIMPLEX_SYMBOLS(s, i);
        size_t e = q;
        while (e-- > 0)
            for (a = b->size[i]; a-- > 0;)
                tail_off[e * b->size[i] + a] = tail_off[e] + sym[a] * stride[i] * m->n_params;
        q *= b->size[i];
    }
    do {
        size_t base = 0;
        for (i = 0; i < head; i++)
            base += SCM__STATE_SIMPLEX_SYMBOLS(s, i)[digit[i]] * stride[i];
        for (r = 0; r < b->n; r++) {
            const double *column = m->configs + base * m->n_params +
                                   (b->params ? b->params[r] : r);
            double *dst = b->x + r * b->run[0] + c;
            for (q = 0; q < n_tail; q++)
                dst[q] = column[tail_off[q]];
        }
        c += n_tail;
        for (i = head; i-- > 0;) { /* the odometer, factor 0 slowest */
            if (++digit[i] < b->size[i])
                break;
            digit[i] = 0;
        }
    } while (c < b->run[0]);
    for (r = 0; r < b->n && m->n_hyst > 0; r++) { /* relative values of the zone's own */
        const double *data = scm__model_relative_data(m, s, b->params, r, &zone);
        if (data != NULL)
            memcpy(b->x + r * b->run[0], data, b->run[0] * sizeof(double));
    }
}

/* Row r of level i (R_i entries). */
static double *level(const scm__zone_block *b, size_t i, size_t r)
{
    if (i == 0)
        return b->x + r * b->run[0];
    return b->levels + b->level_start[i] + r * b->run[i];
}

static int same_weights(const scm__zone_block *b, const scm_state *s)
{
    size_t i, col = 0;
    if (!b->contracted)
        return 0;
    for (i = 0; i < b->k; i++) {
        if (memcmp(b->at + col, SCM__STATE_WEIGHTS(s, i), b->size[i] * sizeof(double)) != 0)
            return 0;
        col += b->size[i];
    }
    return 1;
}

/* dst[s] = sum_a w[a] src[a run + s] for s < run. */
SCM__VECTOR_CLONES
static void contract_level(const double *restrict src, const double *restrict w,
                           size_t size, size_t run, double *restrict dst)
{
    size_t s, a;
    for (s = 0; s < run; s++)
        dst[s] = w[0] * src[s];
    for (a = 1; a < size; a++) {
        const double wa = w[a], *restrict from = src + a * run;
        for (s = 0; s < run; s++)
            dst[s] += wa * from[s];
    }
}

/* Levels 1 .. K at s's weights. */
static void contract(scm__zone_block *b, const scm_state *s)
{
    size_t i, r, col = 0;
    for (i = 0; i < b->k; i++)
        for (r = 0; r < b->n; r++)
            contract_level(level(b, i, r), SCM__STATE_WEIGHTS(s, i), b->size[i],
                           b->run[i + 1], level(b, i + 1, r));
    for (i = 0; i < b->k; col += b->size[i++])
        memcpy(b->at + col, SCM__STATE_WEIGHTS(s, i), b->size[i] * sizeof(double));
    b->contracted = 1;
}

/* sum_s q[s] v[s] for s < run, in four partial sums so that the additions
 * do not wait on each other. */
static double dot(const double *restrict q, const double *restrict v, size_t run)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    size_t s;
    for (s = 0; s + 4 <= run; s += 4) {
        s0 += q[s] * v[s];
        s1 += q[s + 1] * v[s + 1];
        s2 += q[s + 2] * v[s + 2];
        s3 += q[s + 3] * v[s + 3];
    }
    for (; s < run; s++)
        s0 += q[s] * v[s];
    return (s0 + s1) + (s2 + s3);
}

/* jac (n x cols, overwritten) from the contracted levels; the suffix
 * weights Q_i from Q_{i+1}, the last factor's first. */
static void jacobian(scm__zone_block *b, const scm_state *s, double *jac)
{
    size_t i, r, a, t, col = b->cols;
    i = b->k;
    while (i-- > 0) {
        double *q = b->suffix + b->suffix_start[i];
        size_t run = b->run[i + 1];
        col -= b->size[i];
        if (i + 1 == b->k) {
            q[0] = 1.0;
        } else { /* Q_i[a R_{i+2} + t] = w_{i+1}(a) Q_{i+1}[t] */
            const double *next = b->suffix + b->suffix_start[i + 1];
            const double *w = SCM__STATE_WEIGHTS(s, i + 1);
            size_t next_run = b->run[i + 2];
            for (a = 0; a < b->size[i + 1]; a++)
                for (t = 0; t < next_run; t++)
                    q[a * next_run + t] = w[a] * next[t];
        }
        for (r = 0; r < b->n; r++) {
            const double *l = level(b, i, r);
            for (a = 0; a < b->size[i]; a++)
                jac[r * b->cols + col + a] = dot(q, l + a * run, run);
        }
    }
}

void scm__zone_block_eval(scm__zone_block *b, const scm_state *s, double *values,
                          double *jac)
{
    size_t r;
    if (!same_zone(b, s))
        gather(b, s);
    if (!same_weights(b, s))
        contract(b, s);
    for (r = 0; r < b->n; r++)
        values[r] = level(b, b->k, r)[0];
    if (jac != NULL)
        jacobian(b, s, jac);
}
