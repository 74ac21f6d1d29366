/* scm_clip.h: clip motions (paper section 2.5): timed sequences of factor
 * states that any compatible scene can play, and recording of a scene.
 *
 * A clip has tracks, one per factor it animates, each over a complex of its
 * own and with keys: (time, owning simplex, weights). Between two keys in
 * one simplex the weights interpolate linearly. Between keys in different
 * simplices the state travels along the complex, never leaving it: through
 * the shortest chain of simplices that share faces (fewest steps, ties to
 * lower simplex indices), crossing each shared face at the first key's
 * weights on it (renormalised), else the second key's, else its centre;
 * each leg is straight within its simplex, and the time between the keys
 * is split among the legs in proportion to their lengths (sum of weight
 * changes). Keys in simplices that no chain connects jump at the second
 * key's time.
 *
 * A track plays on a scene factor whose complex is isomorphic to the
 * track's, or contains it as a subcomplex: a symbol map takes every clip
 * symbol to a scene symbol so that each clip simplex lands inside a scene
 * simplex. The map is given, or found: by symbol names first, else by
 * structure (an isomorphism when one exists, else an embedding).
 */
#ifndef SCM_CLIP_H
#define SCM_CLIP_H

#include "scm_scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scm_clip scm_clip;

SCM_API scm_status scm_clip_create(const scm_allocator *allocator, scm_clip **out,
                                   scm_error *err);
SCM_API void scm_clip_destroy(scm_clip *clip);

/* Adds a track (name distinct) over complex (a reference is taken). */
SCM_API scm_status scm_clip_add_track(scm_clip *clip, const char *name,
                                      scm_complex *complex, size_t *track, scm_error *err);
SCM_API size_t scm_clip_track_count(const scm_clip *clip);
SCM_API const char *scm_clip_track_name(const scm_clip *clip, size_t track);
SCM_API scm_complex *scm_clip_track_complex(const scm_clip *clip, size_t track);

/* Appends a key: time (finite, after the track's last key), the owning
 * simplex and its weights in simplex order (as scm_state_set_factor). */
SCM_API scm_status scm_clip_add_key(scm_clip *clip, size_t track, double time,
                                    size_t simplex, const double *weights, size_t n,
                                    scm_error *err);
SCM_API size_t scm_clip_key_count(const scm_clip *clip, size_t track);
/* Key `key`: its time, simplex, and dense weights (n = the symbol count). */
SCM_API scm_status scm_clip_get_key(const scm_clip *clip, size_t track, size_t key,
                                    double *time, size_t *simplex, double *weights,
                                    size_t n, scm_error *err);
/* The last key's time over all tracks (0 for an empty clip). */
SCM_API double scm_clip_duration(const scm_clip *clip);

/* The track's state at time t (clamped to its first and last keys): the
 * owning simplex and dense weights (n = the symbol count). SCM_ERR_SIZE for
 * a track without keys. */
SCM_API scm_status scm_clip_sample(const scm_clip *clip, size_t track, double t,
                                   size_t *simplex, double *weights, size_t n,
                                   scm_error *err);

/* Finds a symbol map from `from` into `to` (map[i] receives the target
 * symbol of from's symbol i; n = from's symbol count) as described above.
 * *isomorphic is set to 1 when the map is an isomorphism. SCM_ERR_MISMATCH
 * when there is none (or none within a million search steps). */
SCM_API scm_status scm_complex_match(const scm_complex *from, const scm_complex *to,
                                     size_t *map, size_t n, int *isomorphic,
                                     scm_error *err);

/* ---- clips in scenes --------------------------------------------------- */

/* Plays clip on scene from time `start` (scene time; the clip's time 0
 * plays then), looping when loop is 1. Track i drives the scene factor
 * named factors[i] (factors NULL, or an entry NULL: the factor named like
 * the track), through symbol_maps[i] (n scene symbol names, one per clip
 * symbol) or, when that is NULL, a map found by scm_complex_match. The
 * scene takes a reference to the clip. *player identifies the playback.
 * Where start is not after the scene's time, the clip shows at once (the
 * first frame does not jump; a scene file's clips with "play" too). */
SCM_API scm_status scm_scene_play_clip(scm_scene *scene, scm_clip *clip,
                                       const char *const *factors,
                                       const char *const *const *symbol_maps,
                                       double start, int loop, size_t *player,
                                       scm_error *err);
/* Stops a playback (the factors keep their states). */
SCM_API scm_status scm_scene_stop_clip(scm_scene *scene, size_t player, scm_error *err);
/* Pauses a playback (1) or resumes it (0): while paused its clock stands
 * still and it drives nothing (its factors are free to tug); resumed, it
 * goes on from where it stood. */
SCM_API scm_status scm_scene_pause_clip(scm_scene *scene, size_t player, int paused,
                                        scm_error *err);

/* Records the scene into clip (empty, no tracks): a track per scene factor
 * (named like it, over its complex) with a key now, then one after every
 * scm_scene_step and scm_scene_tug (a key at the time of the last key
 * replaces it). Played back from the recording's start, the clip gives the
 * recorded states at the recorded times exactly. */
SCM_API scm_status scm_scene_record(scm_scene *scene, scm_clip *clip, scm_error *err);
SCM_API scm_status scm_scene_stop_recording(scm_scene *scene, scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
