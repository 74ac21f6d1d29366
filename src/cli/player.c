/* player.c: what drives a scene frame by frame for scm-play and scm-view
 * (player.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "player.h"
#if SCM_HAS_CAIRO
#include "view.h"
#endif

/* Ease in and out (smoothstep) over [t0, t1]. */
static void glide_goal(const glide *g, double t, double goal[2])
{
    double u = g->t1 > g->t0 ? (t - g->t0) / (g->t1 - g->t0) : 1.0, k;
    u = u < 0 ? 0 : (u > 1 ? 1 : u);
    k = u * u * (3 - 2 * u);
    goal[0] = g->from[0] + (g->to[0] - g->from[0]) * k;
    goal[1] = g->from[1] + (g->to[1] - g->from[1]) * k;
}

int player_open(player *pl, scm_scene *sc, const event *events, size_t n_events,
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

void player_close(player *pl)
{
    free(pl->glides);
    free(pl->home);
}

scm_status play_frame(player *pl, int frame, scm_error *err)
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
/* A walker walks out of its first frame, a swing swings: the view holds
 * the run, not its first picture. */
void fit_run(const char *path, const event *events, size_t n_events, int scripted,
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

int read_script(const char *tool, const char *path, const scm_file *file, event **events,
                size_t *n)
{
    FILE *f = fopen(path, "r");
    scm_scene *sc = scm_file_scene(file);
    char line[512];
    size_t cap = 0, lineno = 0;
    if (f == NULL) {
        fprintf(stderr, "%s: cannot open script %s\n", tool, path);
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
            fprintf(stderr, "%s: %s:%zu: expected 'TIME tug|anchor|place NAME X Y'\n", tool,
                    path, lineno);
            fclose(f);
            return 1;
        }
        if (*n > 0 && e.time < (*events)[*n - 1].time) {
            fprintf(stderr, "%s: %s:%zu: time %g is before the previous line's %g "
                            "(times must not decrease)\n", tool, path, lineno, e.time,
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
            fprintf(stderr, "%s: %s:%zu: unknown event '%s'\n", tool, path, lineno, kind);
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
        fprintf(stderr, "%s: %s:%zu: no %s named '%s'\n", tool, path, lineno, kind, e.name);
        fclose(f);
        return 1;
    }
    fclose(f);
    return 0;
}
