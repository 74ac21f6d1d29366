/* player.c: what drives a scene frame by frame for scm-play and scm-view
 * (player.h). */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 200809L /* fileno */
#endif
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "player.h"
#if SCM_HAS_CAIRO
#include "view.h"
#endif

#ifndef S_ISFIFO /* Windows: pipes are _S_IFIFO */
#define S_ISFIFO(m) (((m) & _S_IFMT) == _S_IFIFO)
#endif

/* err (which may be NULL) says status with message. */
static scm_status set_error(scm_error *err, scm_status status, const char *message)
{
    if (err != NULL) {
        err->status = status;
        snprintf(err->message, sizeof err->message, "%s", message);
    }
    return status;
}

/* ---- problems ------------------------------------------------------------ */

/* Says one problem of the run at time t (the first PLAYER_MAX_SAID), and
 * counts it: a kiosk goes on, and its log says why the picture did. */
static void problem(player *pl, double t, const char *fmt, ...)
{
    va_list ap;
    if (pl->quiet)
        return;
    if (pl->n_problems < PLAYER_MAX_SAID) {
        fprintf(stderr, "%s: t=%.3f s: ", pl->tool, t);
        va_start(ap, fmt);
        vfprintf(stderr, fmt, ap);
        va_end(ap);
        fputc('\n', stderr);
    } else if (pl->n_problems == PLAYER_MAX_SAID) {
        fprintf(stderr, "%s: further problems are counted, not shown\n", pl->tool);
    }
    pl->n_problems++;
}

/* ---- frames ------------------------------------------------------------- */

/* Ease in and out (smoothstep) over [t0, t1]: 0 -> 1. */
static double glide_at(const glide *g, double t)
{
    double u = g->t1 > g->t0 ? (t - g->t0) / (g->t1 - g->t0) : 1.0;
    u = u < 0 ? 0 : (u > 1 ? 1 : u);
    return u * u * (3 - 2 * u);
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
    pl->tool = "scm-play";
    pl->glides = calloc(n + 1, sizeof *pl->glides);
    pl->home = calloc(n + 1, sizeof *pl->home);
    pl->moves = calloc(scm_scene_model_count(sc) + 1, sizeof *pl->moves);
    pl->faulted = calloc(scm_scene_behavior_count(sc) + 1, 1);
    for (p = 0; p < n && pl->home != NULL; p++)
        scm_scene_tug_point_position(sc, p, pl->home[p], NULL);
    return pl->glides != NULL && pl->home != NULL && pl->moves != NULL &&
           pl->faulted != NULL;
}

void player_close(player *pl)
{
    free(pl->glides);
    free(pl->home);
    free(pl->moves);
    free(pl->faulted);
}

static const char *const event_names[] = {"tug", "anchor", "place", "move"};

/* Starts (tug, move) or makes (anchor, place) the change of event e. */
static scm_status start_event(player *pl, const event *e, scm_error *err)
{
    scm_scene *sc = pl->sc;
    size_t k;
    if (e->kind == EVENT_TUG) { /* ease there, as a hand would */
        glide *g = &pl->glides[e->index];
        g->active = 1;
        g->t0 = e->time;
        g->t1 = e->time + 0.5;
        g->line = e->line;
        for (k = pl->next_event; k < pl->n_events; k++)
            if (pl->events[k].kind == EVENT_TUG && pl->events[k].index == e->index) {
                g->t1 = pl->events[k].time < g->t1 ? pl->events[k].time : g->t1;
                break;
            }
        g->to[0] = e->a;
        g->to[1] = e->b;
        return scm_scene_tug_point_position(sc, e->index, g->from, err);
    }
    if (e->kind == EVENT_ANCHOR)
        return scm_scene_set_anchor(sc, e->index, e->a, e->b, err);
    if (e->kind == EVENT_PLACE) {
        pl->moves[e->index].active = 0; /* a place ends a move under way */
        return scm_scene_set_placement(sc, e->index, e->a, e->b, e->c, err);
    }
    {
        glide *g = &pl->moves[e->index];
        double t[3];
        scm_status st = scm_scene_get_placement(sc, e->index, t, err);
        if (st != SCM_OK)
            return st;
        g->active = 1;
        g->t0 = e->time;
        g->t1 = e->time + e->duration;
        g->line = e->line;
        memcpy(g->from, t, sizeof t);
        g->to[0] = e->a;
        g->to[1] = e->b;
        g->to[2] = e->c;
        return SCM_OK;
    }
}

/* Every eased tug and move under way, at time t; a failed one is said and
 * dropped. */
static void run_glides(player *pl, double t)
{
    scm_scene *sc = pl->sc;
    size_t p, n_points = scm_scene_tug_point_count(sc), n_models = scm_scene_model_count(sc);
    scm_error err;
    for (p = 0; p < n_points; p++) {
        glide *g = &pl->glides[p];
        double k = glide_at(g, t), goal[2];
        if (!g->active)
            continue;
        goal[0] = g->from[0] + (g->to[0] - g->from[0]) * k;
        goal[1] = g->from[1] + (g->to[1] - g->from[1]) * k;
        if (scm_scene_request_tug(sc, p, goal, &err) != SCM_OK) {
            problem(pl, t, "script line %zu (tug %s): dropped: %s", g->line,
                    scm_scene_tug_point_name(sc, p), err.message);
            g->active = 0;
        }
        if (t >= g->t1)
            g->active = 0;
    }
    for (p = 0; p < n_models; p++) {
        glide *g = &pl->moves[p];
        double k = glide_at(g, t), at[3];
        size_t i;
        if (!g->active)
            continue;
        for (i = 0; i < 3; i++)
            at[i] = g->from[i] + (g->to[i] - g->from[i]) * k;
        if (scm_scene_set_placement(sc, p, at[0], at[1], at[2], &err) != SCM_OK) {
            problem(pl, t, "script line %zu (move %s): dropped: %s", g->line,
                    scm_scene_model_name(sc, p), err.message);
            g->active = 0;
        }
        if (t >= g->t1)
            g->active = 0;
    }
}

/* The attract mode: one point at a time round a small circle where it
 * starts, 4 s each. */
static void attract(player *pl, double t)
{
    size_t n_points = scm_scene_tug_point_count(pl->sc), p;
    double goal[2], r = 15, w = 2 * 3.14159265358979 / 4;
    if (n_points == 0)
        return;
    p = (size_t)(t / 4.0) % n_points;
    goal[0] = pl->home[p][0] + r * sin(w * t);
    goal[1] = pl->home[p][1] + r * (1 - cos(w * t));
    scm_scene_request_tug(pl->sc, p, goal, NULL);
}

/* A behaviour that stopped itself is said once. */
static void say_faults(player *pl, double t)
{
    size_t i, n = scm_scene_behavior_count(pl->sc);
    for (i = 0; i < n; i++) {
        const char *why = scm_scene_behavior_fault(pl->sc, i);
        if (why != NULL && !pl->faulted[i])
            problem(pl, t, "behaviour %zu: %s; the scene goes on without it", i, why);
        pl->faulted[i] = why != NULL;
    }
}

scm_status play_frame(player *pl, int frame, scm_error *err)
{
    scm_scene *sc = pl->sc;
    double t = frame / pl->fps;
    scm_error e_err;
    while (pl->next_event < pl->n_events && pl->events[pl->next_event].time <= t) {
        const event *e = &pl->events[pl->next_event++];
        scm_status st = start_event(pl, e, &e_err);
        if (st == SCM_ERR_NO_MEMORY)
            return set_error(err, st, e_err.message);
        if (st != SCM_OK)
            problem(pl, t, "script line %zu (%s %s): skipped: %s", e->line,
                    event_names[e->kind], e->name, e_err.message);
    }
    run_glides(pl, t);
    if (!pl->scripted)
        attract(pl, t);
    if (frame > 0) {
        scm_status st = scm_scene_step(sc, 1 / pl->fps, &e_err);
        if (st == SCM_ERR_NO_MEMORY)
            return set_error(err, st, e_err.message);
        if (st != SCM_OK) /* the scene stays where it was; the next frame tries again */
            problem(pl, t, "frame %d: the step failed: %s", frame, e_err.message);
        say_faults(pl, t);
    }
    return SCM_OK;
}

/* ---- the view ----------------------------------------------------------- */

int fit_run_box(const char *path, const event *events, size_t n_events, int scripted,
                double fps, double seconds, double box[4])
{
    scm_file *copy = NULL;
    scm_display_list *dl = NULL;
    player pl;
    int frame, frames = (int)ceil(fmin(seconds, 10.0) * fps), any = 0;
    if (scm_file_load(NULL, path, &copy, NULL) != SCM_OK ||
        scm_display_list_create(NULL, &dl, NULL) != SCM_OK ||
        !player_open(&pl, scm_file_scene(copy), events, n_events, scripted, fps)) {
        scm_display_list_destroy(dl);
        scm_file_destroy(copy);
        return 0;
    }
    pl.quiet = 1; /* the real run says its problems */
    for (frame = 0; frame < frames; frame++) {
        double b[4];
        if (play_frame(&pl, frame, NULL) != SCM_OK ||
            scm_scene_render(scm_file_scene(copy), dl, NULL) != SCM_OK)
            break;
        if (scm_display_list_bounds(dl, b, NULL) != SCM_OK)
            continue;
        box[0] = any ? fmin(box[0], b[0]) : b[0];
        box[1] = any ? fmin(box[1], b[1]) : b[1];
        box[2] = any ? fmax(box[2], b[2]) : b[2];
        box[3] = any ? fmax(box[3], b[3]) : b[3];
        any = 1;
    }
    player_close(&pl);
    scm_display_list_destroy(dl);
    scm_file_destroy(copy);
    return any;
}

void view_fit_box(view *v, const double box[4], double room)
{
    double bw = box[2] - box[0] > 0 ? box[2] - box[0] : 1;
    double bh = box[3] - box[1] > 0 ? box[3] - box[1] : 1;
    double s = fmin((v->width - 2 * v->margin) / (room * bw),
                    (v->height - 2 * v->margin) / (room * bh));
    v->m[0] = v->m[3] = s;
    v->m[1] = v->m[2] = 0;
    v->m[4] = v->width / 2.0 - s * (box[0] + box[2]) / 2;
    v->m[5] = v->height / 2.0 - s * (box[1] + box[3]) / 2;
}

int view_shows(const view *v, const double box[4])
{
    /* The view only scales and translates (view_fit_box). */
    double x0 = v->m[0] * box[0] + v->m[4], x1 = v->m[0] * box[2] + v->m[4];
    double y0 = v->m[3] * box[1] + v->m[5], y1 = v->m[3] * box[3] + v->m[5];
    if (x0 >= 0 && y0 >= 0 && x1 <= v->width && y1 <= v->height)
        return 2;
    return x1 > 0 && y1 > 0 && x0 < v->width && y0 < v->height ? 1 : 0;
}

#if SCM_HAS_CAIRO
/* A walker walks out of its first frame, a swing swings: the view holds
 * the run, not its first picture. */
void fit_run(const char *path, const event *events, size_t n_events, int scripted,
             double fps, double seconds, scm_render_options *ro)
{
    double box[4];
    if (fit_run_box(path, events, n_events, scripted, fps, seconds, box))
        fixed_view_box(box, 1.1, ro);
}
#endif

/* ---- drawing without cairo ---------------------------------------------- */

/* Premultiplied float RGBA canvases: the frame and its open layers. */
#define RASTER_MAX_LAYERS 8

typedef struct canvas {
    int width, height;
    float *px[RASTER_MAX_LAYERS + 1];
    double opacity[RASTER_MAX_LAYERS + 1];
    int depth;
} canvas;

/* Fills triangle (a, b, c) with its vertex colours blended source-over,
 * sampled at pixel centres. */
static void fill_triangle(canvas *cv, const float *xy, const uint8_t *rgba, const uint32_t *tri)
{
    float *px = cv->px[cv->depth];
    double ax = xy[2 * tri[0]], ay = xy[2 * tri[0] + 1], bx = xy[2 * tri[1]],
           by = xy[2 * tri[1] + 1], cx = xy[2 * tri[2]], cy = xy[2 * tri[2] + 1];
    double area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    int x0, x1, y0, y1, x, y, k;
    if (!(fabs(area) > 1e-12))
        return;
    x0 = (int)floor(fmax(0, fmin(ax, fmin(bx, cx))));
    x1 = (int)ceil(fmin(cv->width - 1, fmax(ax, fmax(bx, cx))));
    y0 = (int)floor(fmax(0, fmin(ay, fmin(by, cy))));
    y1 = (int)ceil(fmin(cv->height - 1, fmax(ay, fmax(by, cy))));
    for (y = y0; y <= y1; y++)
        for (x = x0; x <= x1; x++) {
            double px_ = x + 0.5, py = y + 0.5, w[3], c[4];
            float *d = px + 4 * ((size_t)y * cv->width + x);
            w[0] = ((bx - px_) * (cy - py) - (by - py) * (cx - px_)) / area;
            w[1] = ((cx - px_) * (ay - py) - (cy - py) * (ax - px_)) / area;
            w[2] = 1 - w[0] - w[1];
            if (w[0] < 0 || w[1] < 0 || w[2] < 0)
                continue;
            for (k = 0; k < 4; k++)
                c[k] = (w[0] * rgba[4 * tri[0] + k] + w[1] * rgba[4 * tri[1] + k] +
                        w[2] * rgba[4 * tri[2] + k]) / 255.0;
            for (k = 0; k < 3; k++)
                d[k] = (float)(c[k] * c[3] + d[k] * (1 - c[3]));
            d[3] = (float)(c[3] + d[3] * (1 - c[3]));
        }
}

/* Ends the innermost layer: composited over the one below. */
static void end_layer(canvas *cv)
{
    size_t i, n = (size_t)cv->width * cv->height * 4;
    const float *src = cv->px[cv->depth];
    float *dst = cv->px[cv->depth - 1];
    float o = (float)cv->opacity[cv->depth];
    for (i = 0; i < n; i += 4) {
        float a = src[i + 3] * o;
        dst[i] = src[i] * o + dst[i] * (1 - a);
        dst[i + 1] = src[i + 1] * o + dst[i + 1] * (1 - a);
        dst[i + 2] = src[i + 2] * o + dst[i + 2] * (1 - a);
        dst[i + 3] = a + dst[i + 3] * (1 - a);
    }
    cv->depth--;
}

/* Draws the mesh's batches in order. Layers nest (LAYER_END ends the
 * innermost): an offscreen one gets a canvas of its own, one that needs
 * none (or nested past RASTER_MAX_LAYERS canvases) is drawn directly. */
static scm_status draw_batches(canvas *cv, const scm_mesh *mesh, scm_error *err)
{
    size_t i, t, n = scm_mesh_batch_count(mesh), open = 0;
    const float *xy = scm_mesh_xy(mesh);
    const uint8_t *rgba = scm_mesh_rgba(mesh);
    const uint32_t *idx = scm_mesh_indices(mesh);
    size_t n_px = (size_t)cv->width * cv->height * 4;
    unsigned char own[256]; /* per open layer: it has a canvas */
    for (i = 0; i < n; i++) {
        scm_mesh_batch b = scm_mesh_batch_init();
        scm_status st = scm_mesh_batch_get(mesh, i, &b, err);
        if (st != SCM_OK)
            return st;
        if (b.kind == SCM_MESH_TRIANGLES) {
            for (t = b.first_index; t + 2 < b.first_index + b.n_indices; t += 3)
                fill_triangle(cv, xy, rgba, idx + t);
        } else if (b.kind == SCM_MESH_LAYER_BEGIN) {
            int mine = b.offscreen && cv->depth < RASTER_MAX_LAYERS;
            if (open == sizeof own)
                return set_error(err, SCM_ERR_LIMIT, "layers nested deeper than 256");
            own[open++] = (unsigned char)mine;
            if (!mine)
                continue;
            if (cv->px[cv->depth + 1] == NULL &&
                (cv->px[cv->depth + 1] = malloc(n_px * sizeof(float))) == NULL)
                return set_error(err, SCM_ERR_NO_MEMORY, "out of memory for a layer");
            memset(cv->px[cv->depth + 1], 0, n_px * sizeof(float));
            cv->opacity[++cv->depth] = b.opacity;
        } else if (open > 0 && own[--open]) {
            end_layer(cv);
        }
    }
    while (cv->depth > 0)
        end_layer(cv);
    return SCM_OK;
}

scm_status raster_frame(scm_mesh *mesh, const scm_display_list *dl, const view *v,
                        unsigned char *rgba, scm_error *err)
{
    scm_mesh_options mo = scm_mesh_default_options();
    canvas cv;
    size_t i, n = (size_t)v->width * v->height;
    scm_status st;
    memcpy(mo.transform, v->m, sizeof v->m);
    st = scm_mesh_build(mesh, dl, &mo, NULL, err);
    if (st != SCM_OK)
        return st;
    memset(&cv, 0, sizeof cv);
    cv.width = v->width;
    cv.height = v->height;
    cv.px[0] = malloc(n * 4 * sizeof(float));
    if (cv.px[0] == NULL)
        return set_error(err, SCM_ERR_NO_MEMORY, "out of memory for a frame");
    for (i = 0; i < n * 4; i++)
        cv.px[0][i] = 1; /* opaque white, as cairo's frames */
    st = draw_batches(&cv, mesh, err);
    for (i = 0; i < n * 4 && st == SCM_OK; i++)
        rgba[i] = (unsigned char)(fmin(1, fmax(0, cv.px[0][i])) * 255 + 0.5);
    for (i = 0; i <= RASTER_MAX_LAYERS; i++)
        free(cv.px[i]);
    return st;
}

/* ---- scripts ------------------------------------------------------------ */

/* Reads one line of at most SCRIPT_MAX_LINE bytes into line: 1 read, 0 at
 * the end, -1 too long, -2 a NUL byte (not a text file). */
static int read_line(FILE *f, char *line, size_t *total)
{
    size_t n = 0;
    int c, nul = 0;
    while ((c = getc(f)) != EOF) {
        if (++*total > SCRIPT_MAX_BYTES)
            return -3;
        if (c == '\n')
            break;
        if (c == '\0')
            nul = 1;
        if (n + 1 >= SCRIPT_MAX_LINE)
            return -1;
        line[n++] = (char)c;
    }
    line[n] = '\0';
    if (nul)
        return -2;
    return c == EOF && n == 0 ? 0 : 1;
}

/* Splits line into at most max fields at white space; their count, or
 * max + 1 when there are more. */
static int split(char *line, char **fields, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        while (*p != '\0' && isspace((unsigned char)*p))
            p++;
        if (*p == '\0')
            return n;
        if (n == max)
            return max + 1;
        fields[n++] = p;
        while (*p != '\0' && !isspace((unsigned char)*p))
            p++;
        if (*p != '\0')
            *p++ = '\0';
    }
}

/* The number in field `what`; 0 and a message in why when it is none or
 * beyond limit. */
static int number(const char *text, const char *what, double limit, double *out, char *why,
                  size_t why_size)
{
    char *end;
    errno = 0;
    *out = strtod(text, &end);
    if (end == text || *end != '\0') {
        snprintf(why, why_size, "%s '%s' is not a number", what, text);
        return 0;
    }
    if (!(fabs(*out) <= limit)) {
        snprintf(why, why_size, "%s %s is beyond %g", what, text, limit);
        return 0;
    }
    return 1;
}

static const char *const usage_of[] = {"TIME tug POINT X Y", "TIME anchor BEHAVIOR X Y",
                                       "TIME place MODEL X Y ANGLE",
                                       "TIME move MODEL X Y ANGLE SECONDS"};

/* One line's event into e; 0, or 1 with why set. */
static int parse_event(char *line, const scm_file *file, event *e, char *why, size_t why_size)
{
    static const char *const value_names[] = {"X", "Y", "ANGLE", "SECONDS"};
    static const int fields_of[] = {5, 5, 6, 7};
    scm_scene *sc = scm_file_scene(file);
    char *f[8];
    int n = split(line, f, 7), i;
    double v[4] = {0, 0, 0, 0};
    if (!number(f[0], "TIME", 86400 * 366.0, &e->time, why, why_size))
        return 1;
    if (n < 2) {
        snprintf(why, why_size, "expected an event after the time (tug, anchor, place, move)");
        return 1;
    }
    for (e->kind = 0; e->kind < 4 && strcmp(f[1], event_names[e->kind]) != 0; e->kind++)
        ;
    if (e->kind == 4) {
        snprintf(why, why_size, "unknown event '%.64s' (tug, anchor, place or move)", f[1]);
        return 1;
    }
    if (n < fields_of[e->kind]) {
        snprintf(why, why_size, "%s needs '%s': %s missing", f[1], usage_of[e->kind],
                 n < 3 ? "the name" : value_names[n - 3]);
        return 1;
    }
    if (n > fields_of[e->kind]) {
        snprintf(why, why_size, "%s takes '%s': '%.64s' is one field too many", f[1],
                 usage_of[e->kind], f[fields_of[e->kind]]);
        return 1;
    }
    if (strlen(f[2]) >= sizeof e->name) {
        snprintf(why, why_size, "the name '%.64s...' is longer than %zu bytes", f[2],
                 sizeof e->name - 1);
        return 1;
    }
    strcpy(e->name, f[2]);
    for (i = 3; i < n; i++)
        if (!number(f[i], value_names[i - 3],
                    i == 6 ? SCRIPT_MAX_DURATION : SCRIPT_MAX_COORD, &v[i - 3], why, why_size))
            return 1;
    e->a = v[0];
    e->b = v[1];
    e->c = n > 5 ? v[2] : 0;
    e->duration = n > 6 ? v[3] : 0;
    if (e->kind == EVENT_MOVE && !(e->duration > 0)) {
        snprintf(why, why_size, "move's SECONDS %s must be > 0 (a place is instant)", f[6]);
        return 1;
    }
    if (e->kind == EVENT_TUG) {
        if (scm_scene_tug_point_index(sc, e->name, &e->index, NULL) == SCM_OK)
            return 0;
        snprintf(why, why_size, "no tug point named '%s'", e->name);
    } else if (e->kind == EVENT_ANCHOR) {
        char *end;
        if (scm_file_behavior_index(file, e->name, &e->index, NULL) == SCM_OK)
            return 0;
        e->index = strtoul(e->name, &end, 10); /* or its index */
        if (*end == '\0' && end != e->name && isdigit((unsigned char)e->name[0]) &&
            e->index < scm_scene_behavior_count(sc))
            return 0;
        snprintf(why, why_size, "no behaviour named '%s' (nor one of index %s)", e->name,
                 e->name);
    } else {
        if (scm_scene_model_index(sc, e->name, &e->index, NULL) == SCM_OK)
            return 0;
        snprintf(why, why_size, "no model named '%s'", e->name);
    }
    return 1;
}

/* A script is a regular file or a pipe: a device (/dev/zero) never ends. */
static int streamable(FILE *f)
{
    struct stat s;
    if (fstat(fileno(f), &s) != 0)
        return 1; /* what reading will then say */
    return S_ISREG(s.st_mode) || S_ISFIFO(s.st_mode);
}

int read_script(const char *tool, const char *path, const scm_file *file, event **events,
                size_t *n)
{
    FILE *f = fopen(path, "r");
    char line[SCRIPT_MAX_LINE], why[256];
    size_t cap = 0, lineno = 0, total = 0;
    int got, status = 0;
    *events = NULL;
    *n = 0;
    if (f == NULL) {
        fprintf(stderr, "%s: cannot open script %s: %s\n", tool, path, strerror(errno));
        return 3;
    }
    if (!streamable(f)) {
        fprintf(stderr, "%s: script %s is not a regular file or a pipe\n", tool, path);
        fclose(f);
        return 1;
    }
    while (status == 0 && (got = read_line(f, line, &total)) != 0) {
        event e;
        lineno++;
        if (got < 0) {
            fprintf(stderr, "%s: %s:%zu: %s\n", tool, path, lineno,
                    got == -1   ? "the line is longer than the limit (255 bytes)"
                    : got == -2 ? "the line holds a NUL byte (not a text script)"
                                : "the script is longer than the limit (1 MiB)");
            status = 1;
            break;
        }
        if (strchr(line, '#'))
            *strchr(line, '#') = '\0';
        memset(&e, 0, sizeof e);
        e.line = lineno;
        if (split(line, (char *[1]){NULL}, 0) == 0)
            continue; /* blank or a comment */
        if (parse_event(line, file, &e, why, sizeof why) != 0) {
            fprintf(stderr, "%s: %s:%zu: %s\n", tool, path, lineno, why);
            status = 1;
        } else if (*n > 0 && e.time < (*events)[*n - 1].time) {
            fprintf(stderr, "%s: %s:%zu: time %g is before the previous line's %g "
                            "(times must not decrease)\n", tool, path, lineno, e.time,
                    (*events)[*n - 1].time);
            status = 1;
        } else {
            if (*n == cap) {
                event *grown = realloc(*events, (cap ? 2 * cap : 64) * sizeof **events);
                if (grown == NULL) {
                    fprintf(stderr, "%s: out of memory reading %s\n", tool, path);
                    status = 1;
                    break;
                }
                *events = grown;
                cap = cap ? 2 * cap : 64;
            }
            (*events)[(*n)++] = e;
        }
    }
    if (status == 0 && ferror(f)) {
        fprintf(stderr, "%s: cannot read script %s: %s\n", tool, path, strerror(errno));
        status = 3;
    }
    fclose(f);
    if (status != 0) {
        free(*events);
        *events = NULL;
        *n = 0;
    }
    return status;
}
