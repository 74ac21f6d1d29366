/* scm-play: the kiosk player. Loads a scene file and runs it headless for a
 * given time at a given frame rate: clips and behaviours step every frame,
 * input comes from a script or, without one, a built-in attract mode;
 * frames go to PNG files or raw RGBA on stdout (for a video encoder). The
 * help text below is the reference; docs/play.md has examples. */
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

static int fail(const scm_error *err)
{
    fprintf(stderr, "scm-play: %s\n", err->message);
    return err->status == SCM_ERR_IO ? 3 : 1;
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
    ignore_broken_pipe(); /* a closed stdout is a write error, said and ended */
    if (raw)
        set_stdout_binary();
    if (scm_file_load(NULL, file, &f, &err) != SCM_OK)
        return fail(&err);
    sc = scm_file_scene(f);
    if (script != NULL && (status = read_script("scm-play", script, f, &events, &n_events)) != 0)
        goto done;
    if (frames != NULL && make_folder(frames) < 0) {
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
    t0 = clock_now();
    for (frame = 0; frame < n_frames && !stop_signal && status == 0 && !pipe_closed; frame++) {
        double t = frame / fps;
        if (realtime) /* wait for the frame's wall-clock time */
            sleep_until(t0 + t);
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
    elapsed = clock_now() - t0;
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
