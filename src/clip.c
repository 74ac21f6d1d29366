/* clip.c: clip motions: keyed factor states, travel along the complex
 * between keys, symbol maps to compatible complexes, playback in scenes,
 * and recording. */
#include <math.h>
#include <string.h>

#include "complex.h"
#include "scene.h"

/* A leg of the travel from the previous key: straight within `simplex`
 * from the previous leg's end to `end` (dense weights), of length `length`. */
typedef struct cleg {
    size_t simplex;
    double *end;
    double length;
} cleg;

typedef struct ckey {
    double time;
    size_t simplex;
    double *dense;  /* one weight per symbol */
    cleg *legs;     /* from the previous key; NULL for the first */
    size_t n_legs;
} ckey;

typedef struct ctrack {
    char *name;
    scm_complex *complex;
    ckey *keys;
    size_t n_keys, keys_cap;
} ctrack;

struct scm_clip {
    scm_allocator alloc;
    scm__refcount refs;
    ctrack *tracks;
    size_t n_tracks, tracks_cap;
};

scm_status scm_clip_create(const scm_allocator *allocator, scm_clip **out, scm_error *err)
{
    static const char fn[] = "scm_clip_create";
    scm_allocator alloc;
    scm_clip *c;
    scm_status st;
    SCM__CHECK_ARG(err, fn, out);
    st = scm__allocator_init(&alloc, allocator, fn, err);
    if (st != SCM_OK)
        return st;
    c = scm__calloc(&alloc, 1, sizeof *c);
    if (c == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    c->alloc = alloc;
    scm__ref_init(&c->refs);
    *out = c;
    return scm__ok(err);
}

static void free_key(const scm_allocator *a, ckey *k)
{
    size_t i;
    scm__free(a, k->dense);
    for (i = 0; i < k->n_legs; i++)
        scm__free(a, k->legs[i].end);
    scm__free(a, k->legs);
}

void scm_clip_destroy(scm_clip *c)
{
    scm_allocator a;
    size_t i, j;
    if (c == NULL || !scm__ref_dec(&c->refs))
        return;
    a = c->alloc;
    for (i = 0; i < c->n_tracks; i++) {
        for (j = 0; j < c->tracks[i].n_keys; j++)
            free_key(&a, &c->tracks[i].keys[j]);
        scm__free(&a, c->tracks[i].keys);
        scm__free(&a, c->tracks[i].name);
        scm_complex_destroy(c->tracks[i].complex);
    }
    scm__free(&a, c->tracks);
    scm__free(&a, c);
}

scm_status scm_clip_add_track(scm_clip *c, const char *name, scm_complex *complex,
                              size_t *track, scm_error *err)
{
    static const char fn[] = "scm_clip_add_track";
    ctrack t;
    size_t i;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, c, "clip");
    SCM__CHECK_ARG(err, fn, complex);
    st = scm__check_name(name, "track", c->n_tracks, fn, err);
    if (st != SCM_OK)
        return st;
    for (i = 0; i < c->n_tracks; i++)
        if (strcmp(c->tracks[i].name, name) == 0)
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: the clip already has a "
                             "track named '%s'", fn, name);
    memset(&t, 0, sizeof t);
    t.name = scm__strdup(&c->alloc, name);
    if (t.name == NULL ||
        !scm__grow(&c->alloc, (void **)&c->tracks, &c->tracks_cap, c->n_tracks, sizeof t)) {
        scm__free(&c->alloc, t.name);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    t.complex = scm_complex_reference(complex);
    c->tracks[c->n_tracks] = t;
    if (track != NULL)
        *track = c->n_tracks;
    c->n_tracks++;
    return scm__ok(err);
}

size_t scm_clip_track_count(const scm_clip *c) { return c ? c->n_tracks : 0; }

const char *scm_clip_track_name(const scm_clip *c, size_t t)
{
    return (c && t < c->n_tracks) ? c->tracks[t].name : NULL;
}

scm_complex *scm_clip_track_complex(const scm_clip *c, size_t t)
{
    return (c && t < c->n_tracks) ? c->tracks[t].complex : NULL;
}

size_t scm_clip_key_count(const scm_clip *c, size_t t)
{
    return (c && t < c->n_tracks) ? c->tracks[t].n_keys : 0;
}

double scm_clip_duration(const scm_clip *c)
{
    size_t i;
    double d = 0.0;
    if (c == NULL)
        return 0.0;
    for (i = 0; i < c->n_tracks; i++)
        if (c->tracks[i].n_keys > 0 && c->tracks[i].keys[c->tracks[i].n_keys - 1].time > d)
            d = c->tracks[i].keys[c->tracks[i].n_keys - 1].time;
    return d;
}

/* ---- travel between keys ----------------------------------------------- */

static int shares_symbol(const scm_complex *cx, size_t a, size_t b)
{
    size_t i;
    for (i = cx->simplex_start[a]; i < cx->simplex_start[a + 1]; i++)
        if (scm__simplex_position(cx, b, cx->simplex_symbols[i]) != SCM__NONE)
            return 1;
    return 0;
}

/* The shortest chain of simplices from a to b whose neighbours share a
 * face (breadth first, lower indices first): chain[0] = a ... b. Returns
 * its length, 0 when none connects them. prev is scratch (n_simplices). */
static size_t simplex_chain(const scm_complex *cx, size_t a, size_t b, size_t *prev,
                            size_t *queue, size_t *chain)
{
    size_t head = 0, tail = 0, i, n = 0, s;
    for (i = 0; i < cx->n_simplices; i++)
        prev[i] = SCM__NONE;
    prev[a] = a;
    queue[tail++] = a;
    while (head < tail && prev[b] == SCM__NONE) {
        s = queue[head++];
        for (i = 0; i < cx->n_simplices; i++)
            if (prev[i] == SCM__NONE && shares_symbol(cx, s, i)) {
                prev[i] = s;
                queue[tail++] = i;
            }
    }
    if (prev[b] == SCM__NONE)
        return 0;
    for (s = b;; s = prev[s]) { /* backwards, then reversed */
        chain[n++] = s;
        if (s == a)
            break;
    }
    for (i = 0; i < n / 2; i++) {
        size_t tmp = chain[i];
        chain[i] = chain[n - 1 - i];
        chain[n - 1 - i] = tmp;
    }
    return n;
}

/* Where the travel crosses from simplex a to b: `from`'s weights on their
 * shared face renormalised, else `to`'s, else the face's centre. */
static void face_point(const scm_complex *cx, size_t a, size_t b, const double *from,
                       const double *to, double *out)
{
    size_t i, k = 0;
    double on_from = 0, on_to = 0;
    for (i = 0; i < cx->n_symbols; i++) {
        int shared = scm__simplex_position(cx, a, i) != SCM__NONE &&
                     scm__simplex_position(cx, b, i) != SCM__NONE;
        out[i] = shared ? 1.0 : 0.0;
        k += shared;
        if (shared) {
            on_from += from[i];
            on_to += to[i];
        }
    }
    for (i = 0; i < cx->n_symbols; i++)
        if (out[i] != 0.0)
            out[i] = on_from > 0 ? from[i] / on_from
                     : on_to > 0 ? to[i] / on_to
                                 : 1.0 / (double)k;
}

static double l1(const double *a, const double *b, size_t n)
{
    size_t i;
    double d = 0;
    for (i = 0; i < n; i++)
        d += fabs(a[i] - b[i]);
    return d;
}

/* The legs from key prev to key k. */
static scm_status plan_legs(const scm_allocator *al, const scm_complex *cx,
                            const ckey *prev, ckey *k, const char *fn, scm_error *err)
{
    size_t n = cx->n_symbols, *scratch, *chain, len, i;
    const double *from = prev->dense;
    scratch = scm__calloc(al, 3 * cx->n_simplices, sizeof(size_t));
    if (scratch == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    chain = scratch + 2 * cx->n_simplices;
    chain[0] = k->simplex; /* the same simplex: one leg in it */
    len = prev->simplex == k->simplex ? 1
          : simplex_chain(cx, prev->simplex, k->simplex, scratch, scratch + cx->n_simplices,
                          chain);
    if (len == 0) { /* unconnected: a jump, one leg of length 0 */
        len = 1;
        chain[0] = k->simplex;
    }
    k->legs = scm__calloc(al, len, sizeof *k->legs);
    if (k->legs == NULL) {
        scm__free(al, scratch);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    k->n_legs = len;
    for (i = 0; i < len; i++) {
        cleg *leg = &k->legs[i];
        leg->simplex = chain[i];
        leg->end = scm__calloc(al, n, sizeof(double));
        if (leg->end == NULL) {
            scm__free(al, scratch);
            return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
        }
        if (i + 1 < len)
            face_point(cx, chain[i], chain[i + 1], from, k->dense, leg->end);
        else
            memcpy(leg->end, k->dense, n * sizeof(double));
        /* A connected chain starts at the previous key's simplex; a jump
         * does not, and takes no time of its own. */
        leg->length = chain[0] == prev->simplex
                          ? l1(i == 0 ? prev->dense : k->legs[i - 1].end, leg->end, n)
                          : 0.0;
    }
    scm__free(al, scratch);
    return SCM_OK;
}

scm_status scm_clip_add_key(scm_clip *c, size_t track, double time, size_t simplex,
                            const double *weights, size_t n, scm_error *err)
{
    static const char fn[] = "scm_clip_add_key";
    ctrack *t;
    ckey k;
    const scm_complex *cx;
    size_t i, size, *sym;
    double sum = 0;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, c, "clip");
    SCM__CHECK_ARG(err, fn, weights);
    if (track >= c->n_tracks)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: track %zu is out of range (%zu "
                         "tracks)", fn, track, c->n_tracks);
    t = &c->tracks[track];
    cx = t->complex;
    if (!isfinite(time))
        return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: time %g", fn, time);
    if (t->n_keys > 0 && !(time > t->keys[t->n_keys - 1].time))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: track '%s': key time %g is not "
                         "after the last key's %g", fn, t->name, time,
                         t->keys[t->n_keys - 1].time);
    if (simplex >= cx->n_simplices)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: track '%s' has no simplex %zu", fn,
                         t->name, simplex);
    size = cx->simplex_start[simplex + 1] - cx->simplex_start[simplex];
    if (n != size)
        return scm__fail(err, SCM_ERR_SIZE, "%s: simplex %zu has %zu symbols, %zu weights",
                         fn, simplex, size, n);
    for (i = 0; i < n; i++) {
        if (!isfinite(weights[i]) || weights[i] < -SCM_WEIGHT_TOLERANCE ||
            weights[i] > 1 + SCM_WEIGHT_TOLERANCE)
            return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX, "%s: track '%s': weight %zu is "
                             "%g", fn, t->name, i, weights[i]);
        sum += weights[i];
    }
    if (fabs(sum - 1) > SCM_WEIGHT_TOLERANCE)
        return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX, "%s: track '%s': weights sum to %.17g",
                         fn, t->name, sum);
    memset(&k, 0, sizeof k);
    k.time = time;
    k.simplex = simplex;
    k.dense = scm__calloc(&c->alloc, cx->n_symbols, sizeof(double));
    if (k.dense == NULL ||
        !scm__grow(&c->alloc, (void **)&t->keys, &t->keys_cap, t->n_keys, sizeof k)) {
        scm__free(&c->alloc, k.dense);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    sym = cx->simplex_symbols + cx->simplex_start[simplex];
    for (i = 0; i < n; i++)
        k.dense[sym[i]] = weights[i] < 0 ? 0 : (weights[i] > 1 ? 1 : weights[i]);
    if (t->n_keys > 0) {
        st = plan_legs(&c->alloc, cx, &t->keys[t->n_keys - 1], &k, fn, err);
        if (st != SCM_OK) {
            free_key(&c->alloc, &k);
            return st;
        }
    }
    t->keys[t->n_keys++] = k;
    return scm__ok(err);
}

scm_status scm_clip_get_key(const scm_clip *c, size_t track, size_t key, double *time,
                            size_t *simplex, double *weights, size_t n, scm_error *err)
{
    static const char fn[] = "scm_clip_get_key";
    const ctrack *t;
    SCM__CHECK_PARAM(err, fn, c, "clip");
    if (track >= c->n_tracks || key >= c->tracks[track].n_keys)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: track %zu, key %zu is out of range",
                         fn, track, key);
    t = &c->tracks[track];
    if (weights != NULL && n != t->complex->n_symbols)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the track's complex has %zu symbols, "
                         "buffer holds %zu", fn, t->complex->n_symbols, n);
    if (time != NULL)
        *time = t->keys[key].time;
    if (simplex != NULL)
        *simplex = t->keys[key].simplex;
    if (weights != NULL)
        memcpy(weights, t->keys[key].dense, n * sizeof(double));
    return scm__ok(err);
}

scm_status scm_clip_sample(const scm_clip *c, size_t track, double time, size_t *simplex,
                           double *weights, size_t n, scm_error *err)
{
    static const char fn[] = "scm_clip_sample";
    const ctrack *t;
    const ckey *a, *b;
    size_t lo, hi, i, j;
    double total = 0, at, walked = 0;
    SCM__CHECK_PARAM(err, fn, c, "clip");
    SCM__CHECK_ARG(err, fn, simplex);
    SCM__CHECK_ARG(err, fn, weights);
    if (track >= c->n_tracks)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: track %zu is out of range", fn,
                         track);
    t = &c->tracks[track];
    if (n != t->complex->n_symbols)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the track's complex has %zu symbols, "
                         "buffer holds %zu", fn, t->complex->n_symbols, n);
    if (t->n_keys == 0)
        return scm__fail(err, SCM_ERR_SIZE, "%s: track '%s' has no keys", fn, t->name);
    if (!isfinite(time))
        return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: time %g", fn, time);
    if (time <= t->keys[0].time || t->n_keys == 1 || time >= t->keys[t->n_keys - 1].time) {
        const ckey *k = time <= t->keys[0].time ? &t->keys[0] : &t->keys[t->n_keys - 1];
        *simplex = k->simplex;
        memcpy(weights, k->dense, n * sizeof(double));
        return scm__ok(err);
    }
    lo = 0;
    hi = t->n_keys - 1; /* keys[lo].time <= time < keys[hi].time */
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (t->keys[mid].time <= time)
            lo = mid;
        else
            hi = mid;
    }
    a = &t->keys[lo];
    b = &t->keys[hi];
    for (i = 0; i < b->n_legs; i++)
        total += b->legs[i].length;
    if (total == 0) { /* no motion, or a jump: a's state until b's time */
        *simplex = a->simplex;
        memcpy(weights, a->dense, n * sizeof(double));
        return scm__ok(err);
    }
    at = (time - a->time) / (b->time - a->time) * total;
    for (i = 0; i < b->n_legs; i++) {
        const double *from = i == 0 ? a->dense : b->legs[i - 1].end;
        double len = b->legs[i].length;
        if (at <= walked + len || i + 1 == b->n_legs) {
            double f = len > 0 ? (at - walked) / len : 1.0;
            f = f < 0 ? 0 : (f > 1 ? 1 : f);
            for (j = 0; j < n; j++)
                weights[j] = (1 - f) * from[j] + f * b->legs[i].end[j];
            *simplex = b->legs[i].simplex;
            return scm__ok(err);
        }
        walked += len;
    }
    *simplex = b->simplex; /* not reached: the last leg always answers */
    memcpy(weights, b->dense, n * sizeof(double));
    return scm__ok(err);
}

/* ---- symbol maps ------------------------------------------------------- */

typedef struct matcher {
    const scm_complex *from, *to;
    size_t *map;
    unsigned char *used;
    int iso;
    long budget;
} matcher;

/* Do the simplices of `from` that contain symbol i, as far as they are
 * mapped (symbols 0..i), still land inside one simplex of `to` (for an
 * isomorphism: exactly onto one, when complete)? */
static int consistent(const matcher *mt, size_t i)
{
    const scm_complex *f = mt->from;
    size_t k;
    for (k = f->incidence_start[i]; k < f->incidence_start[i + 1]; k++) {
        size_t s = f->incidence[k], j, img[SCM_MAX_SIMPLEX_SIZE], n = 0, all = 1, found;
        size_t size = f->simplex_start[s + 1] - f->simplex_start[s];
        for (j = f->simplex_start[s]; j < f->simplex_start[s + 1]; j++) {
            size_t sym = f->simplex_symbols[j];
            if (sym <= i)
                img[n++] = mt->map[sym];
            else
                all = 0;
        }
        found = scm__complex_find_simplex(mt->to, img, n, SCM__NONE);
        if (found == SCM__NONE)
            return 0;
        if (mt->iso && all) {
            /* Exactly a simplex of the same size: some simplex of `to`
             * holding the image must have no other symbol. */
            size_t t, ok = 0;
            for (t = 0; t < mt->to->n_simplices && !ok; t++) {
                size_t tsize = mt->to->simplex_start[t + 1] - mt->to->simplex_start[t], q;
                if (tsize != size)
                    continue;
                for (q = 0; q < n && scm__simplex_position(mt->to, t, img[q]) != SCM__NONE; q++)
                    ;
                ok = q == n;
            }
            if (!ok)
                return 0;
        }
    }
    return 1;
}

static int assign(matcher *mt, size_t i)
{
    size_t t;
    if (i == mt->from->n_symbols)
        return 1;
    for (t = 0; t < mt->to->n_symbols; t++) {
        if (mt->used[t] || --mt->budget < 0)
            continue;
        mt->map[i] = t;
        mt->used[t] = 1;
        if (consistent(mt, i) && assign(mt, i + 1))
            return 1;
        mt->used[t] = 0;
        if (mt->budget < 0)
            return 0;
    }
    return 0;
}

static int by_names(const scm_complex *from, const scm_complex *to, size_t *map)
{
    size_t i;
    matcher mt;
    for (i = 0; i < from->n_symbols; i++)
        if (scm_complex_symbol_index(to, from->symbol_names[i], &map[i], NULL) != SCM_OK)
            return 0;
    mt.from = from;
    mt.to = to;
    mt.map = map;
    mt.iso = 0;
    for (i = 0; i < from->n_symbols; i++)
        if (!consistent(&mt, i))
            return 0;
    return 1;
}

static int is_isomorphism(const scm_complex *from, const scm_complex *to, size_t *map)
{
    matcher mt;
    size_t i;
    if (from->n_symbols != to->n_symbols || from->n_simplices != to->n_simplices)
        return 0;
    mt.from = from;
    mt.to = to;
    mt.map = map;
    mt.iso = 1;
    for (i = 0; i < from->n_symbols; i++)
        if (!consistent(&mt, i))
            return 0;
    return 1;
}

scm_status scm_complex_match(const scm_complex *from, const scm_complex *to, size_t *map,
                             size_t n, int *isomorphic, scm_error *err)
{
    static const char fn[] = "scm_complex_match";
    matcher mt;
    int pass, found = 0;
    SCM__CHECK_ARG(err, fn, from);
    SCM__CHECK_ARG(err, fn, to);
    SCM__CHECK_ARG(err, fn, map);
    if (n != from->n_symbols)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the complex has %zu symbols, map holds %zu",
                         fn, from->n_symbols, n);
    if (by_names(from, to, map)) {
        if (isomorphic != NULL)
            *isomorphic = is_isomorphism(from, to, map);
        return scm__ok(err);
    }
    if (from->n_symbols > to->n_symbols)
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: %zu symbols do not fit into %zu", fn,
                         from->n_symbols, to->n_symbols);
    mt.from = from;
    mt.to = to;
    mt.map = map;
    mt.used = scm__calloc(&from->alloc, to->n_symbols, 1);
    if (mt.used == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    for (pass = 0; pass < 2 && !found; pass++) { /* an isomorphism first */
        mt.iso = pass == 0;
        if (mt.iso && (from->n_symbols != to->n_symbols ||
                       from->n_simplices != to->n_simplices))
            continue;
        mt.budget = 1000000;
        memset(mt.used, 0, to->n_symbols);
        found = assign(&mt, 0);
        if (isomorphic != NULL)
            *isomorphic = found && mt.iso;
    }
    scm__free(&from->alloc, mt.used);
    if (!found)
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: no map of the %zu-symbol complex into "
                         "the %zu-symbol one puts every simplex inside a simplex", fn,
                         from->n_symbols, to->n_symbols);
    return scm__ok(err);
}

/* ---- playback and recording -------------------------------------------- */

/* A clip being played: a driver of the scene (scene.h). */
typedef struct splayer {
    scm_clip *clip;
    size_t *factor; /* per track */
    size_t **map;   /* per track: clip symbol -> scene symbol */
    double *dense;  /* scratch: one weight per symbol of the largest track */
    double *scene_dense; /* scratch: one weight per symbol of the widest factor */
    double start;
    int loop, active, paused;
} splayer;

static void free_player(void *self, const scm_allocator *a)
{
    splayer *p = self;
    size_t j;
    if (p->map != NULL)
        for (j = 0; j < p->clip->n_tracks; j++)
            scm__free(a, p->map[j]);
    scm__free(a, p->map);
    scm__free(a, p->factor);
    scm__free(a, p->dense);
    scm__free(a, p->scene_dense);
    scm_clip_destroy(p->clip);
    scm__free(a, p);
}

/* Sets the factors of player p's tracks to the clip at scene time now
 * (nothing before the player's start). */
static scm_status play_one(void *self, scm_scene *sc, double now, double dt, scm_error *err)
{
    splayer *p = self;
    size_t t, j;
    double local, duration = scm_clip_duration(p->clip);
    if (p->paused) { /* its clock stands still */
        p->start += dt;
        return SCM_OK;
    }
    local = now - p->start;
    if (!p->active || local < 0)
        return SCM_OK;
    if (p->loop && duration > 0)
        local = fmod(local, duration);
    for (t = 0; t < p->clip->n_tracks; t++) {
        const ctrack *tr = &p->clip->tracks[t];
        size_t simplex, f = p->factor[t];
        scm_status st;
        if (tr->n_keys == 0)
            continue;
        scm_clip_sample(p->clip, t, local, &simplex, p->dense, tr->complex->n_symbols, NULL);
        memset(p->scene_dense, 0,
               scm_complex_symbol_count(scm_scene_factor_complex(sc, f)) * sizeof(double));
        for (j = 0; j < tr->complex->n_symbols; j++)
            p->scene_dense[p->map[t][j]] = p->dense[j];
        st = scm__scene_drive_factor(sc, f, p->scene_dense, err);
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}

/* The player where it is in its clip (the clip shared), for a clone of
 * its scene: the same factors, so the same maps. */
static scm_status clone_player(const void *self, scm_scene *to, void **out, scm_error *err)
{
    const splayer *p = self;
    const scm_allocator *a = scm__scene_allocator(to);
    size_t n = p->clip->n_tracks, t, widest = 1, widest_factor = 1, f;
    splayer *copy = scm__memdup(a, p, 1, sizeof *p);
    int ok = copy != NULL;
    *out = NULL;
    if (!ok)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
    for (t = 0; t < n; t++)
        if (p->clip->tracks[t].complex->n_symbols > widest)
            widest = p->clip->tracks[t].complex->n_symbols;
    for (f = 0; f < scm_scene_factor_count(to); f++)
        if (scm_complex_symbol_count(scm_scene_factor_complex(to, f)) > widest_factor)
            widest_factor = scm_complex_symbol_count(scm_scene_factor_complex(to, f));
    scm__ref_inc(&p->clip->refs);
    copy->factor = scm__memdup(a, p->factor, n + 1, sizeof(size_t));
    copy->map = scm__calloc(a, n + 1, sizeof(size_t *));
    copy->dense = scm__calloc(a, widest, sizeof(double));
    copy->scene_dense = scm__calloc(a, widest_factor, sizeof(double));
    ok = copy->factor && copy->map && copy->dense && copy->scene_dense;
    for (t = 0; t < n && ok; t++) {
        copy->map[t] = scm__memdup(a, p->map[t], p->clip->tracks[t].complex->n_symbols,
                                   sizeof(size_t));
        ok = copy->map[t] != NULL;
    }
    if (!ok) {
        free_player(copy, a);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
    }
    *out = copy;
    return SCM_OK;
}

static const scm__driver_ops player_ops = {SCM__PHASE_CLIPS, play_one, free_player,
                                           clone_player};

static scm_status bind_track(scm_scene *sc, const scm_allocator *a, splayer *p, size_t t,
                             const char *factor, const char *const *names, const char *fn,
                             scm_error *err)
{
    const ctrack *tr = &p->clip->tracks[t];
    const scm_complex *to;
    const char *to_name;
    size_t i, s;
    scm_status st = scm_scene_factor_index(sc, factor ? factor : tr->name, &p->factor[t],
                                           err);
    if (st != SCM_OK)
        return scm__fail(err, st, "%s: track '%s': no scene factor named '%s'", fn, tr->name,
                         factor ? factor : tr->name);
    to = scm_scene_factor_complex(sc, p->factor[t]);
    to_name = scm_scene_factor_name(sc, p->factor[t]);
    p->map[t] = scm__calloc(a, tr->complex->n_symbols, sizeof(size_t));
    if (p->map[t] == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    if (names == NULL) {
        st = scm_complex_match(tr->complex, to, p->map[t], tr->complex->n_symbols, NULL,
                               err);
        if (st != SCM_OK && err != NULL) { /* say which track and factor */
            char inner[sizeof err->message];
            memcpy(inner, err->message, sizeof inner);
            scm__fail(err, st, "%s: track %zu '%s' does not fit factor '%s' (give a symbol "
                      "map): %s", fn, t, tr->name, to_name, inner);
        }
        return st;
    }
    for (i = 0; i < tr->complex->n_symbols; i++) {
        st = scm_complex_symbol_index(to, names[i], &p->map[t][i], err);
        if (st != SCM_OK)
            return scm__fail(err, st, "%s: track '%s': symbol map entry %zu: no symbol '%s'",
                             fn, tr->name, i, names[i] ? names[i] : "(NULL)");
    }
    for (s = 0; s < tr->complex->n_simplices; s++) { /* every simplex inside one */
        size_t img[SCM_MAX_SIMPLEX_SIZE], n = 0, j;
        for (j = tr->complex->simplex_start[s]; j < tr->complex->simplex_start[s + 1]; j++)
            img[n++] = p->map[t][tr->complex->simplex_symbols[j]];
        if (scm__complex_find_simplex(to, img, n, SCM__NONE) == SCM__NONE)
            return scm__fail(err, SCM_ERR_MISMATCH, "%s: track '%s': the symbol map puts "
                             "simplex %zu outside every simplex of factor '%s'", fn,
                             tr->name, s, to_name);
    }
    return SCM_OK;
}

scm_status scm_scene_play_clip(scm_scene *sc, scm_clip *clip, const char *const *factors,
                               const char *const *const *symbol_maps, double start,
                               int loop, size_t *player, scm_error *err)
{
    static const char fn[] = "scm_scene_play_clip";
    const scm_allocator *a;
    splayer *p;
    size_t t, widest = 1, widest_factor = 1, f;
    scm_status st = SCM_OK;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    SCM__CHECK_ARG(err, fn, clip);
    if (!isfinite(start))
        return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: start %g", fn, start);
    a = scm__scene_allocator(sc);
    p = scm__calloc(a, 1, sizeof *p);
    if (p == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    p->clip = clip;
    scm__ref_inc(&clip->refs);
    p->start = start;
    p->loop = loop != 0;
    p->active = 1;
    for (t = 0; t < clip->n_tracks; t++)
        if (clip->tracks[t].complex->n_symbols > widest)
            widest = clip->tracks[t].complex->n_symbols;
    for (f = 0; f < scm_scene_factor_count(sc); f++)
        if (scm_complex_symbol_count(scm_scene_factor_complex(sc, f)) > widest_factor)
            widest_factor = scm_complex_symbol_count(scm_scene_factor_complex(sc, f));
    p->factor = scm__calloc(a, clip->n_tracks + 1, sizeof(size_t));
    p->map = scm__calloc(a, clip->n_tracks + 1, sizeof(size_t *));
    p->dense = scm__calloc(a, widest, sizeof(double));
    p->scene_dense = scm__calloc(a, widest_factor, sizeof(double));
    if (!p->factor || !p->map || !p->dense || !p->scene_dense)
        st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    for (t = 0; t < clip->n_tracks && st == SCM_OK; t++)
        st = bind_track(sc, a, p, t, factors ? factors[t] : NULL,
                        symbol_maps ? symbol_maps[t] : NULL, fn, err);
    if (st != SCM_OK) {
        free_player(p, a);
        return st;
    }
    st = scm__scene_add_driver(sc, &player_ops, p, err);
    if (st != SCM_OK)
        return scm__fail(err, st, "%s: out of memory", fn);
    if (player != NULL)
        *player = scm__scene_driver_count(sc, &player_ops) - 1;
    /* A clip that has started shows at once: the first frame does not jump. */
    st = play_one(p, sc, scm_scene_time(sc), 0.0, err);
    return st == SCM_OK ? scm__ok(err) : st;
}

scm_status scm_scene_stop_clip(scm_scene *sc, size_t player, scm_error *err)
{
    splayer *p;
    SCM__CHECK_PARAM(err, "scm_scene_stop_clip", sc, "scene");
    p = scm__scene_driver(sc, &player_ops, player);
    if (p == NULL)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "scm_scene_stop_clip: player %zu is out "
                         "of range", player);
    p->active = 0;
    return scm__ok(err);
}

scm_status scm_scene_pause_clip(scm_scene *sc, size_t player, int paused, scm_error *err)
{
    splayer *p;
    SCM__CHECK_PARAM(err, "scm_scene_pause_clip", sc, "scene");
    p = scm__scene_driver(sc, &player_ops, player);
    if (p == NULL)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "scm_scene_pause_clip: player %zu is out "
                         "of range", player);
    p->paused = paused != 0;
    return scm__ok(err);
}

/* The recorder: a driver that keys every factor after each step and tug. */
typedef struct srecorder {
    scm_clip *clip; /* NULL: stopped */
    double start;
} srecorder;

static void free_recorder(void *self, const scm_allocator *a)
{
    srecorder *r = self;
    scm_clip_destroy(r->clip);
    scm__free(a, r);
}

static scm_status record_key(void *self, scm_scene *sc, double now, double dt,
                             scm_error *err)
{
    srecorder *r = self;
    scm_clip *c = r->clip;
    double t = now - r->start;
    size_t f;
    (void)dt;
    if (c == NULL)
        return SCM_OK;
    for (f = 0; f < c->n_tracks; f++) { /* the factors when recording began */
        ctrack *tr = &c->tracks[f];
        const scm_state *s = scm__scene_factor_state(sc, f);
        size_t size;
        const double *w = scm_state_simplex_weights(s, 0, &size);
        scm_status st;
        if (tr->n_keys > 0 && tr->keys[tr->n_keys - 1].time >= t) /* same time: replace */
            free_key(&c->alloc, &tr->keys[--tr->n_keys]);
        st = scm_clip_add_key(c, f, t, scm_state_factor_simplex(s, 0), w, size, err);
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}

/* A recording is not copied into a clone (two scenes would key one clip). */
static const scm__driver_ops recorder_ops = {SCM__PHASE_RECORD, record_key, free_recorder,
                                             NULL};

scm_status scm_scene_record(scm_scene *sc, scm_clip *clip, scm_error *err)
{
    static const char fn[] = "scm_scene_record";
    srecorder *r;
    size_t f;
    scm_status st = SCM_OK;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    SCM__CHECK_ARG(err, fn, clip);
    if (clip->n_tracks != 0)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: the clip must be empty", fn);
    r = scm__scene_driver(sc, &recorder_ops, 0);
    if (r == NULL) { /* the scene's one recorder, made on first use */
        r = scm__calloc(scm__scene_allocator(sc), 1, sizeof *r);
        if (r == NULL)
            return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
        if ((st = scm__scene_add_driver(sc, &recorder_ops, r, err)) != SCM_OK)
            return scm__fail(err, st, "%s: out of memory", fn);
    }
    for (f = 0; f < scm_scene_factor_count(sc) && st == SCM_OK; f++)
        st = scm_clip_add_track(clip, scm_scene_factor_name(sc, f),
                                scm_scene_factor_complex(sc, f), NULL, err);
    if (st != SCM_OK)
        return st;
    scm_clip_destroy(r->clip);
    scm__ref_inc(&clip->refs);
    r->clip = clip;
    r->start = scm_scene_time(sc);
    st = record_key(r, sc, r->start, 0.0, err);
    return st == SCM_OK ? scm__ok(err) : st;
}

scm_status scm_scene_stop_recording(scm_scene *sc, scm_error *err)
{
    srecorder *r;
    SCM__CHECK_PARAM(err, "scm_scene_stop_recording", sc, "scene");
    r = scm__scene_driver(sc, &recorder_ops, 0);
    if (r != NULL) {
        scm_clip_destroy(r->clip);
        r->clip = NULL;
    }
    return scm__ok(err);
}
