/* player.h: what drives a scene frame by frame for the command-line
 * players (scm-play, and scm-view's kiosk mode): a script's events or the
 * attract mode, eased tugs, the fitted view of a run, and pacing frames at
 * the wall clock's rate. */
#ifndef SCM_CLI_PLAYER_H
#define SCM_CLI_PLAYER_H

#include <scm/scm.h>
#include <scm/scm_file.h>
#if SCM_HAS_CAIRO
#include <scm/scm_cairo.h>
#endif

typedef struct event {
    double time, a, b, c;
    int kind; /* 0 tug, 1 anchor, 2 place */
    char name[65];
    size_t index;
} event;

/* A script tug under way: from where the point was to the goal, eased. */
typedef struct glide {
    int active;
    double t0, t1, from[2], to[2];
} glide;

/* What drives a scene frame by frame: the script's events (or the attract
 * mode) and the eased tugs under way. */
typedef struct player {
    scm_scene *sc;
    const event *events;
    size_t n_events, next_event;
    int scripted;
    double fps;
    glide *glides;     /* per tug point */
    double (*home)[2]; /* per tug point: where the attract mode circles */
} player;

/* 1 on success, 0 out of memory. */
int player_open(player *pl, scm_scene *sc, const event *events, size_t n_events,
                int scripted, double fps);
void player_close(player *pl);
/* The inputs of frame `frame` (events due, eased tugs, the attract mode),
 * then the step to it. */
scm_status play_frame(player *pl, int frame, scm_error *err);
/* Reads a script (scm-play --help has the syntax) for file's scene; 0, or
 * an exit code with the message printed (prefixed with `tool`). */
int read_script(const char *tool, const char *path, const scm_file *file, event **events,
                size_t *n);
#if SCM_HAS_CAIRO
/* One view for a run of the scene in the file at path with these inputs:
 * its first 10 seconds (or all of it) played on a fresh copy, the
 * pictures' bounds joined, into ro's view. */
void fit_run(const char *path, const event *events, size_t n_events, int scripted,
             double fps, double seconds, scm_render_options *ro);
#endif

#endif
