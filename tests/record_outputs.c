/* record_outputs: prints what the library computes for every sample scene
 * given on the command line into OUT -- the loaded state, every model's
 * configuration, a tug of every tug point, two seconds of behaviours and
 * clips stepped with a dragged point, and the saved file -- every double
 * with 17 significant digits. scripts/cross runs it on each target and
 * compares the bytes with x86-64's: the floating-point contract (README,
 * Platforms) says they are the same. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm.h>
#include <scm/scm_clip.h>
#include <scm/scm_file.h>

/* Binary, so that Windows writes no CR before each LF. */
static FILE *out;

static int failed(const char *what, const scm_error *err)
{
    fprintf(out, "%s: %s %s\n", what, scm_status_name(err->status), err->message);
    fprintf(stderr, "%s: %s %s\n", what, scm_status_name(err->status), err->message);
    return 1;
}

static void print_spec(const scm_scene *sc)
{
    char spec[8192];
    scm_scene_get_spec(sc, spec, sizeof spec, NULL, NULL);
    fprintf(out, "state %s\n", spec);
}

static int print_models(const scm_scene *sc)
{
    size_t m, i;
    for (m = 0; m < scm_scene_model_count(sc); m++) {
        const scm_instance *inst = scm_scene_model_instance(sc, m);
        size_t n = scm_model_param_count(scm_instance_model(inst));
        double *q = malloc((n ? n : 1) * sizeof *q);
        scm_error err;
        if (q == NULL || scm_scene_model_eval(sc, m, q, n, &err) != SCM_OK) {
            free(q);
            return q == NULL ? 1 : failed("eval", &err);
        }
        fprintf(out, "model %s:", scm_scene_model_name(sc, m));
        for (i = 0; i < n; i++)
            fprintf(out, " %.17g", q[i]);
        fprintf(out, "\n");
        free(q);
    }
    return 0;
}

/* Each tug point dragged by an awkward offset, one call each. */
static int tug_every_point(scm_scene *sc)
{
    size_t p;
    for (p = 0; p < scm_scene_tug_point_count(sc); p++) {
        double xy[2], goal[2];
        scm_tug_report r = scm_tug_report_init();
        scm_error err;
        if (scm_scene_tug_point_position(sc, p, xy, &err) != SCM_OK)
            return failed("position", &err);
        goal[0] = xy[0] + 3.0 / 7.0 * (1 + (double)p);
        goal[1] = xy[1] - 1.0 / 3.0 * (1 + (double)p);
        if (scm_scene_tug(sc, p, goal, NULL, 0, NULL, &r, &err) != SCM_OK)
            return failed("tug", &err);
        fprintf(out, "tug %s: stop %d steps %zu zones %zu residual %.17g -> %.17g\n",
               scm_scene_tug_point_name(sc, p), (int)r.stop, r.steps, r.zones_entered,
               r.residual_before, r.residual_after);
        print_spec(sc);
    }
    return 0;
}

/* Two seconds at 60 frames a second, every clip playing, the first tug
 * point dragged round a circle. */
static int step_two_seconds(scm_scene *sc, const scm_file *f)
{
    size_t c, frame;
    scm_error err;
    double start[2] = {0, 0};
    for (c = 0; c < scm_file_clip_count(f); c++)
        if (scm_scene_play_clip(sc, scm_file_clip(f, c), NULL, NULL, scm_scene_time(sc), 1,
                                NULL, &err) != SCM_OK)
            return failed("play", &err);
    if (scm_scene_tug_point_count(sc) > 0 &&
        scm_scene_tug_point_position(sc, 0, start, &err) != SCM_OK)
        return failed("position", &err);
    for (frame = 1; frame <= 120; frame++) {
        if (scm_scene_tug_point_count(sc) > 0) {
            double a = (double)frame / 20.0, goal[2];
            goal[0] = start[0] + 2.0 * (1.0 - (double)(frame % 7) / 7.0) * (a - 3.0);
            goal[1] = start[1] + (double)(frame % 5) - 2.0;
            if (scm_scene_request_tug(sc, 0, goal, &err) != SCM_OK)
                return failed("request", &err);
        }
        if (scm_scene_step(sc, 1.0 / 60.0, &err) != SCM_OK)
            return failed("step", &err);
        if (frame % 30 == 0) {
            fprintf(out, "t %.17g ", scm_scene_time(sc));
            print_spec(sc);
        }
    }
    return print_models(sc);
}

static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/'), *backslash = strrchr(path, '\\');
    if (backslash > slash)
        slash = backslash;
    return slash ? slash + 1 : path;
}

static int to_out(void *closure, const unsigned char *data, size_t length)
{
    (void)closure;
    return fwrite(data, 1, length, out) == length ? 0 : -1;
}

int main(int argc, char **argv)
{
    int i, status = 0;
    if (argc < 3 || (out = fopen(argv[1], "wb")) == NULL) {
        fprintf(stderr, "usage: record_outputs OUT.txt SCENE.json...\n");
        return 2;
    }
    for (i = 2; i < argc; i++) {
        scm_file *f = NULL;
        scm_scene *sc;
        scm_error err;
        fprintf(out, "== %s\n", base_name(argv[i])); /* the same in any checkout */
        if (scm_file_load(NULL, argv[i], &f, &err) != SCM_OK) {
            status |= failed("load", &err);
            continue;
        }
        sc = scm_file_scene(f);
        print_spec(sc);
        status |= print_models(sc);
        status |= tug_every_point(sc);
        status |= step_two_seconds(sc, f);
        if (scm_file_write(f, to_out, NULL, &err) != SCM_OK)
            status |= failed("write", &err);
        fputc('\n', out); /* the next sample's line starts a line */
        scm_file_destroy(f);
    }
    if (fclose(out) != 0)
        status = 1;
    return status;
}
