/* scm-play: the kiosk player. Loads a scene file and runs it headless for a
 * given time at a given frame rate: clips and behaviours step every frame,
 * input comes from a script or, without one, a built-in attract mode;
 * frames go to PNG files or raw RGBA on stdout (for a video encoder). The
 * help text below is the reference; docs/play.md has examples. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <scm/scm.h>
#include <scm/scm_file.h>
#if SCM_HAS_CAIRO
#include <scm/scm_cairo.h>

#include "view.h"
#endif

static const char help_text[] =
    "usage: scm-play FILE [--seconds S] [--fps F] [--size WxH] [--script FILE]\n"
    "                [--frames DIR | --raw] [--realtime]\n"
    "\n"
    "Runs the scene in FILE for S seconds (default 10, up to 86400) at F frames\n"
    "a second (default 30, 1 to 240): clips and behaviours step every frame.\n"
    "  --frames DIR  write DIR/frame-00000.png, ... (DIR is made if needed)\n"
    "  --raw         write raw RGBA frames (W x H x 4 bytes each) to stdout,\n"
    "                e.g. | ffmpeg -f rawvideo -pix_fmt rgba -s WxH -r F -i - out.mp4\n"
    "  --size WxH    frame size (default 320x240); one view for the whole run,\n"
    "                fitted to a dry run of its first 10 seconds\n"
    "  --realtime    pace the frames at the wall clock's rate (a kiosk screen);\n"
    "                without it frames are made as fast as possible\n"
    "  --script FILE input events, one a line ('#' starts a comment), times in\n"
    "                seconds from the start, not decreasing:\n"
    "      T tug POINT X Y          drag a tug point to (X, Y), easing there over\n"
    "                               half a second as a mouse would (or until the\n"
    "                               point's next tug)\n"
    "      T anchor BEHAVIOR X Y    move a mass-spring's anchor (its name, or index)\n"
    "      T place MODEL X Y ANGLE  place a model\n"
    "Without a script, the attract mode drags one tug point at a time round a\n"
    "small circle where it starts (4 s each, in turn).\n"
    "Prints the frames per second it achieved to stderr. SIGINT or SIGTERM stop\n"
    "it at the end of the frame (exit 130 or 143); a reader that closes stdout\n"
    "under --raw ends it cleanly with a message (exit 0).\n"
    "Exit codes: 0 done, 1 refused (a bad file or script), 2 usage, 3 input/\n"
    "output, 128 + the signal when stopped by one.\n";

static volatile sig_atomic_t stop_signal = 0;

static void on_signal(int sig)
{
    stop_signal = sig;
}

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

/* Ease in and out (smoothstep) over [t0, t1]. */
static void glide_goal(const glide *g, double t, double goal[2])
{
    double u = g->t1 > g->t0 ? (t - g->t0) / (g->t1 - g->t0) : 1.0, k;
    u = u < 0 ? 0 : (u > 1 ? 1 : u);
    k = u * u * (3 - 2 * u);
    goal[0] = g->from[0] + (g->to[0] - g->from[0]) * k;
    goal[1] = g->from[1] + (g->to[1] - g->from[1]) * k;
}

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

static int player_open(player *pl, scm_scene *sc, const event *events, size_t n_events,
                       int scripted, double fps)
{
    size_t p, n = scm_scene_tug_point_count(sc);
    memset(pl, 0, sizeof *pl);
    pl->sc = sc;
    pl->events = events;
    pl->n_events = n_events;
    pl->scripted = scripted;
    pl->fps = fps;
    pl->glides = calloc(n + 1, sizeof *pl->glides);
    pl->home = calloc(n + 1, sizeof *pl->home);
    for (p = 0; p < n && pl->home != NULL; p++)
        scm_scene_tug_point_position(sc, p, pl->home[p], NULL);
    return pl->glides != NULL && pl->home != NULL;
}

static void player_close(player *pl)
{
    free(pl->glides);
    free(pl->home);
}

/* The inputs of frame `frame` (events due, eased tugs, the attract mode),
 * then the step to it. */
static scm_status play_frame(player *pl, int frame, scm_error *err)
{
    scm_scene *sc = pl->sc;
    double t = frame / pl->fps;
    size_t p, n_points = scm_scene_tug_point_count(sc);
    scm_status st = SCM_OK;
    while (st == SCM_OK && pl->next_event < pl->n_events &&
           pl->events[pl->next_event].time <= t) {
        const event *e = &pl->events[pl->next_event++];
        if (e->kind == 0) { /* ease there, as a hand would */
            glide *g = &pl->glides[e->index];
            size_t k;
            g->active = 1;
            g->t0 = e->time;
            g->t1 = e->time + 0.5;
            for (k = pl->next_event; k < pl->n_events; k++)
                if (pl->events[k].kind == 0 && pl->events[k].index == e->index) {
                    g->t1 = pl->events[k].time < g->t1 ? pl->events[k].time : g->t1;
                    break;
                }
            scm_scene_tug_point_position(sc, e->index, g->from, NULL);
            g->to[0] = e->a;
            g->to[1] = e->b;
        } else if (e->kind == 1) {
            st = scm_scene_set_anchor(sc, e->index, e->a, e->b, err);
        } else {
            st = scm_scene_set_placement(sc, e->index, e->a, e->b, e->c, err);
        }
    }
    for (p = 0; p < n_points && st == SCM_OK; p++) {
        double goal[2];
        if (!pl->glides[p].active)
            continue;
        glide_goal(&pl->glides[p], t, goal);
        st = scm_scene_request_tug(sc, p, goal, err);
        if (t >= pl->glides[p].t1)
            pl->glides[p].active = 0;
    }
    if (st == SCM_OK && !pl->scripted && n_points > 0) {
        double goal[2], r = 15, w = 2 * 3.14159265358979 / 4;
        p = (size_t)(t / 4.0) % n_points; /* one point at a time, 4 s each */
        goal[0] = pl->home[p][0] + r * sin(w * t);
        goal[1] = pl->home[p][1] + r * (1 - cos(w * t));
        scm_scene_request_tug(sc, p, goal, NULL);
    }
    if (st == SCM_OK && frame > 0)
        st = scm_scene_step(sc, 1 / pl->fps, err);
    return st;
}

#if SCM_HAS_CAIRO
/* One view for the run: its first 10 seconds (or all of it) played once on
 * a fresh copy of the file with the same inputs, their pictures' bounds
 * joined (a walker walks out of its first frame, a swing swings). */
static void fit_run(const char *path, const event *events, size_t n_events, int scripted,
                    double fps, double seconds, scm_render_options *ro)
{
    scm_file *copy = NULL;
    scm_display_list *dl = NULL;
    player pl;
    double box[4] = {0, 0, 1, 1};
    int frame, frames = (int)ceil(fmin(seconds, 10.0) * fps), any = 0;
    if (scm_file_load(NULL, path, &copy, NULL) != SCM_OK ||
        scm_display_list_create(NULL, &dl, NULL) != SCM_OK ||
        !player_open(&pl, scm_file_scene(copy), events, n_events, scripted, fps)) {
        scm_display_list_destroy(dl);
        scm_file_destroy(copy);
        return;
    }
    for (frame = 0; frame < frames; frame++) {
        double b[4];
        if (play_frame(&pl, frame, NULL) != SCM_OK ||
            scm_scene_render(scm_file_scene(copy), dl, NULL) != SCM_OK)
            break;
        if (scm_display_list_bounds(dl, b, NULL) != SCM_OK)
            continue;
        join_box(box, b, &any);
    }
    if (any)
        fixed_view_box(box, 1.1, ro);
    player_close(&pl);
    scm_display_list_destroy(dl);
    scm_file_destroy(copy);
}
#endif

static int fail(const scm_error *err)
{
    fprintf(stderr, "scm-play: %s\n", err->message);
    return err->status == SCM_ERR_IO ? 3 : 1;
}

static int read_script(const char *path, const scm_file *file, event **events, size_t *n)
{
    FILE *f = fopen(path, "r");
    scm_scene *sc = scm_file_scene(file);
    char line[512];
    size_t cap = 0, lineno = 0;
    if (f == NULL) {
        fprintf(stderr, "scm-play: cannot open script %s\n", path);
        return 3;
    }
    *events = NULL;
    *n = 0;
    while (fgets(line, sizeof line, f)) {
        event e;
        char kind[16];
        int got;
        lineno++;
        if (strchr(line, '#'))
            *strchr(line, '#') = '\0';
        memset(&e, 0, sizeof e);
        got = sscanf(line, "%lf %15s %64s %lf %lf %lf", &e.time, kind, e.name, &e.a, &e.b, &e.c);
        if (got <= 0)
            continue;
        if (got < 5 || !isfinite(e.time) || !isfinite(e.a) || !isfinite(e.b)) {
            fprintf(stderr, "scm-play: %s:%zu: expected 'TIME tug|anchor|place NAME X Y'\n",
                    path, lineno);
            fclose(f);
            return 1;
        }
        if (*n > 0 && e.time < (*events)[*n - 1].time) {
            fprintf(stderr, "scm-play: %s:%zu: time %g is before the previous line's %g "
                            "(times must not decrease)\n", path, lineno, e.time,
                    (*events)[*n - 1].time);
            fclose(f);
            return 1;
        }
        if (strcmp(kind, "tug") == 0) {
            e.kind = 0;
            if (scm_scene_tug_point_index(sc, e.name, &e.index, NULL) != SCM_OK)
                goto unknown;
        } else if (strcmp(kind, "anchor") == 0) {
            char *end;
            e.kind = 1;
            if (scm_file_behavior_index(file, e.name, &e.index, NULL) != SCM_OK) {
                e.index = strtoul(e.name, &end, 10); /* or its index */
                if (*end != '\0' || end == e.name || e.index >= scm_scene_behavior_count(sc))
                    goto unknown;
            }
        } else if (strcmp(kind, "place") == 0) {
            e.kind = 2;
            if (got < 6 || scm_scene_model_index(sc, e.name, &e.index, NULL) != SCM_OK)
                goto unknown;
        } else {
            fprintf(stderr, "scm-play: %s:%zu: unknown event '%s'\n", path, lineno, kind);
            fclose(f);
            return 1;
        }
        if (*n == cap) {
            cap = cap ? 2 * cap : 64;
            *events = realloc(*events, cap * sizeof **events);
        }
        (*events)[(*n)++] = e;
        continue;
    unknown:
        fprintf(stderr, "scm-play: %s:%zu: no %s named '%s'\n", path, lineno, kind, e.name);
        fclose(f);
        return 1;
    }
    fclose(f);
    return 0;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    const char *file = NULL, *script = NULL, *frames = NULL;
    double seconds = 10, fps = 30, t0, elapsed;
    int width = 320, height = 240, raw = 0, realtime = 0, i, status = 0, n_frames, frame;
    int pipe_closed = 0, opened = 0;
    player pl;
    event *events = NULL;
    size_t n_events = 0;
    scm_file *f = NULL;
    scm_scene *sc;
    scm_display_list *dl = NULL;
    scm_error err;
    unsigned char *rgba = NULL;
#if SCM_HAS_CAIRO
    scm_render_options ro;
#endif
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(help_text, stdout);
            return 0;
        } else if (strcmp(a, "--raw") == 0) {
            raw = 1;
        } else if (strcmp(a, "--realtime") == 0) {
            realtime = 1;
        } else if (v != NULL && strcmp(a, "--seconds") == 0) {
            seconds = atof(v), i++;
        } else if (v != NULL && strcmp(a, "--fps") == 0) {
            fps = atof(v), i++;
        } else if (v != NULL && strcmp(a, "--size") == 0) {
            if (sscanf(v, "%dx%d", &width, &height) != 2)
                width = 0;
            i++;
        } else if (v != NULL && strcmp(a, "--script") == 0) {
            script = v, i++;
        } else if (v != NULL && strcmp(a, "--frames") == 0) {
            frames = v, i++;
        } else if (a[0] != '-' && file == NULL) {
            file = a;
        } else {
            fprintf(stderr, "scm-play: unexpected argument %s (see --help)\n", a);
            return 2;
        }
    }
    if (file == NULL || !(seconds > 0 && seconds <= 86400) || !(fps >= 1 && fps <= 240) ||
        width <= 0 || height <= 0 || width > 8192 || height > 8192 || (raw && frames)) {
        fprintf(stderr, "scm-play: needs FILE, --seconds in (0, 86400], --fps in [1, 240], a "
                        "sane --size, and at most one of --frames and --raw\n");
        return 2;
    }
#if !SCM_HAS_CAIRO
    if (raw || frames) {
        fprintf(stderr, "scm-play: this libscm was built without cairo: no frames\n");
        return 1;
    }
#endif
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    signal(SIGPIPE, SIG_IGN); /* a closed stdout is a write error, said and ended */
    if (scm_file_load(NULL, file, &f, &err) != SCM_OK)
        return fail(&err);
    sc = scm_file_scene(f);
    if (script != NULL && (status = read_script(script, f, &events, &n_events)) != 0)
        goto done;
    if (frames != NULL && mkdir(frames, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "scm-play: cannot create %s\n", frames);
        status = 3;
        goto done;
    }
    if (!player_open(&pl, sc, events, n_events, script != NULL, fps)) {
        fprintf(stderr, "scm-play: out of memory\n");
        status = 1;
        goto done;
    }
    opened = 1;
    if (scm_display_list_create(NULL, &dl, &err) != SCM_OK) {
        status = fail(&err);
        goto done;
    }
    rgba = malloc((size_t)width * height * 4);
#if SCM_HAS_CAIRO
    {
        ro = scm_render_default_options();
        ro.width = width;
        ro.height = height;
        ro.margin = 0.05 * (width < height ? width : height);
        ro.background[0] = ro.background[1] = ro.background[2] = ro.background[3] = 1;
        if (scm_scene_render(sc, dl, NULL) == SCM_OK)
            fixed_view(dl, &ro);
        if (raw || frames)
            fit_run(file, events, n_events, script != NULL, fps, seconds, &ro);
    }
#endif
    n_frames = (int)ceil(seconds * fps);
    t0 = now();
    for (frame = 0; frame < n_frames && !stop_signal && status == 0 && !pipe_closed; frame++) {
        double t = frame / fps;
        if (realtime) { /* wait for the frame's wall-clock time */
            double wait = t0 + t - now();
            if (wait > 0) {
                struct timespec ts;
                ts.tv_sec = (time_t)wait;
                ts.tv_nsec = (long)((wait - (double)ts.tv_sec) * 1e9);
                nanosleep(&ts, NULL);
            }
        }
        if (play_frame(&pl, frame, &err) != SCM_OK)
            status = fail(&err);
#if SCM_HAS_CAIRO
        if (status == 0 && (raw || frames)) {
            if (scm_scene_render(sc, dl, &err) != SCM_OK) {
                status = fail(&err);
            } else if (frames) {
                char path[4096];
                snprintf(path, sizeof path, "%s/frame-%05d.png", frames, frame);
                if (scm_cairo_write_file(dl, SCM_FORMAT_PNG, path, &ro, &err) != SCM_OK)
                    status = fail(&err);
            } else if (scm_cairo_render_rgba(dl, &ro, rgba, (size_t)width * height * 4,
                                             &err) != SCM_OK) {
                status = fail(&err);
            } else if (fwrite(rgba, 1, (size_t)width * height * 4, stdout) !=
                           (size_t)width * height * 4 ||
                       fflush(stdout) != 0) {
                if (errno == EPIPE)
                    pipe_closed = 1; /* the reader has what it wanted */
                else
                    status = 3;
            }
        }
#endif
    }
    elapsed = now() - t0;
    fprintf(stderr, "scm-play: %d frames in %.2f s: %.1f frames per second%s\n", frame,
            elapsed, elapsed > 0 ? frame / elapsed : 0.0,
            stop_signal ? " (stopped by a signal)"
            : pipe_closed ? " (the reader closed stdout)" : "");
    if (stop_signal && status == 0)
        status = 128 + (int)stop_signal;
done:
    free(rgba);
    if (opened)
        player_close(&pl);
    free(events);
    scm_display_list_destroy(dl);
    scm_file_destroy(f);
    return status;
}
