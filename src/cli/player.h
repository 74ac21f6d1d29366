/* player.h: what drives a scene frame by frame for the command-line
 * players (scm-play, and scm-view's kiosk mode): a script's events or the
 * attract mode, eased tugs and moves, the view of a run and whether the
 * picture is in it, and pacing frames at the wall clock's rate. */
#ifndef SCM_CLI_PLAYER_H
#define SCM_CLI_PLAYER_H

#include <scm/scm.h>
#include <scm/scm_file.h>
#if SCM_HAS_CAIRO
#include <scm/scm_cairo.h>
#endif

/* A script's limits: checked while reading, before any event runs. */
#define SCRIPT_MAX_LINE 256         /* bytes a line, its newline included */
#define SCRIPT_MAX_BYTES (1 << 20)  /* a script's size */
#define SCRIPT_MAX_COORD 1e9        /* |X|, |Y|, |ANGLE| */
#define SCRIPT_MAX_DURATION 3600.0  /* a move's seconds */

enum { EVENT_TUG, EVENT_ANCHOR, EVENT_PLACE, EVENT_MOVE };

typedef struct event {
    double time, a, b, c, duration;
    int kind;
    char name[65];
    size_t index, line; /* line: the script's, for messages */
} event;

/* An eased change under way (a script's tug of a point, a move of a
 * model): from where it was to the goal. */
typedef struct glide {
    int active;
    double t0, t1, from[3], to[3];
    size_t line;
} glide;

/* A picture -> frame transform (a, b, c, d, e, f) for width x height
 * pixels, margin pixels kept clear all round when it is fitted. */
typedef struct view {
    int width, height;
    double margin, m[6];
} view;

/* What drives a scene frame by frame: the script's events (or the attract
 * mode), the eased tugs and moves under way, and what went wrong. */
typedef struct player {
    scm_scene *sc;
    const event *events;
    size_t n_events, next_event;
    int scripted, quiet; /* quiet: say nothing (a dry run) */
    double fps;
    glide *glides;     /* per tug point */
    glide *moves;      /* per model */
    double (*home)[2]; /* per tug point: where the attract mode circles */
    unsigned char *faulted; /* per behaviour: its fault is said */
    const char *tool;  /* the prefix of what it says; default "scm-play" */
    size_t n_problems; /* events skipped, steps failed, behaviours stopped */
} player;

/* The most problems said on stderr; the rest are counted. */
#define PLAYER_MAX_SAID 20

/* 1 on success, 0 out of memory. */
int player_open(player *pl, scm_scene *sc, const event *events, size_t n_events,
                int scripted, double fps);
void player_close(player *pl);
/* The inputs of frame `frame` (events due, eased tugs and moves, the
 * attract mode), then the step to it. A script event that fails is
 * skipped, a step that fails leaves the scene where it was, a behaviour
 * that stops itself is said once: each is said on stderr (the first
 * PLAYER_MAX_SAID) and counted in n_problems, and the run goes on. Fails
 * only when out of memory. */
scm_status play_frame(player *pl, int frame, scm_error *err);
/* Reads a script (scm-play --help has the syntax and docs/play.md the
 * limits) for file's scene; 0, or an exit code with one line printed
 * (prefixed with `tool`) naming the line and what is wrong. */
int read_script(const char *tool, const char *path, const scm_file *file, event **events,
                size_t *n);

/* The bounds of every picture of a dry run of the scene in the file at
 * path with these inputs: its first 10 seconds (or all of it) played on a
 * fresh copy. 1 when box was set, 0 when nothing was drawn. */
int fit_run_box(const char *path, const event *events, size_t n_events, int scripted,
                double fps, double seconds, double box[4]);
/* v's transform fitted to box grown `room` times about its centre. */
void view_fit_box(view *v, const double box[4], double room);
/* How much of box v shows: 2 all of it, 1 part, 0 none. */
int view_shows(const view *v, const double box[4]);
#if SCM_HAS_CAIRO
/* fit_run_box's box into ro's view (as scm-view wants it). */
void fit_run(const char *path, const event *events, size_t n_events, int scripted,
             double fps, double seconds, scm_render_options *ro);
#endif
/* Draws dl through v into rgba (v's width x height x 4 bytes, straight
 * RGBA on white) from its triangle mesh, without cairo: no anti-aliasing;
 * offscreen layers are composited with their opacity. mesh is the caller's
 * (kept from frame to frame). */
scm_status raster_frame(scm_mesh *mesh, const scm_display_list *dl, const view *v,
                        unsigned char *rgba, scm_error *err);

#endif
