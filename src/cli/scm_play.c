/* scm-play: the kiosk player. Loads a scene file and runs it headless for a
 * given time at a given frame rate: clips and behaviours step every frame,
 * input comes from a script or, without one, a built-in attract mode that
 * circles every tug point; frames go to PNG files or raw RGBA on stdout
 * (for a video encoder). Prints the frames per second it achieved, and
 * stops cleanly at the end of the next frame on SIGINT or SIGTERM.
 *
 *   scm-play FILE [--seconds S] [--fps F] [--size WxH]
 *                 [--script FILE] [--frames DIR | --raw]
 *
 * Script lines (times in seconds, '#' starts a comment):
 *   T tug POINT X Y          drag a tug point toward (X, Y) at time T
 *   T anchor BEHAVIOR X Y    move a mass-spring's anchor (behaviour index)
 *   T place MODEL X Y ANGLE  place a model
 * Exit codes as scm's: 0, 1 refused, 2 usage, 3 input/output. */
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

static volatile sig_atomic_t stop_requested = 0;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

typedef struct event {
    double time, a, b, c;
    int kind; /* 0 tug, 1 anchor, 2 place */
    char name[65];
    size_t index;
} event;

static int fail(const scm_error *err)
{
    fprintf(stderr, "scm-play: %s\n", err->message);
    return err->status == SCM_ERR_IO ? 3 : 1;
}

static int read_script(const char *path, scm_scene *sc, event **events, size_t *n)
{
    FILE *f = fopen(path, "r");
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
        if (strcmp(kind, "tug") == 0) {
            e.kind = 0;
            if (scm_scene_tug_point_index(sc, e.name, &e.index, NULL) != SCM_OK)
                goto unknown;
        } else if (strcmp(kind, "anchor") == 0) {
            char *end;
            e.kind = 1;
            e.index = strtoul(e.name, &end, 10);
            if (*end != '\0' || e.index >= scm_scene_behavior_count(sc))
                goto unknown;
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
    double seconds = 10, fps = 30, t0, elapsed, (*home)[2] = NULL;
    int width = 320, height = 240, raw = 0, i, status = 0, n_frames, frame;
    event *events = NULL;
    size_t n_events = 0, next_event = 0, p;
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
            puts("usage: scm-play FILE [--seconds S] [--fps F] [--size WxH] [--script FILE] "
                 "[--frames DIR | --raw]");
            return 0;
        } else if (strcmp(a, "--raw") == 0) {
            raw = 1;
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
    if (scm_file_load(NULL, file, &f, &err) != SCM_OK)
        return fail(&err);
    sc = scm_file_scene(f);
    if (script != NULL && (status = read_script(script, sc, &events, &n_events)) != 0)
        goto done;
    if (frames != NULL && mkdir(frames, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "scm-play: cannot create %s\n", frames);
        status = 3;
        goto done;
    }
    /* Attract mode circles every tug point around where it starts. */
    home = calloc(scm_scene_tug_point_count(sc) + 1, sizeof *home);
    for (p = 0; p < scm_scene_tug_point_count(sc); p++)
        scm_scene_tug_point_position(sc, p, home[p], NULL);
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
    }
#endif
    n_frames = (int)ceil(seconds * fps);
    t0 = now();
    for (frame = 0; frame < n_frames && !stop_requested && status == 0; frame++) {
        double t = frame / fps;
        while (next_event < n_events && events[next_event].time <= t) {
            const event *e = &events[next_event++];
            double goal[2];
            goal[0] = e->a;
            goal[1] = e->b;
            if ((e->kind == 0 && scm_scene_request_tug(sc, e->index, goal, &err) != SCM_OK) ||
                (e->kind == 1 && scm_scene_set_anchor(sc, e->index, e->a, e->b, &err) != SCM_OK) ||
                (e->kind == 2 &&
                 scm_scene_set_placement(sc, e->index, e->a, e->b, e->c, &err) != SCM_OK))
                status = fail(&err);
        }
        if (script == NULL)
            for (p = 0; p < scm_scene_tug_point_count(sc); p++) {
                double goal[2], r = 15, w = 2 * 3.14159265358979 / 4;
                goal[0] = home[p][0] + r * sin(w * t + p);
                goal[1] = home[p][1] + r * (1 - cos(w * t + p));
                scm_scene_request_tug(sc, p, goal, NULL);
            }
        if (status == 0 && frame > 0 && scm_scene_step(sc, 1 / fps, &err) != SCM_OK)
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
                       (size_t)width * height * 4) {
                status = 3;
            }
        }
#endif
    }
    elapsed = now() - t0;
    fprintf(stderr, "scm-play: %d frames in %.2f s: %.1f frames per second%s\n", frame,
            elapsed, elapsed > 0 ? frame / elapsed : 0.0,
            stop_requested ? " (stopped by a signal)" : "");
done:
    free(rgba);
    free(home);
    free(events);
    scm_display_list_destroy(dl);
    scm_file_destroy(f);
    return status;
}
