/* scm-play: the kiosk player. Loads a scene file and runs it headless for a
 * given time at a given frame rate: clips and behaviours step every frame,
 * input comes from a script or, without one, a built-in attract mode;
 * frames go to PNG files or raw RGBA on stdout (for a video encoder). The
 * help text below is the reference; docs/play.md has examples. */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 200809L /* dirent's readdir */
#endif
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "os.h"
#include "player.h"
#if SCM_HAS_CAIRO
#include "view.h"
#endif

static const char help_text[] =
    "usage: scm-play FILE [--seconds S] [--fps F] [--size WxH] [--script FILE]\n"
    "                [--frames DIR [--overwrite] | --raw] [--view fixed|refit]\n"
    "                [--draw cairo|mesh] [--realtime]\n"
    "\n"
    "Runs the scene in FILE for S seconds (default 10, up to 86400) at F frames\n"
    "a second (default 30, 1 to 240): clips and behaviours step every frame.\n"
    "  --frames DIR  write DIR/frame-00000.png, ... (DIR is made if needed; one\n"
    "                holding frames of an earlier run is refused); needs cairo\n"
    "  --overwrite   remove DIR's earlier frames first\n"
    "  --raw         write raw RGBA frames (W x H x 4 bytes each) to stdout,\n"
    "                e.g. | ffmpeg -f rawvideo -pix_fmt rgba -s WxH -r F -i - out.mp4\n"
    "  --draw cairo|mesh  how --raw frames are drawn: by cairo (the default where\n"
    "                libscm has it) or from the triangle mesh without cairo (the\n"
    "                only way without it: no anti-aliasing)\n"
    "  --size WxH    frame size (default 320x240, 1 to 8192 each)\n"
    "  --view fixed  (default) one view for the whole run, fitted to a dry run\n"
    "                of its first 10 seconds; says when the picture leaves it\n"
    "  --view refit  the same, fitted again to the picture when it leaves the\n"
    "                frame (a wandering scene stays in view)\n"
    "  --realtime    pace the frames at the wall clock's rate (a kiosk screen);\n"
    "                without it frames are made as fast as possible\n"
    "  --script FILE input events, one a line ('#' starts a comment), times in\n"
    "                seconds from the start, not decreasing:\n"
    "      T tug POINT X Y          drag a tug point to (X, Y), easing there over\n"
    "                               half a second as a mouse would (or until the\n"
    "                               point's next tug)\n"
    "      T anchor BEHAVIOR X Y    move a mass-spring's anchor (its name, or index)\n"
    "      T place MODEL X Y ANGLE  place a model at once\n"
    "      T move MODEL X Y ANGLE D move a model there, eased over D seconds\n"
    "Without a script, the attract mode drags one tug point at a time round a\n"
    "small circle where it starts (4 s each, in turn).\n"
    "A script event that fails is skipped, a step that fails is retried at the\n"
    "next frame, a behaviour that stops itself is said: each on stderr, and the\n"
    "run goes on. Without --frames or --raw it only runs the scene (a check).\n"
    "Prints the frames per second it achieved to stderr. SIGINT or SIGTERM stop\n"
    "it at the end of the frame (exit 130 or 143); a reader that closes stdout\n"
    "under --raw ends it cleanly with a message (exit 0).\n"
    "Exit codes: 0 done, 1 refused (a bad file or script), 2 usage, 3 input/\n"
    "output, 4 done but events, steps or behaviours failed (said on stderr),\n"
    "128 + the signal when stopped by one.\n";

static const char usage_text[] =
    "usage: scm-play FILE [--seconds S] [--fps F] [--size WxH] [--script FILE]\n"
    "                [--frames DIR [--overwrite] | --raw] [--view fixed|refit]\n"
    "                [--draw cairo|mesh] [--realtime]   (--help says more)\n";

static volatile sig_atomic_t stop_signal = 0;

static void on_signal(int sig)
{
    stop_signal = sig;
}

static int fail(const scm_error *err)
{
    fprintf(stderr, "scm-play: %s\n", err->message);
    return err->status == SCM_ERR_IO ? 3 : 1;
}

/* What the command line asks. */
typedef struct options {
    const char *file, *script, *frames;
    double seconds, fps;
    int width, height, raw, realtime, overwrite, refit;
    int mesh; /* --raw frames drawn from the triangle mesh, not cairo */
} options;

/* The number after option `name` into out, within [lo, hi]; 0 and a line
 * naming it when it is not. */
static int option_number(const char *name, const char *text, double lo, double hi,
                         double *out)
{
    char *end;
    *out = strtod(text, &end);
    if (end == text || *end != '\0') {
        fprintf(stderr, "scm-play: %s '%s' is not a number\n", name, text);
        return 0;
    }
    if (!(*out >= lo && *out <= hi)) {
        fprintf(stderr, "scm-play: %s %s is not in [%g, %g]\n", name, text, lo, hi);
        return 0;
    }
    return 1;
}

static int option_size(const char *text, int *width, int *height)
{
    char tail;
    if (sscanf(text, "%dx%d%c", width, height, &tail) != 2 || *width < 1 || *height < 1 ||
        *width > 8192 || *height > 8192) {
        fprintf(stderr, "scm-play: --size '%s' is not WxH with each 1 to 8192\n", text);
        return 0;
    }
    return 1;
}

/* 0, or the exit code (2, or 0 for --help) with what was wrong said. */
static int parse_options(int argc, char **argv, options *o, int *done)
{
    static const char *const valued[] = {"--seconds", "--fps", "--size", "--script",
                                         "--frames", "--view", "--draw"};
    int i, k;
    memset(o, 0, sizeof *o);
    o->seconds = 10;
    o->fps = 30;
    o->width = 320;
    o->height = 240;
    o->mesh = !SCM_HAS_CAIRO;
    *done = 0;
    if (argc < 2) {
        fputs(usage_text, stderr);
        return 2;
    }
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(help_text, stdout);
            *done = 1;
            return 0;
        } else if (strcmp(a, "--raw") == 0) {
            o->raw = 1;
            continue;
        } else if (strcmp(a, "--realtime") == 0) {
            o->realtime = 1;
            continue;
        } else if (strcmp(a, "--overwrite") == 0) {
            o->overwrite = 1;
            continue;
        } else if (a[0] != '-' || a[1] == '\0') {
            if (o->file != NULL) {
                fprintf(stderr, "scm-play: a second FILE '%s' (one scene a run)\n", a);
                return 2;
            }
            o->file = a;
            continue;
        }
        for (k = 0; k < 7 && strcmp(a, valued[k]) != 0; k++)
            ;
        if (k == 7) {
            fprintf(stderr, "scm-play: unknown option '%s' (see --help)\n", a);
            return 2;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "scm-play: %s needs a value (see --help)\n", a);
            return 2;
        }
        v = argv[++i];
        if ((k == 0 && !option_number(a, v, 1e-3, 86400, &o->seconds)) ||
            (k == 1 && !option_number(a, v, 1, 240, &o->fps)) ||
            (k == 2 && !option_size(v, &o->width, &o->height)))
            return 2;
        if (k == 3)
            o->script = v;
        if (k == 4)
            o->frames = v;
        if (k == 5) {
            if (strcmp(v, "fixed") != 0 && strcmp(v, "refit") != 0) {
                fprintf(stderr, "scm-play: --view '%s' is not fixed or refit\n", v);
                return 2;
            }
            o->refit = strcmp(v, "refit") == 0;
        }
        if (k == 6) {
            if (strcmp(v, "cairo") != 0 && strcmp(v, "mesh") != 0) {
                fprintf(stderr, "scm-play: --draw '%s' is not cairo or mesh\n", v);
                return 2;
            }
            o->mesh = strcmp(v, "mesh") == 0;
        }
    }
    if (o->file == NULL) {
        fprintf(stderr, "scm-play: no scene FILE given\n%s", usage_text);
        return 2;
    }
    if (o->raw && o->frames) {
        fprintf(stderr, "scm-play: --frames and --raw cannot both be given\n");
        return 2;
    }
    if (o->overwrite && !o->frames) {
        fprintf(stderr, "scm-play: --overwrite is for --frames DIR\n");
        return 2;
    }
    return 0;
}

/* "frame-00012.png" (a frame), or a temporary a killed run left of one. */
static int frame_name(const char *name, int *temporary)
{
    int n = 0;
    if (sscanf(name, "frame-%*5[0-9].png%n", &n) != 0 || n != 15)
        return 0;
    *temporary = strncmp(name + 15, ".tmp-", 5) == 0;
    return name[15] == '\0' || *temporary;
}

/* DIR made, a killed run's temporaries removed, and an earlier run's frames
 * refused or (with --overwrite) removed, so that every frame there is this
 * run's. 0, or the exit code with the line said. */
static int prepare_folder(const char *dir, int overwrite)
{
    DIR *d;
    struct dirent *e;
    size_t temps = 0, old = 0, removed = 0;
    char path[4096];
    if (make_folder(dir) < 0) {
        fprintf(stderr, "scm-play: cannot create %s: %s\n", dir, strerror(errno));
        return 3;
    }
    for (int pass = 0; pass < 2; pass++) {
        if ((d = opendir(dir)) == NULL) {
            fprintf(stderr, "scm-play: cannot read %s: %s\n", dir, strerror(errno));
            return 3;
        }
        while ((e = readdir(d)) != NULL) {
            int temporary;
            if (!frame_name(e->d_name, &temporary))
                continue;
            if (pass == 0) {
                temps += temporary;
                old += !temporary;
                continue;
            }
            if (!temporary && !overwrite)
                continue;
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            if (remove(path) != 0) {
                fprintf(stderr, "scm-play: cannot remove %s: %s\n", path, strerror(errno));
                closedir(d);
                return 3;
            }
            removed++;
        }
        closedir(d);
        if (pass == 0 && old > 0 && !overwrite) {
            fprintf(stderr, "scm-play: %s holds %zu frames of an earlier run; --overwrite "
                            "replaces them\n", dir, old);
            return 1;
        }
    }
    if (removed > 0)
        fprintf(stderr, "scm-play: removed %zu earlier frames and %zu temporaries a killed "
                        "run left from %s\n", old, temps, dir);
    return 0;
}

/* The run's view: the first picture with room, then the dry run's. */
static void open_view(const options *o, scm_scene *sc, scm_display_list *dl,
                      const event *events, size_t n_events, view *v)
{
    double box[4];
    v->width = o->width;
    v->height = o->height;
    v->margin = 0.05 * (o->width < o->height ? o->width : o->height);
    v->m[0] = v->m[3] = 1;
    v->m[1] = v->m[2] = v->m[4] = v->m[5] = 0;
    if (scm_scene_render(sc, dl, NULL) == SCM_OK && scm_display_list_bounds(dl, box, NULL) == SCM_OK)
        view_fit_box(v, box, 1.5);
    if (fit_run_box(o->file, events, n_events, o->script != NULL, o->fps, o->seconds, box))
        view_fit_box(v, box, 1.1);
}

/* Whether this frame's picture is in the view; the view refitted to it
 * (refit), or said when it leaves (fixed). */
typedef struct watch {
    int last;             /* view_shows of the last frame: 2, 1, 0 */
    size_t outside, refits, said;
} watch;

static void watch_frame(watch *w, const options *o, const scm_display_list *dl, view *v,
                        int frame)
{
    double box[4];
    int shows;
    if (scm_display_list_bounds(dl, box, NULL) != SCM_OK)
        return; /* nothing drawn: nothing to lose */
    shows = view_shows(v, box);
    if (shows < 2 && o->refit) {
        view_fit_box(v, box, 1.5);
        w->refits++;
        shows = 2;
    }
    if (shows < 2)
        w->outside++;
    if (shows < w->last && w->said < PLAYER_MAX_SAID) {
        fprintf(stderr, "scm-play: t=%.3f s (frame %d): %s (--view refit follows it)\n",
                frame / o->fps, frame,
                shows == 1 ? "the picture leaves the frame" : "no part of the picture is in "
                                                              "the frame");
        w->said++;
    }
    w->last = shows;
}

/* Writes frame `frame` as asked; 0, or the exit code with the line said
 * (*pipe_closed when the reader went away). */
static int write_frame(const options *o, scm_display_list *dl, const view *v, scm_mesh *mesh,
                       unsigned char *rgba, int frame, int *pipe_closed)
{
    size_t bytes = (size_t)o->width * o->height * 4;
    scm_error err;
#if SCM_HAS_CAIRO
    scm_render_options ro = scm_render_default_options();
    ro.width = o->width;
    ro.height = o->height;
    ro.fit = 0;
    ro.margin = 0; /* the view keeps its own (view_fit_box) */
    memcpy(ro.view, v->m, sizeof v->m);
    ro.background[0] = ro.background[1] = ro.background[2] = ro.background[3] = 1;
    if (o->frames) {
        char path[4096];
        snprintf(path, sizeof path, "%s/frame-%05d.png", o->frames, frame);
        return scm_cairo_write_file(dl, SCM_FORMAT_PNG, path, &ro, &err) == SCM_OK
                   ? 0 : fail(&err);
    }
    if (!o->mesh && scm_cairo_render_rgba(dl, &ro, rgba, bytes, &err) != SCM_OK)
        return fail(&err);
#else
    (void)frame;
#endif
    if (o->mesh && raster_frame(mesh, dl, v, rgba, &err) != SCM_OK)
        return fail(&err);
    if (fwrite(rgba, 1, bytes, stdout) != bytes || fflush(stdout) != 0) {
        if (errno == EPIPE) {
            *pipe_closed = 1; /* the reader has what it wanted */
            return 0;
        }
        fprintf(stderr, "scm-play: cannot write a frame to stdout: %s\n", strerror(errno));
        return 3;
    }
    return 0;
}

int main(int argc, char **argv)
{
    options o;
    double t0, elapsed;
    int status, n_frames, frame = 0, pipe_closed = 0, opened = 0, done, drawing;
    player pl;
    event *events = NULL;
    size_t n_events = 0;
    scm_file *f = NULL;
    scm_scene *sc;
    scm_display_list *dl = NULL;
    scm_mesh *mesh = NULL;
    scm_error err;
    unsigned char *rgba = NULL;
    view v;
    watch w = {2, 0, 0, 0};
    if ((status = parse_options(argc, argv, &o, &done)) != 0 || done)
        return status;
    if (!SCM_HAS_CAIRO && o.frames) { /* refused before any work: PNG needs cairo */
        fprintf(stderr, "scm-play: --frames needs cairo (PNG), and this libscm was built "
                        "without it; --raw draws without cairo\n");
        return 1;
    }
    if (!SCM_HAS_CAIRO && !o.mesh) {
        fprintf(stderr, "scm-play: --draw cairo: this libscm was built without cairo\n");
        return 1;
    }
    if (o.mesh && o.frames) {
        fprintf(stderr, "scm-play: --draw mesh is for --raw (PNG files are cairo's)\n");
        return 2;
    }
    if (o.raw && o.mesh && !SCM_HAS_GLU) { /* a mesh's fills need GLU's tessellator */
        fprintf(stderr, "scm-play: --raw without cairo draws from the triangle mesh, whose "
                        "fills need GLU, and this libscm has neither\n");
        return 1;
    }
    drawing = o.raw || o.frames;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    ignore_broken_pipe(); /* a closed stdout is a write error, said and ended */
    if (o.raw)
        set_stdout_binary();
    if (scm_file_load(NULL, o.file, &f, &err) != SCM_OK)
        return fail(&err);
    sc = scm_file_scene(f);
    if (o.script != NULL &&
        (status = read_script("scm-play", o.script, f, &events, &n_events)) != 0)
        goto done;
    if (o.frames != NULL && (status = prepare_folder(o.frames, o.overwrite)) != 0)
        goto done;
    if (!player_open(&pl, sc, events, n_events, o.script != NULL, o.fps)) {
        fprintf(stderr, "scm-play: out of memory\n");
        status = 1;
        goto done;
    }
    opened = 1;
    if (scm_display_list_create(NULL, &dl, &err) != SCM_OK ||
        (o.mesh && o.raw && scm_mesh_create(NULL, &mesh, &err) != SCM_OK)) {
        status = fail(&err);
        goto done;
    }
    rgba = malloc((size_t)o.width * o.height * 4);
    if (rgba == NULL) {
        fprintf(stderr, "scm-play: out of memory for a %dx%d frame\n", o.width, o.height);
        status = 1;
        goto done;
    }
    open_view(&o, sc, dl, events, n_events, &v);
    n_frames = (int)ceil(o.seconds * o.fps);
    t0 = clock_now();
    for (frame = 0; frame < n_frames && !stop_signal && status == 0 && !pipe_closed;
         frame++) {
        if (o.realtime) /* wait for the frame's wall-clock time */
            sleep_until(t0 + frame / o.fps);
        if (play_frame(&pl, frame, &err) != SCM_OK) {
            status = fail(&err);
            break;
        }
        /* Every frame is drawn into the display list, so the view can say
         * when the picture leaves it, even in a check without frames. */
        if (scm_scene_render(sc, dl, &err) != SCM_OK) {
            status = fail(&err);
            break;
        }
        watch_frame(&w, &o, dl, &v, frame);
        if (drawing)
            status = write_frame(&o, dl, &v, mesh, rgba, frame, &pipe_closed);
    }
    if (status != 0)
        goto done; /* the line that said why is the last word */
    elapsed = clock_now() - t0;
    fprintf(stderr, "scm-play: %d frames in %.2f s: %.1f frames per second%s%s\n", frame,
            elapsed, elapsed > 0 ? frame / elapsed : 0.0,
            stop_signal ? " (stopped by a signal)"
            : pipe_closed ? " (the reader closed stdout)" : "",
            drawing ? "" : " (no --frames or --raw: nothing written)");
    if (w.outside > 0)
        fprintf(stderr, "scm-play: the picture was not wholly in the frame in %zu of %d "
                        "frames\n", w.outside, frame);
    if (w.refits > 0)
        fprintf(stderr, "scm-play: the view was refitted %zu times\n", w.refits);
    if (pl.n_problems > 0) {
        fprintf(stderr, "scm-play: %zu problems (events skipped, steps failed, behaviours "
                        "stopped), said above\n", pl.n_problems);
        status = 4;
    }
    if (stop_signal)
        status = 128 + (int)stop_signal;
done:
    free(rgba);
    if (opened)
        player_close(&pl);
    free(events);
    scm_mesh_destroy(mesh);
    scm_display_list_destroy(dl);
    scm_file_destroy(f);
    return status;
}
