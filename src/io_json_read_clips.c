/* io_json_read_clips.c: the "clips" section: tracks of keyed weights and
 * the clips a file starts playing. */
#include <string.h>

#include "internal.h" /* SCM__NONE */
#include "io_json_read.h"

/* Weights given by name, {"e": 0.9, "f": 0.1}, into w in the positional
 * order of *simplex (the given simplex, or the lowest that holds every
 * named symbol with a weight). */
static scm_status named_weights(loader *ld, const scm_complex *c, json_t *named,
                               json_t *given_simplex, size_t *simplex, double *w)
{
    size_t n = scm_complex_symbol_count(c), sym, j, size;
    double *dense = scm__calloc(&ld->file->alloc, n, sizeof(double));
    const size_t *syms;
    const char *key;
    json_t *v;
    scm_status st = SCM_OK;
    if (dense == NULL)
        return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    json_object_foreach(named, key, v) {
        size_t o = enter_key(ld, key);
        if (scm_complex_symbol_index(c, key, &sym, NULL) != SCM_OK)
            st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no symbol '%s' in this factor", key);
        else
            st = get_number(ld, v, &dense[sym]);
        leave(ld, o);
        if (st != SCM_OK)
            break;
    }
    if (st == SCM_OK && given_simplex != NULL) {
        st = get_index(ld, given_simplex, simplex);
        if (st == SCM_OK && *simplex >= scm_complex_simplex_count(c))
            st = fail_at(ld, SCM_ERR_OUT_OF_RANGE, "the factor has no simplex %zu", *simplex);
    } else if (st == SCM_OK &&
               (st = scm_complex_locate(c, dense, n, SCM_WEIGHT_TOLERANCE, simplex,
                                        ld->err)) != SCM_OK) {
        st = passed_on(ld, st);
    }
    if (st == SCM_OK) {
        syms = scm_complex_simplex_symbols(c, *simplex, &size);
        for (j = 0; j < size; j++) {
            w[j] = dense[syms[j]];
            dense[syms[j]] = 0.0;
        }
        for (j = 0; j < n; j++)
            if (dense[j] != 0.0)
                st = fail_at(ld, SCM_ERR_NOT_IN_COMPLEX, "symbol '%s' is not in simplex %zu",
                             scm_complex_symbol_name(c, j), *simplex);
    }
    scm__free(&ld->file->alloc, dense);
    return st;
}

static scm_status load_track(loader *ld, scm_clip *clip, json_t *obj, const char **factor)
{
    static const char *const allowed[] = {"factor", "keys", NULL};
    static const char *const key_allowed[] = {"time", "simplex", "weights", NULL};
    static const char *const key_required[] = {"time", "weights", NULL};
    size_t f, t, n, i;
    json_t *keys = json_object_get(obj, "keys");
    scm_complex *c;
    scm_status st = check_object(ld, obj, allowed, allowed);
    if (st != SCM_OK)
        return st;
    st = find_factor(ld, obj, "factor", &f);
    if (st != SCM_OK)
        return st;
    *factor = scm_scene_factor_name(ld->file->scene, f);
    c = scm_scene_factor_complex(ld->file->scene, f);
    st = scm_clip_add_track(clip, *factor, c, &t, ld->err);
    if (st != SCM_OK)
        return passed_on(ld, st);
    MEMBER(ld, obj, "keys", get_array(ld, v_, &n));
    for (i = 0; i < n && st == SCM_OK; i++) {
        size_t old = enter_key(ld, "keys"), old2 = enter_index(ld, i), simplex = 0;
        json_t *k = json_array_get(keys, i);
        double time = 0, w[SCM_MAX_SIMPLEX_SIZE];
        st = check_object(ld, k, key_allowed, key_required);
        if (st == SCM_OK) {
            size_t o = enter_key(ld, "time");
            st = get_number(ld, json_object_get(k, "time"), &time);
            leave(ld, o);
        }
        if (st == SCM_OK && json_is_object(json_object_get(k, "weights"))) {
            /* {"e": 0.9, "f": 0.1}: the simplex is the one that holds them
             * (given, or found) */
            size_t o = enter_key(ld, "weights");
            st = named_weights(ld, c, json_object_get(k, "weights"),
                               json_object_get(k, "simplex"), &simplex, w);
            leave(ld, o);
        } else if (st == SCM_OK) {
            size_t o = enter_key(ld, "simplex");
            st = json_object_get(k, "simplex") == NULL
                     ? fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "missing: positional weights "
                               "need the simplex they are in (or give {symbol: weight})")
                     : get_index(ld, json_object_get(k, "simplex"), &simplex);
            if (st == SCM_OK && simplex >= scm_complex_simplex_count(c))
                st = fail_at(ld, SCM_ERR_OUT_OF_RANGE, "the factor has no simplex %zu",
                             simplex);
            leave(ld, o);
            if (st == SCM_OK) {
                o = enter_key(ld, "weights");
                st = get_numbers(ld, json_object_get(k, "weights"), w,
                                 scm_complex_simplex_size(c, simplex));
                leave(ld, o);
            }
        }
        if (st == SCM_OK && (st = scm_clip_add_key(clip, t, time, simplex, w,
                                                   scm_complex_simplex_size(c, simplex),
                                                   ld->err)))
            st = passed_on(ld, st);
        leave(ld, old2);
        leave(ld, old);
    }
    return st;
}

/* "play": {"on": ["tide", ...]} plays track i on another scene factor
 * (matched by structure: an isomorphism or a superset, scm_complex_match),
 * and "symbols": [["s", "r", "q"], ...] gives track i's symbol map (one
 * scene symbol per track symbol, in the track factor's symbol order).
 * Writes factors[] and maps[] (names in map_names). */
static scm_status play_targets(loader *ld, json_t *play, const scm_clip *clip,
                               const char **factors, const char *const **maps,
                               const char **map_names)
{
    size_t n_tracks = scm_clip_track_count(clip);
    json_t *on = json_object_get(play, "on"), *symbols = json_object_get(play, "symbols");
    size_t i, j, used = 0, n;
    scm_status st = SCM_OK;
    if (on != NULL) {
        size_t old = enter_key(ld, "on");
        st = get_names(ld, on, factors, SCM_MAX_FACTORS * 4, &n);
        if (st == SCM_OK && n != n_tracks)
            st = fail_at(ld, SCM_ERR_SIZE, "%zu factor names for %zu tracks", n, n_tracks);
        leave(ld, old);
    }
    if (st == SCM_OK && symbols != NULL) {
        size_t old = enter_key(ld, "symbols");
        st = get_array(ld, symbols, &n);
        if (st == SCM_OK && n != n_tracks)
            st = fail_at(ld, SCM_ERR_SIZE, "%zu symbol maps for %zu tracks", n, n_tracks);
        for (i = 0; i < n && st == SCM_OK; i++) {
            size_t o = enter_index(ld, i), m = 0;
            json_t *list = json_array_get(symbols, i);
            size_t want = scm_complex_symbol_count(scm_clip_track_complex(clip, i));
            if (!json_is_array(list) || json_array_size(list) != want ||
                used + want > SCM_MAX_FACTORS * 4 * 8)
                st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a list of %zu symbol "
                             "names (one per symbol of the track's factor, in its order)",
                             want);
            for (j = 0; st == SCM_OK && j < json_array_size(list); j++) {
                json_t *sym = json_array_get(list, j);
                if (!json_is_string(sym))
                    st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "entry %zu is not a name", j);
                else
                    map_names[used + m++] = json_string_value(sym);
            }
            maps[i] = map_names + used;
            used += m;
            leave(ld, o);
        }
        leave(ld, old);
    }
    return st;
}

/* A clip's or behaviour's name follows the library's rules for names
 * (scm_common.h: no whitespace, control characters or , ; : = { } [ ]), so
 * that scripts and the tools' options can name it. */
scm_status check_file_name(loader *ld, const char *name, const char *what,
                           size_t index)
{
    static const char fn[] = "scm_file_load";
    scm_error e;
    if (scm__check_name(name, what, index, fn, &e) == SCM_OK)
        return SCM_OK;
    return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "%s", e.message + sizeof fn + 1);
}

scm_status load_clip(loader *ld, json_t *obj, size_t index)
{
    static const char *const allowed[] = {"name", "tracks", "play", NULL};
    static const char *const required[] = {"name", "tracks", NULL};
    static const char *const play_allowed[] = {"start", "loop", "on", "symbols", NULL};
    scm_file *file = ld->file;
    json_t *tracks = json_object_get(obj, "tracks"), *play = json_object_get(obj, "play");
    const char *name, *factors[SCM_MAX_FACTORS * 4];
    const char *const *maps[SCM_MAX_FACTORS * 4];
    const char *map_names[SCM_MAX_FACTORS * 4 * 8];
    size_t n, i;
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "name", get_string(ld, v_, &name));
    {
        size_t o = enter_key(ld, "name");
        st = check_file_name(ld, name, "clip", index);
        leave(ld, o);
        if (st != SCM_OK)
            return st;
    }
    if (find_name(file->clip_names, index, name) != SCM__NONE)
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "two clips named '%s'", name);
    st = scm_clip_create(&file->alloc, &file->clips[index], ld->err);
    if (st != SCM_OK)
        return passed_on(ld, st);
    file->clip_names[index] = name;
    file->n_clips = index + 1;
    MEMBER(ld, obj, "tracks", get_array(ld, v_, &n));
    if (n > SCM_MAX_FACTORS * 4)
        return fail_at(ld, SCM_ERR_LIMIT, "more than %d tracks", SCM_MAX_FACTORS * 4);
    for (i = 0; i < n && st == SCM_OK; i++) {
        size_t old = enter_key(ld, "tracks"), old2 = enter_index(ld, i);
        st = load_track(ld, file->clips[index], json_array_get(tracks, i), &factors[i]);
        leave(ld, old2);
        leave(ld, old);
    }
    if (st == SCM_OK && play != NULL) {
        double start = 0;
        int loop = 0;
        size_t old = enter_key(ld, "play");
        st = check_object(ld, play, play_allowed, NULL);
        if (st == SCM_OK && json_object_get(play, "start")) {
            size_t o = enter_key(ld, "start");
            st = get_number(ld, json_object_get(play, "start"), &start);
            leave(ld, o);
        }
        if (st == SCM_OK && json_object_get(play, "loop")) {
            size_t o = enter_key(ld, "loop");
            if (!json_is_boolean(json_object_get(play, "loop")))
                st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected true or false");
            loop = json_is_true(json_object_get(play, "loop"));
            leave(ld, o);
        }
        if (st == SCM_OK)
            st = play_targets(ld, play, file->clips[index], factors, maps, map_names);
        if (st == SCM_OK &&
            (st = scm_scene_play_clip(file->scene, file->clips[index], factors,
                                      json_object_get(play, "symbols") ? maps : NULL, start,
                                      loop, NULL, ld->err)))
            st = passed_on(ld, st);
        leave(ld, old);
    }
    return st;
}
