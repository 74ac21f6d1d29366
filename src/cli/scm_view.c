/* scm-view: opens a scene file in a window (SDL2, drawn by cairo) where
 * anyone can drag its tug points, with the state space of every factor
 * drawn beside the picture. The help text below is the reference. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <SDL.h>
#include <cairo.h>

#include "view_map.h"
#include "diagram.h"
#include "os.h"
#include "player.h"
#include "view.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char help_text[] =
    "usage: scm-view FILE [--size WxH] [--save PATH] [--kiosk] [--seconds S]\n"
    "\n"
    "Opens the scene in FILE in a window. Drag a tug point (highlighted under\n"
    "the mouse) and the state follows the hand: one tug a mouse event.\n"
    "Behaviours and clips run live. The panel on the right draws each factor's\n"
    "state space (its complex flattened) with the state as a dot; click or drag\n"
    "in it to set the factor.\n"
    "Keys (h shows them in the window):\n"
    "  space      pause or run time (behaviours and clips)\n"
    "  b          behaviours on or off       c    clips playing or paused\n"
    "  1 .. 9     lock or unlock factor 1 .. 9 (locked factors stay when dragging)\n"
    "  r          record a clip of what you do, r again to stop; p plays it back\n"
    "  s          save the scene with its state (to --save PATH, default\n"
    "             FILE with .saved.json)\n"
    "  x          screenshot (scm-view-N.png in the current folder)\n"
    "  0          reset: load FILE again        f    frame time on or off\n"
    "  q, Escape  quit\n"
    "The file is loaded again when it changes on disk (re-export from your\n"
    "drawing program and look).\n"
    "  --size WxH   window size (default 1024x768)\n"
    "  --kiosk      fullscreen attract mode: the points are dragged by themselves\n"
    "               (as scm-play's); any key or click ends it\n"
    "  --seconds S  quit after S seconds (for scripted runs)\n"
    "At start and at the end it prints each tug point's window position to\n"
    "stdout, one a line ('point NAME X Y'), for scripts that drive it; a drag\n"
    "whose last tug stopped short of the hand prints why when it ends\n"
    "('stopped NAME REASON: MEANING', e.g. 'stalled: a local optimum ...').\n"
    "Exit codes: 0 done, 1 refused (a bad file), 2 usage, 3 input/output (the\n"
    "file could not be read) or no display.\n";

#define PANEL 280   /* the diagrams' width */
#define HIT 12.0    /* pixels: how near the mouse picks a point */

typedef struct viewer {
    const char *path, *save_path;
    scm_file *file;
    scm_scene *sc;
    scm_display_list *dl;
    scm_render_options ro; /* picture -> window pixels (view) */
    diagrams dg;
    int width, height;
    int running, behaviors_on, clips_paused, show_help, show_time;
    int dragging, hover;   /* tug point indices, -1 none */
    scm_tug_stop drag_stop; /* how the drag's last tug stopped */
    int diagram_drag;      /* factor being set in the panel, -1 none */
    unsigned long locked;  /* a bit per factor (the first 64) */
    scm_clip *recording, *recorded;
    int screenshots;
    double frame_ms;
    time_t mtime;
    char message[SCM_ERROR_MESSAGE_SIZE + 64];
    scm_status load_status; /* the last load's: SCM_ERR_IO exits 3, as scm's */
} viewer;

static void say(viewer *v, const char *fmt, const char *detail)
{
    snprintf(v->message, sizeof v->message, fmt, detail);
}

/* ---- loading ----------------------------------------------------------- */

static time_t modified(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? st.st_mtime : 0;
}

/* Loads the file (again): on failure the old scene stays, and the message
 * says why. */
static int load(viewer *v)
{
    scm_file *f = NULL;
    scm_error err;
    size_t n;
    v->load_status = scm_file_load(NULL, v->path, &f, &err);
    if (v->load_status != SCM_OK) {
        say(v, "%s", err.message);
        return 0;
    }
    scm_clip_destroy(v->recording);
    v->recording = NULL;
    scm_file_destroy(v->file);
    v->file = f;
    v->sc = scm_file_scene(f);
    v->mtime = modified(v->path);
    v->dragging = v->hover = v->diagram_drag = -1;
    v->locked = 0;
    v->ro = scm_render_default_options();
    v->ro.width = v->width - PANEL;
    v->ro.height = v->height;
    v->ro.margin = 0.05 * (v->ro.width < v->ro.height ? v->ro.width : v->ro.height);
    v->ro.background[0] = v->ro.background[1] = v->ro.background[2] = 1;
    v->ro.background[3] = 1;
    fit_run(v->path, NULL, 0, 1, 30, 4, &v->ro); /* the view holds the first seconds */
    for (n = 0; n < scm_scene_behavior_count(v->sc); n++)
        scm_scene_enable_behavior(v->sc, n, v->behaviors_on, NULL);
    diagrams_layout(&v->dg, v->sc, v->width - PANEL, 0, PANEL, v->height);
    say(v, "%s", v->path);
    return 1;
}

/* The tug point under (x, y) in window pixels, or -1. */
static int point_at(const viewer *v, double x, double y)
{
    size_t p, n = scm_scene_tug_point_count(v->sc);
    int best = -1;
    double best_d = HIT;
    for (p = 0; p < n; p++) {
        double pos[2], w[2], d;
        if (scm_scene_tug_point_position(v->sc, p, pos, NULL) != SCM_OK)
            continue;
        affine_to_window(v->ro.view, pos, w);
        d = hypot(w[0] - x, w[1] - y);
        if (d < best_d) {
            best_d = d;
            best = (int)p;
        }
    }
    return best;
}

/* ---- input ------------------------------------------------------------- */

/* scm_tug.h's stops in words: the name and what it means. */
static const char *stop_words(scm_tug_stop stop)
{
    switch (stop) {
    case SCM_TUG_CONVERGED:
        return "converged: the goal reached";
    case SCM_TUG_STALLED:
        return "stalled: a local optimum short of the goal (no feasible move lowers the residual)";
    case SCM_TUG_ITERATION_LIMIT:
        return "iteration_limit: the step budget ran out short of the goal";
    }
    return "a stop this viewer does not know (scm_tug_stop)";
}

static void drag_to(viewer *v, double x, double y)
{
    size_t locks[64], n = 0, f;
    double goal[2];
    scm_tug_report r = scm_tug_report_init();
    scm_error err;
    for (f = 0; f < scm_scene_factor_count(v->sc) && f < 64; f++)
        if (v->locked >> f & 1)
            locks[n++] = f;
    affine_to_picture(v->ro.view, x, y, goal);
    if (scm_scene_tug(v->sc, (size_t)v->dragging, goal, locks, n, NULL, &r, &err) != SCM_OK) {
        say(v, "%s", err.message);
        return;
    }
    v->drag_stop = r.stop;
    if (r.stop != SCM_TUG_CONVERGED)
        snprintf(v->message, sizeof v->message, "%s %s",
                 scm_scene_tug_point_name(v->sc, (size_t)v->dragging), stop_words(r.stop));
    else
        say(v, "%s", scm_scene_tug_point_name(v->sc, (size_t)v->dragging));
}

static void toggle_behaviors(viewer *v)
{
    size_t n;
    v->behaviors_on = !v->behaviors_on;
    for (n = 0; n < scm_scene_behavior_count(v->sc); n++)
        scm_scene_enable_behavior(v->sc, n, v->behaviors_on, NULL);
    say(v, "%s", v->behaviors_on ? "behaviours on" : "behaviours off");
}

static void toggle_clips(viewer *v)
{
    size_t n = 0;
    v->clips_paused = !v->clips_paused;
    while (scm_scene_pause_clip(v->sc, n, v->clips_paused, NULL) == SCM_OK)
        n++;
    say(v, "%s", n == 0 ? "the scene plays no clip"
                        : v->clips_paused ? "clips paused" : "clips playing");
}

static void toggle_recording(viewer *v)
{
    if (v->recording != NULL) { /* stop: it becomes the one to play back */
        scm_scene_stop_recording(v->sc, NULL);
        scm_clip_destroy(v->recorded);
        v->recorded = v->recording;
        v->recording = NULL;
        say(v, "%s", "recorded: p plays it back");
        return;
    }
    if (scm_clip_create(NULL, &v->recording, NULL) != SCM_OK ||
        scm_scene_record(v->sc, v->recording, NULL) != SCM_OK) {
        scm_clip_destroy(v->recording);
        v->recording = NULL;
        say(v, "%s", "cannot record");
        return;
    }
    say(v, "%s", "recording: drag, then r again");
}

static void play_recording(viewer *v)
{
    scm_error err;
    if (v->recorded == NULL) {
        say(v, "%s", "nothing recorded yet (r)");
        return;
    }
    if (scm_scene_play_clip(v->sc, v->recorded, NULL, NULL, scm_scene_time(v->sc), 1, NULL,
                            &err) != SCM_OK)
        say(v, "%s", err.message);
    else
        say(v, "%s", "playing the recording (0 resets)");
    v->running = 1;
}

static void save(viewer *v)
{
    scm_error err;
    if (scm_file_save(v->file, v->save_path, &err) != SCM_OK)
        say(v, "%s", err.message);
    else
        say(v, "saved %s", v->save_path);
}

static void screenshot(viewer *v, cairo_surface_t *surface)
{
    char path[64];
    snprintf(path, sizeof path, "scm-view-%d.png", ++v->screenshots);
    if (cairo_surface_write_to_png(surface, path) == CAIRO_STATUS_SUCCESS)
        say(v, "wrote %s", path);
    else
        say(v, "cannot write %s", path);
}

static void toggle_lock(viewer *v, size_t f)
{
    if (f >= scm_scene_factor_count(v->sc) || f >= 64)
        return;
    v->locked ^= 1ul << f;
    say(v, v->locked >> f & 1 ? "locked %s" : "unlocked %s", scm_scene_factor_name(v->sc, f));
}

/* Returns 0 when the viewer should quit. */
static int key(viewer *v, SDL_Keycode k, cairo_surface_t *surface)
{
    switch (k) {
    case SDLK_q:
    case SDLK_ESCAPE: return 0;
    case SDLK_SPACE:
        v->running = !v->running;
        say(v, "%s", v->running ? "running" : "paused");
        break;
    case SDLK_b: toggle_behaviors(v); break;
    case SDLK_c: toggle_clips(v); break;
    case SDLK_r: toggle_recording(v); break;
    case SDLK_p: play_recording(v); break;
    case SDLK_s: save(v); break;
    case SDLK_x: screenshot(v, surface); break;
    case SDLK_0: load(v); break;
    case SDLK_f: v->show_time = !v->show_time; break;
    case SDLK_h: v->show_help = !v->show_help; break;
    default:
        if (k >= SDLK_1 && k <= SDLK_9)
            toggle_lock(v, (size_t)(k - SDLK_1));
    }
    return 1;
}

/* ---- drawing ----------------------------------------------------------- */

static void text(cairo_t *cr, double x, double y, const char *s)
{
    cairo_move_to(cr, x, y);
    cairo_show_text(cr, s);
}

static void draw_overlays(viewer *v, cairo_t *cr)
{
    static const char *const lines[] = {
        "drag a point: the state follows", "space  pause / run time",
        "b  behaviours on / off", "c  clips play / pause", "1..9  lock a factor",
        "r  record a clip, p  play it back", "s  save, x  screenshot, 0  reset",
        "f  frame time, h  this help, q  quit"};
    size_t i;
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 13);
    cairo_set_source_rgba(cr, 0.2, 0.2, 0.2, 1);
    text(cr, 10, v->height - 12, v->message);
    if (v->show_time) {
        char t[64];
        snprintf(t, sizeof t, "%.1f ms a frame", v->frame_ms);
        text(cr, 10, 20, t);
    }
    if (!v->show_help) {
        text(cr, v->width - PANEL - 90, 20, "h: help");
        return;
    }
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_rectangle(cr, 30, 40, 300, 24 + 18 * (double)(sizeof lines / sizeof lines[0]));
    cairo_fill(cr);
    cairo_set_source_rgba(cr, 0.1, 0.1, 0.1, 1);
    for (i = 0; i < sizeof lines / sizeof lines[0]; i++)
        text(cr, 44, 62 + 18 * (double)i, lines[i]);
}

static void draw_points(viewer *v, cairo_t *cr)
{
    size_t p, n = scm_scene_tug_point_count(v->sc);
    for (p = 0; p < n; p++) {
        double pos[2], w[2];
        int hot = (int)p == v->hover || (int)p == v->dragging;
        if (scm_scene_tug_point_position(v->sc, p, pos, NULL) != SCM_OK)
            continue;
        affine_to_window(v->ro.view, pos, w);
        cairo_new_path(cr);
        cairo_arc(cr, w[0], w[1], hot ? 7 : 3.5, 0, 2 * M_PI);
        cairo_set_source_rgba(cr, 0.95, 0.45, 0.1, hot ? 0.9 : 0.45);
        cairo_fill_preserve(cr);
        cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
        cairo_set_line_width(cr, 1.5);
        cairo_stroke(cr);
        if (hot) {
            cairo_set_source_rgba(cr, 0.2, 0.2, 0.2, 1);
            cairo_set_font_size(cr, 12);
            text(cr, w[0] + 10, w[1] - 8, scm_scene_tug_point_name(v->sc, p));
        }
    }
}

static void draw(viewer *v, cairo_t *cr)
{
    scm_error err;
    cairo_save(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_rectangle(cr, 0, 0, v->width - PANEL, v->height);
    cairo_clip(cr);
    cairo_transform(cr, &(cairo_matrix_t){v->ro.view[0], v->ro.view[1], v->ro.view[2],
                                          v->ro.view[3], v->ro.view[4], v->ro.view[5]});
    if (scm_scene_render(v->sc, v->dl, &err) != SCM_OK ||
        scm_cairo_draw(v->dl, cr, &err) != SCM_OK)
        say(v, "%s", err.message);
    cairo_restore(cr);
    draw_points(v, cr);
    diagrams_draw(&v->dg, v->sc, v->locked, cr);
    draw_overlays(v, cr);
}

/* ---- the loop ---------------------------------------------------------- */

static int parse_args(int argc, char **argv, viewer *v, int *kiosk, double *seconds)
{
    int i;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *next = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(help_text, stdout);
            exit(0);
        } else if (strcmp(a, "--kiosk") == 0) {
            *kiosk = 1;
        } else if ((strcmp(a, "--size") == 0 || strcmp(a, "--save") == 0 ||
                    strcmp(a, "--seconds") == 0) && next == NULL) {
            fprintf(stderr, "scm-view: %s needs a value\n", a);
            return 2;
        } else if (strcmp(a, "--size") == 0) {
            i++;
            if (sscanf(next, "%dx%d", &v->width, &v->height) != 2 || v->width < PANEL + 100 ||
                v->height < 200 || v->width > 8192 || v->height > 8192) {
                fprintf(stderr, "scm-view: --size takes WxH, at least %dx200\n", PANEL + 100);
                return 2;
            }
        } else if (strcmp(a, "--save") == 0) {
            v->save_path = argv[++i];
        } else if (strcmp(a, "--seconds") == 0) {
            *seconds = atof(argv[++i]);
            if (!(*seconds > 0)) {
                fprintf(stderr, "scm-view: --seconds takes a positive number\n");
                return 2;
            }
        } else if (a[0] == '-') {
            fprintf(stderr, "scm-view: unknown option %s (scm-view --help)\n", a);
            return 2;
        } else if (v->path == NULL) {
            v->path = a;
        } else {
            fprintf(stderr, "scm-view: unexpected argument %s\n", a);
            return 2;
        }
    }
    if (v->path == NULL) {
        fprintf(stderr, "scm-view: no scene file given (scm-view --help)\n");
        return 2;
    }
    return 0;
}

/* Handles one event; 0 to quit. */
static int handle(viewer *v, const SDL_Event *e, int kiosk, cairo_surface_t *surface)
{
    switch (e->type) {
    case SDL_QUIT: return 0;
    case SDL_KEYDOWN: return kiosk ? 0 : key(v, e->key.keysym.sym, surface);
    case SDL_MOUSEBUTTONDOWN:
        if (kiosk)
            return 0;
        if (e->button.x >= v->width - PANEL) {
            v->diagram_drag = diagrams_click(&v->dg, v->sc, e->button.x, e->button.y);
        } else {
            v->dragging = point_at(v, e->button.x, e->button.y);
            v->drag_stop = SCM_TUG_CONVERGED;
        }
        break;
    case SDL_MOUSEBUTTONUP:
        if (v->dragging >= 0 && v->drag_stop != SCM_TUG_CONVERGED) { /* for scripts */
            printf("stopped %s %s\n", scm_scene_tug_point_name(v->sc, (size_t)v->dragging),
                   stop_words(v->drag_stop));
            fflush(stdout);
        }
        v->dragging = v->diagram_drag = -1;
        break;
    case SDL_MOUSEMOTION:
        if (v->dragging >= 0)
            drag_to(v, e->motion.x, e->motion.y);
        else if (v->diagram_drag >= 0)
            diagrams_set(&v->dg, v->sc, (size_t)v->diagram_drag, e->motion.x, e->motion.y);
        else
            v->hover = point_at(v, e->motion.x, e->motion.y);
        break;
    }
    return 1;
}

int main(int argc, char **argv)
{
    viewer v;
    int kiosk = 0, status, go = 1, frame = 0, frames = 0;
    double seconds = 0, t0, last, next_check, work_ms = 0, worst_ms = 0;
    char save_default[4096];
    SDL_Window *win;
    SDL_Renderer *ren;
    SDL_Texture *tex;
    cairo_surface_t *surface;
    cairo_t *cr;
    player pl;
    memset(&v, 0, sizeof v);
    v.width = 1024;
    v.height = 768;
    v.running = v.behaviors_on = 1;
    if ((status = parse_args(argc, argv, &v, &kiosk, &seconds)) != 0)
        return status;
    if (v.save_path == NULL) {
        size_t n = strlen(v.path);
        snprintf(save_default, sizeof save_default, "%.*s.saved.json",
                 (int)(n > 5 && strcmp(v.path + n - 5, ".json") == 0 ? n - 5 : n), v.path);
        v.save_path = save_default;
    }
    if (scm_display_list_create(NULL, &v.dl, NULL) != SCM_OK || !load(&v)) {
        fprintf(stderr, "scm-view: %s\n", v.message);
        return v.load_status == SCM_ERR_IO ? 3 : 1;
    }
    if (SDL_Init(SDL_INIT_VIDEO) != 0) {
        fprintf(stderr, "scm-view: no display: %s\n", SDL_GetError());
        return 3;
    }
    win = SDL_CreateWindow("scm-view", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED,
                           v.width, v.height, kiosk ? SDL_WINDOW_FULLSCREEN_DESKTOP : 0);
    ren = win ? SDL_CreateRenderer(win, -1, 0) : NULL;
    if (ren == NULL) {
        fprintf(stderr, "scm-view: cannot open a window: %s\n", SDL_GetError());
        SDL_Quit();
        return 3;
    }
    if (kiosk) { /* the window is the screen's size: lay out again for it */
        SDL_GetWindowSize(win, &v.width, &v.height);
        load(&v);
    }
    tex = SDL_CreateTexture(ren, SDL_PIXELFORMAT_ARGB8888, SDL_TEXTUREACCESS_STREAMING,
                            v.width, v.height);
    surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, v.width, v.height);
    cr = cairo_create(surface);
    player_open(&pl, v.sc, NULL, 0, 0, 60);
    pl.tool = "scm-view"; /* its kiosk mode's problems are the viewer's */
    print_window_points(v.sc, v.ro.view);
    t0 = last = next_check = clock_now();
    while (go) {
        SDL_Event e;
        double now = clock_now(), dt = now - last, start;
        last = now;
        while (go && SDL_PollEvent(&e))
            go = handle(&v, &e, kiosk, surface);
        if (seconds > 0 && now - t0 >= seconds)
            go = 0;
        if (now >= next_check) { /* the artist saved the file again */
            next_check = now + 0.5;
            if (modified(v.path) != v.mtime && load(&v)) {
                player_close(&pl);
                player_open(&pl, v.sc, NULL, 0, 0, 60);
                pl.tool = "scm-view";
            }
        }
        start = clock_now();
        if (kiosk) {
            play_frame(&pl, frame++, NULL);
        } else if (v.running) {
            dt = dt < 1e-3 ? 1e-3 : (dt > 0.1 ? 0.1 : dt);
            scm_scene_step(v.sc, dt, NULL);
        }
        draw(&v, cr);
        cairo_surface_flush(surface);
        SDL_UpdateTexture(tex, NULL, cairo_image_surface_get_data(surface),
                          cairo_image_surface_get_stride(surface));
        v.frame_ms = 1e3 * (clock_now() - start);
        work_ms += v.frame_ms;
        worst_ms = v.frame_ms > worst_ms ? v.frame_ms : worst_ms;
        frames++;
        SDL_RenderCopy(ren, tex, NULL, NULL);
        SDL_RenderPresent(ren);
        sleep_until(now + 1.0 / 60); /* about the display's rate, without vsync */
    }
    print_window_points(v.sc, v.ro.view); /* where the hand left them */
    fprintf(stderr, "scm-view: %d frames, %.2f ms a frame to step and draw on average, %.2f "
            "at most\n", frames, frames ? work_ms / frames : 0.0, worst_ms);
    player_close(&pl);
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
    SDL_DestroyTexture(tex);
    SDL_DestroyRenderer(ren);
    SDL_DestroyWindow(win);
    SDL_Quit();
    scm_clip_destroy(v.recording);
    scm_clip_destroy(v.recorded);
    diagrams_free(&v.dg);
    scm_display_list_destroy(v.dl);
    scm_file_destroy(v.file);
    return 0;
}
