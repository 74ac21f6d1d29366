/* scm: the command-line tool over libscm's scene files.
 *
 *   scm validate FILE
 *   scm info FILE [--json]
 *   scm eval FILE [--state SPEC] [--json]
 *   scm render FILE [--state SPEC] [--size WxH] -o OUT.png|OUT.svg|OUT.pdf
 *   scm tug FILE --point NAME --to X,Y [--state SPEC] [--steps N] [--max-iterations N]
 *           [--json] [-o OUT]
 *   scm animate FILE (--clip NAME [--no-loop] | --behaviors) --seconds S --fps F -o OUT
 *
 * Exit codes: 0 success, 1 the scene or an argument was refused (the
 * reason on stderr, one line), 2 bad usage, 3 a file could not be read or
 * written (stdout included). */
#define _XOPEN_SOURCE 700 /* getpid, realpath */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

#include <scm/scm.h>
#include <scm/scm_file.h>
#if SCM_HAS_CAIRO
#include <scm/scm_cairo.h>

#include "../memory_sink.h"
#include "child.h"
#include "os.h"
#include "view.h"
#endif

enum { EXIT_REFUSED = 1, EXIT_USAGE = 2, EXIT_IO = 3 };

typedef struct options {
    const char *command, *file, *state, *out, *point, *clip, *animate;
    int json, behaviors, width, height, steps, no_fit, loop;
    long max_iterations; /* 0: the library's default */
    double to[2], seconds, fps;
    int have_to;
} options;

static const char *const usage_text =
    "usage: scm COMMAND FILE [options]\n"
    "\n"
    "commands:\n"
    "  validate FILE                     check a scene file; exit 0 if valid\n"
    "  info FILE [--json]                factors, models, tug points, clips, behaviours\n"
    "  eval FILE [--state SPEC] [--json] every model's configuration\n"
    "  render FILE [--state SPEC] [--size WxH] [--no-fit] -o OUT.png|.svg|.pdf\n"
    "          (fitted into the view, or with --no-fit one unit a pixel)\n"
    "  tug FILE --point NAME --to X,Y [--state SPEC] [--steps N] [--max-iterations N]\n"
    "          [--json] [-o OUT] [--animate OUT [--fps F] [--size WxH]]\n"
    "          drags the point to X,Y as a mouse would: N equal moves (default 20),\n"
    "          one tug call each, every call a local optimum; more moves follow a\n"
    "          curved path more closely, and --steps 1 jumps (it may end on another\n"
    "          local optimum). --max-iterations caps each call's steps inside a\n"
    "          zone (default 500). A call that stops short says why. -o draws\n"
    "          the drag on the picture: a line from where the point was, a cross\n"
    "          at the target, a ring where it ended. --animate writes the drag as\n"
    "          an animation, a frame a move (default 15 a second), as animate does.\n"
    "  animate FILE (--clip NAME [--no-loop] | --behaviors) --seconds S --fps F\n"
    "          [--state SPEC] [--size WxH] -o OUT\n"
    "          OUT: a folder of PNG frames, an .svg (animated), or a video\n"
    "          (.mp4, .webm, .gif) when ffmpeg is installed (not on Windows);\n"
    "          any other extension is refused. The clip loops unless --no-loop\n"
    "          (then it holds its last key). One view holds every frame. At most\n"
    "          100000 frames; on failure nothing is left.\n"
    "\n"
    "SPEC: factor:symbol=weight,symbol=weight;factor2:symbol=1 (default: the\n"
    "scene's own state). Exit codes: 0 success, 1 refused (reason on stderr),\n"
    "2 bad usage, 3 a file could not be read or written (stdout included).\n";

/* A problem with the command line is one line on stderr; without one, the
 * whole usage text on stdout (--help). */
static int usage(const char *problem)
{
    if (problem == NULL) {
        fputs(usage_text, stdout);
        return 0;
    }
    fprintf(stderr, "scm: %s (scm --help lists the options)\n", problem);
    return EXIT_USAGE;
}

static int bad_value(const char *option, const char *expected, const char *got)
{
    char line[512];
    snprintf(line, sizeof line, "%s takes %s, got '%s'", option, expected, got);
    return usage(line);
}

/* A whole number in [lo, hi], the whole text. */
static int parse_count(const char *text, long lo, long hi, long *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno != 0 || v < lo || v > hi)
        return 0;
    *out = v;
    return 1;
}

/* Exactly two numbers "X,Y", the whole text (finiteness checked apart). */
static int parse_pair(const char *text, double *xy)
{
    char *end;
    xy[0] = strtod(text, &end);
    if (end == text || *end != ',')
        return 0;
    text = end + 1;
    xy[1] = strtod(text, &end);
    return end != text && *end == '\0';
}

static int refused(const scm_error *err)
{
    fprintf(stderr, "scm: %s\n", err->message);
    return err->status == SCM_ERR_IO ? EXIT_IO : EXIT_REFUSED;
}

static int parse_args(int argc, char **argv, options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->width = o->height = 512;
    o->steps = 20;
    o->loop = 1;
    if (argc < 2)
        return usage("no command");
    o->command = argv[1];
    if (strcmp(o->command, "--help") == 0 || strcmp(o->command, "-h") == 0)
        return usage(NULL) - 1;
    for (i = 2; i < argc; i++) {
        const char *a = argv[i], *next = i + 1 < argc ? argv[i + 1] : NULL;
#define NEED_VALUE                                                              \
    do {                                                                        \
        if (next == NULL) {                                                     \
            fprintf(stderr, "scm: %s needs a value\n", a);                      \
            return EXIT_USAGE;                                                  \
        }                                                                       \
        i++;                                                                    \
    } while (0)
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            return usage(NULL) - 1;
        } else if (strcmp(a, "--json") == 0) {
            o->json = 1;
        } else if (strcmp(a, "--no-fit") == 0) {
            o->no_fit = 1;
        } else if (strcmp(a, "--behaviors") == 0) {
            o->behaviors = 1;
        } else if (strcmp(a, "--no-loop") == 0) {
            o->loop = 0;
        } else if (strcmp(a, "--state") == 0) {
            NEED_VALUE;
            o->state = next;
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
            NEED_VALUE;
            o->out = next;
        } else if (strcmp(a, "--animate") == 0) {
            NEED_VALUE;
            o->animate = next;
        } else if (strcmp(a, "--point") == 0) {
            NEED_VALUE;
            o->point = next;
        } else if (strcmp(a, "--clip") == 0) {
            NEED_VALUE;
            o->clip = next;
        } else if (strcmp(a, "--size") == 0) {
            NEED_VALUE;
            if (sscanf(next, "%dx%d", &o->width, &o->height) != 2 || o->width <= 0 ||
                o->height <= 0 || o->width > 16384 || o->height > 16384)
                return usage("--size takes WxH, e.g. 640x480");
        } else if (strcmp(a, "--to") == 0) {
            NEED_VALUE;
            if (!parse_pair(next, o->to))
                return bad_value("--to", "X,Y (two numbers), e.g. 120,40", next);
            if (!isfinite(o->to[0]) || !isfinite(o->to[1]))
                return bad_value("--to", "finite numbers", next);
            o->have_to = 1;
        } else if (strcmp(a, "--steps") == 0) {
            long v;
            NEED_VALUE;
            if (!parse_count(next, 1, 100000, &v))
                return bad_value("--steps", "a whole number from 1 to 100000", next);
            o->steps = (int)v;
        } else if (strcmp(a, "--max-iterations") == 0) {
            NEED_VALUE;
            if (!parse_count(next, 1, 1000000, &o->max_iterations))
                return bad_value("--max-iterations", "a whole number from 1 to 1000000",
                                 next);
        } else if (strcmp(a, "--seconds") == 0) {
            NEED_VALUE;
            o->seconds = atof(next);
            if (!(o->seconds > 0 && o->seconds <= 3600))
                return usage("--seconds takes a duration in (0, 3600]");
        } else if (strcmp(a, "--fps") == 0) {
            NEED_VALUE;
            o->fps = atof(next);
            if (!(o->fps >= 1 && o->fps <= 240))
                return usage("--fps takes a frame rate from 1 to 240");
        } else if (a[0] == '-') {
            fprintf(stderr, "scm: unknown option %s\n", a);
            return EXIT_USAGE;
        } else if (o->file == NULL) {
            o->file = a;
        } else {
            fprintf(stderr, "scm: unexpected argument %s\n", a);
            return EXIT_USAGE;
        }
    }
    if (o->file == NULL)
        return usage("no scene file given");
    return 0;
}

static const char *mode_name(scm_param_mode m)
{
    return m == SCM_PARAM_SEMI_CONSERVATIVE ? "semi-conservative"
           : m == SCM_PARAM_NON_CONSERVATIVE ? "non-conservative"
                                              : "conservative";
}

/* json_dumps' text comes from libscm's jansson hooks (its private copy's
 * allocator is libscm's from the start), which free() cannot release. */
static void json_text_free(char *text)
{
    json_free_t release;
    json_get_alloc_funcs(NULL, &release);
    release(text);
}

static void print_json(json_t *v)
{
    char *text = json_dumps(v, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
    puts(text ? text : "null");
    json_text_free(text);
    json_decref(v);
}

/* What model m rides on: null, or {parent, frame (a name, an index when
 * unnamed, or null), point (a name or null), parent_follows}. */
static json_t *attachment(const scm_scene *sc, size_t m)
{
    scm_attach_def d = scm_attach_default_def();
    size_t parent;
    const scm_graphic *g;
    json_t *frame = json_null(), *point = json_null();
    scm_scene_model_parent(sc, m, &parent, &d, NULL);
    if (parent == SCM_SCENE_NONE)
        return json_null();
    g = scm_scene_model_graphic(sc, parent);
    if (d.tug_point != SCM_SCENE_NONE)
        point = json_string(scm_graphic_tug_point_name(g, d.tug_point));
    else if (g == NULL || d.frame == 0)
        frame = json_string("root");
    else if (scm_graphic_frame_name(g, d.frame) != NULL)
        frame = json_string(scm_graphic_frame_name(g, d.frame));
    else
        frame = json_integer((json_int_t)d.frame);
    return json_pack("{s:s,s:o,s:o,s:b}", "parent", scm_scene_model_name(sc, parent), "frame",
                     frame, "point", point, "parent_follows", d.parent_follows);
}

/* The scene's behaviours: each one's entry of the document, "name" null
 * when it has none. The library keeps no kind or target of a behaviour
 * that a caller can read, so they come from the file itself, read again;
 * a file that no longer has the behaviours it was loaded with changed
 * under the tool (NULL, said). */
static json_t *behaviors_json(const scm_file *f, const char *path)
{
    size_t i, n = scm_scene_behavior_count(scm_file_scene(f));
    json_error_t jerr;
    json_t *doc = json_load_file(path, JSON_REJECT_DUPLICATES, &jerr), *list = NULL;
    json_t *entries = json_object_get(doc, "behaviors");
    if (n == 0 && entries == NULL) {
        json_decref(doc);
        return json_array();
    }
    if (!json_is_array(entries) || json_array_size(entries) != n) {
        fprintf(stderr, "scm: %s changed while it was read (its behaviours are not the ones "
                        "it was loaded with)\n", path);
        json_decref(doc);
        return NULL;
    }
    list = json_array();
    for (i = 0; i < n; i++) {
        json_t *entry = json_deep_copy(json_array_get(entries, i));
        const char *name = scm_file_behavior_name(f, i);
        json_object_set_new(entry, "name", name ? json_string(name) : json_null());
        json_array_append_new(list, entry);
    }
    json_decref(doc);
    return list;
}

/* A member of a behaviour's entry as text: a string as it is, a number
 * or a list of numbers ([x, y]) with %g. */
static void print_member(const json_t *entry, const char *key)
{
    const json_t *v = json_object_get(entry, key);
    size_t i;
    if (json_is_string(v)) {
        printf("%s", json_string_value(v));
    } else if (json_is_array(v)) {
        for (i = 0; i < json_array_size(v); i++)
            printf("%s%g", i ? ", " : "[", json_number_value(json_array_get(v, i)));
        printf("]");
    } else {
        printf("%g", json_number_value(v));
    }
}

/* "behaviour swing: mass_spring on tug point feet, anchor hang": what it
 * is and what it drives (the other fields are the file's, in --json). */
static void print_behavior(const json_t *b, size_t i)
{
    const char *kind = json_string_value(json_object_get(b, "kind"));
    if (json_is_string(json_object_get(b, "name")))
        printf("behaviour %s: %s", json_string_value(json_object_get(b, "name")), kind);
    else
        printf("behaviour #%zu: %s", i, kind);
    if (strcmp(kind, "oscillator") == 0) {
        printf(" on factor ");
        print_member(b, "factor");
        printf(", period %g s", json_object_get(b, "period")
                                    ? json_number_value(json_object_get(b, "period"))
                                    : scm_oscillator_default_def().period);
    } else if (strcmp(kind, "mass_spring") == 0) {
        printf(" on tug point ");
        print_member(b, "tug_point");
        printf(", anchor ");
        if (json_object_get(b, "anchor"))
            print_member(b, "anchor");
        else
            printf("where the mass starts");
    } else {
        printf(" of model ");
        print_member(b, "model");
        printf(", factor ");
        print_member(b, "factor");
        printf("%s", json_is_true(json_object_get(b, "ballistic")) ? ", ballistic" : "");
    }
    printf("\n");
}

static int info(scm_file *f, const options *o)
{
    scm_scene *sc = scm_file_scene(f);
    size_t i, j, k, n_models = scm_scene_model_count(sc);
    size_t *order = calloc(n_models + 1, sizeof *order);
    json_t *behaviors = behaviors_json(f, o->file);
    json_t *doc = json_pack("{s:[],s:[],s:[],s:[],s:[]}", "factors", "models", "draw_order",
                            "tug_points", "clips");
    if (behaviors == NULL) {
        free(order);
        json_decref(doc);
        return EXIT_IO;
    }
    json_object_set_new(doc, "behaviors", behaviors);
    for (i = 0; i < scm_scene_factor_count(sc); i++) {
        scm_complex *c = scm_scene_factor_complex(sc, i);
        json_t *syms = json_array(), *simps = json_array();
        for (j = 0; j < scm_complex_symbol_count(c); j++)
            json_array_append_new(syms, json_string(scm_complex_symbol_name(c, j)));
        for (j = 0; j < scm_complex_simplex_count(c); j++) {
            size_t n;
            const size_t *s = scm_complex_simplex_symbols(c, j, &n);
            json_t *simplex = json_array();
            for (k = 0; k < n; k++)
                json_array_append_new(simplex, json_string(scm_complex_symbol_name(c, s[k])));
            json_array_append_new(simps, simplex);
        }
        json_array_append_new(json_object_get(doc, "factors"),
                              json_pack("{s:s,s:o,s:o}", "name", scm_scene_factor_name(sc, i),
                                        "symbols", syms, "simplices", simps));
    }
    for (i = 0; i < scm_scene_model_count(sc); i++) {
        const scm_model *m = scm_instance_model(scm_scene_model_instance(sc, i));
        scm_space *sp = scm_model_space(m);
        json_t *factors = json_array(), *params = json_array(), *modes = json_array();
        for (j = 0; j < scm_space_factor_count(sp); j++)
            json_array_append_new(factors, json_string(scm_space_factor_name(sp, j)));
        for (j = 0; j < scm_model_param_count(m); j++) {
            json_array_append_new(params, json_string(scm_model_param_name(m, j)));
            json_array_append_new(modes, json_string(mode_name(scm_model_param_mode(m, j))));
        }
        json_array_append_new(json_object_get(doc, "models"),
                              json_pack("{s:s,s:o,s:o,s:o,s:o}", "name",
                                        scm_scene_model_name(sc, i), "factors", factors,
                                        "parameters", params, "modes", modes, "attach",
                                        attachment(sc, i)));
    }
    if (order != NULL && scm_scene_draw_order(sc, order, n_models, NULL) == SCM_OK)
        for (i = 0; i < n_models; i++)
            json_array_append_new(json_object_get(doc, "draw_order"),
                                  json_string(scm_scene_model_name(sc, order[i])));
    free(order);
    for (i = 0; i < scm_scene_tug_point_count(sc); i++) {
        size_t m = 0;
        scm_scene_tug_point_model(sc, i, &m, NULL);
        json_array_append_new(json_object_get(doc, "tug_points"),
                              json_pack("{s:s,s:s}", "name", scm_scene_tug_point_name(sc, i),
                                        "model", scm_scene_model_name(sc, m)));
    }
    for (i = 0; i < scm_file_clip_count(f); i++)
        json_array_append_new(json_object_get(doc, "clips"),
                              json_pack("{s:s,s:f}", "name", scm_file_clip_name(f, i),
                                        "duration", scm_clip_duration(scm_file_clip(f, i))));
    if (o->json) {
        print_json(doc);
        return 0;
    }
    for (i = 0; i < json_array_size(json_object_get(doc, "factors")); i++) {
        json_t *fa = json_array_get(json_object_get(doc, "factors"), i);
        char *s = json_dumps(json_object_get(fa, "simplices"), JSON_COMPACT);
        printf("factor %s: %zu symbols, simplices %s\n",
               json_string_value(json_object_get(fa, "name")),
               json_array_size(json_object_get(fa, "symbols")), s);
        json_text_free(s);
    }
    for (i = 0; i < scm_scene_model_count(sc); i++) {
        json_t *mo = json_array_get(json_object_get(doc, "models"), i);
        char *fs = json_dumps(json_object_get(mo, "factors"), JSON_COMPACT);
        printf("model %s over %s:", json_string_value(json_object_get(mo, "name")), fs);
        for (j = 0; j < json_array_size(json_object_get(mo, "parameters")); j++) {
            const char *mode = json_string_value(json_array_get(json_object_get(mo, "modes"), j));
            printf(" %s%s%s%s", json_string_value(json_array_get(json_object_get(mo, "parameters"), j)),
                   strcmp(mode, "conservative") ? " (" : "",
                   strcmp(mode, "conservative") ? mode : "",
                   strcmp(mode, "conservative") ? ")" : "");
        }
        printf("\n");
        json_text_free(fs);
    }
    for (i = 0; i < scm_scene_model_count(sc); i++) {
        json_t *a = json_object_get(json_array_get(json_object_get(doc, "models"), i),
                                    "attach");
        json_t *point = json_object_get(a, "point"), *frame = json_object_get(a, "frame");
        if (json_is_null(a))
            continue;
        printf("model %s rides on %s, %s ", scm_scene_model_name(sc, i),
               json_string_value(json_object_get(a, "parent")),
               json_is_string(point) ? "point" : "frame");
        if (json_is_string(point) || json_is_string(frame))
            printf("%s", json_string_value(json_is_string(point) ? point : frame));
        else
            printf("%lld", (long long)json_integer_value(frame));
        printf("%s\n", json_is_true(json_object_get(a, "parent_follows"))
                           ? "" : " (the parent does not follow)");
    }
    if (json_array_size(json_object_get(doc, "draw_order")) > 0) {
        printf("draw order:");
        for (i = 0; i < json_array_size(json_object_get(doc, "draw_order")); i++)
            printf(" %s", json_string_value(json_array_get(json_object_get(doc, "draw_order"),
                                                           i)));
        printf("\n");
    }
    for (i = 0; i < scm_scene_tug_point_count(sc); i++) {
        json_t *p = json_array_get(json_object_get(doc, "tug_points"), i);
        printf("tug point %s on %s\n", json_string_value(json_object_get(p, "name")),
               json_string_value(json_object_get(p, "model")));
    }
    for (i = 0; i < scm_file_clip_count(f); i++)
        printf("clip %s: %g s\n", scm_file_clip_name(f, i),
               scm_clip_duration(scm_file_clip(f, i)));
    for (i = 0; i < json_array_size(behaviors); i++)
        print_behavior(json_array_get(behaviors, i), i);
    json_decref(doc);
    return 0;
}

/* "(a, b)": a vertex by its symbols. */
static void vertex_name(const scm_space *sp, size_t vertex, char *out, size_t size)
{
    size_t sym[SCM_MAX_FACTORS], k = scm_space_factor_count(sp), i, at = 0;
    scm_space_vertex_symbols(sp, vertex, sym, k, NULL);
    for (i = 0; i < k && at < size; i++)
        at += (size_t)snprintf(out + at, size - at, "%s%s", i ? ", " : "(",
                               scm_complex_symbol_name(scm_space_factor(sp, i), sym[i]));
    if (at < size)
        snprintf(out + at, size - at, ")");
}

/* Warns, once, when a zone's non-conservative differences for parameter p
 * of model m are not antisymmetric: there even a move of length 0 adds
 * lambda^T dx lambda, and a path's total depends on how finely it is cut
 * (docs/format.md). Returns 1 when it warned. */
static int warn_zone(const scm_scene *sc, size_t m, size_t p, size_t zone)
{
    const scm_model *model = scm_instance_model(scm_scene_model_instance(sc, m));
    const scm_space *sp = scm_model_space(model);
    size_t n = scm_space_zone_corner_count(sp, zone), a, b, worst_a = 0, worst_b = 0;
    double *dx = calloc(n * n + 1, sizeof *dx), worst = 0, scale = 0;
    size_t *corners = calloc(n + 1, sizeof *corners);
    int warned = 0;
    if (dx != NULL && corners != NULL &&
        scm_model_get_zone_differences(model, p, zone, dx, n * n, NULL, NULL) == SCM_OK &&
        scm_space_zone_corners(sp, zone, corners, n, NULL) == SCM_OK) {
        for (a = 0; a < n * n; a++)
            scale = fmax(scale, fabs(dx[a]));
        for (a = 0; a < n; a++)
            for (b = a + 1; b < n; b++)
                if (fabs(dx[a * n + b] + dx[b * n + a]) > worst) {
                    worst = fabs(dx[a * n + b] + dx[b * n + a]);
                    worst_a = a;
                    worst_b = b;
                }
        warned = worst > 1e-12 * scale;
    }
    if (warned) {
        char va[256], vb[256];
        vertex_name(sp, corners[worst_a], va, sizeof va);
        vertex_name(sp, corners[worst_b], vb, sizeof vb);
        fprintf(stderr, "scm: warning: model '%s', parameter '%s': the differences of the zone "
                "with corners %s and %s are not antisymmetric (dx + dx' = %g there): every "
                "move adds their symmetric part, even a move of length 0\n",
                scm_scene_model_name(sc, m), scm_model_param_name(model, p), va, vb,
                dx[worst_a * n + worst_b] + dx[worst_b * n + worst_a]);
    }
    free(dx);
    free(corners);
    return warned;
}

/* Every zone's non-conservative differences, through warn_zone. Returns
 * how many warnings it gave. */
static int warn_symmetric_differences(const scm_scene *sc)
{
    size_t m, p, z;
    int warnings = 0;
    for (m = 0; m < scm_scene_model_count(sc); m++) {
        const scm_model *model = scm_instance_model(scm_scene_model_instance(sc, m));
        for (p = 0; p < scm_model_param_count(model); p++) {
            size_t count = 0, *zones;
            if (scm_model_param_mode(model, p) != SCM_PARAM_NON_CONSERVATIVE ||
                scm_model_data_zones(model, p, NULL, 0, &count, NULL) != SCM_OK || count == 0 ||
                (zones = calloc(count, sizeof *zones)) == NULL)
                continue;
            scm_model_data_zones(model, p, zones, count, &count, NULL);
            for (z = 0; z < count; z++)
                warnings += warn_zone(sc, m, p, zones[z]);
            free(zones);
        }
    }
    return warnings;
}

static int eval_models(scm_file *f, const options *o)
{
    scm_scene *sc = scm_file_scene(f);
    json_t *models = json_object();
    size_t i, j;
    for (i = 0; i < scm_scene_model_count(sc); i++) {
        const scm_model *m = scm_instance_model(scm_scene_model_instance(sc, i));
        size_t P = scm_model_param_count(m);
        double *x = calloc(P ? P : 1, sizeof *x);
        json_t *params = json_object();
        scm_scene_model_eval(sc, i, x, P, NULL);
        for (j = 0; j < P; j++) {
            json_object_set_new(params, scm_model_param_name(m, j), json_real(x[j]));
            if (!o->json)
                printf("%s.%s = %.17g\n", scm_scene_model_name(sc, i),
                       scm_model_param_name(m, j), x[j]);
        }
        json_object_set_new(models, scm_scene_model_name(sc, i), params);
        free(x);
    }
    if (o->json)
        print_json(json_pack("{s:o}", "models", models));
    else
        json_decref(models);
    return 0;
}

static const char *extension(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : "";
}

/* Whether path names a picture render_to writes (.png, .svg, .pdf); tug
 * asks it in every build, to refuse a bad -o before --animate writes. */
static int is_picture_name(const char *path)
{
    const char *ext = extension(path);
    return strcmp(ext, "png") == 0 || strcmp(ext, "svg") == 0 || strcmp(ext, "pdf") == 0;
}

#if SCM_HAS_CAIRO
/* A path of constants into g: n points, stroked (or filled) in rgba. */
static scm_status add_marker(scm_graphic *g, const scm_path_op *ops, size_t n_ops,
                             const double *xy, size_t n, const double rgba[4], double width,
                             int fill, scm_error *err)
{
    scm_binding pts[32];
    scm_path_def d = scm_path_def_init();
    size_t i;
    for (i = 0; i < 2 * n && i < 32; i++)
        pts[i] = scm_const(xy[i]);
    d.n_ops = n_ops;
    d.ops = ops;
    d.n_points = n;
    d.points = pts;
    d.fill = fill;
    d.stroke = !fill;
    d.stroke_width = scm_const(width);
    d.cap = SCM_CAP_ROUND;
    d.join = SCM_JOIN_ROUND;
    for (i = 0; i < 4; i++)
        d.fill_rgba[i] = d.stroke_rgba[i] = scm_const(rgba[i]);
    return scm_graphic_add_path(g, &d, NULL, err);
}

/* What a drag did, drawn over the picture: a grey line from where the
 * point was to the target, a red cross at the target, a blue ring where
 * the point is now; size s in picture units. */
static scm_status drag_markers(const double from[2], const double to[2], const double at[2],
                               double s, scm_display_list *out, scm_error *err)
{
    static const scm_path_op line[] = {SCM_PATH_MOVE, SCM_PATH_LINE};
    static const scm_path_op ring[] = {SCM_PATH_MOVE, SCM_PATH_CURVE, SCM_PATH_CURVE,
                                       SCM_PATH_CURVE, SCM_PATH_CURVE, SCM_PATH_CLOSE};
    const double grey[4] = {0.5, 0.5, 0.5, 0.8}, red[4] = {0.85, 0.1, 0.1, 1},
                 blue[4] = {0.1, 0.3, 0.9, 1}, k = 0.5523 * s / 2, r = s / 2;
    const double drag[4] = {from[0], from[1], to[0], to[1]};
    const double c1[4] = {to[0] - s / 2, to[1] - s / 2, to[0] + s / 2, to[1] + s / 2};
    const double c2[4] = {to[0] - s / 2, to[1] + s / 2, to[0] + s / 2, to[1] - s / 2};
    const double o[26] = {at[0] + r, at[1],
                          at[0] + r, at[1] + k, at[0] + k, at[1] + r, at[0], at[1] + r,
                          at[0] - k, at[1] + r, at[0] - r, at[1] + k, at[0] - r, at[1],
                          at[0] - r, at[1] - k, at[0] - k, at[1] - r, at[0], at[1] - r,
                          at[0] + k, at[1] - r, at[0] + r, at[1] - k, at[0] + r, at[1]};
    scm_graphic *g = NULL;
    scm_status st = scm_graphic_create(NULL, 0, &g, err);
    if (st == SCM_OK)
        st = add_marker(g, line, 2, drag, 2, grey, s / 10, 0, err);
    if (st == SCM_OK)
        st = add_marker(g, line, 2, c1, 2, red, s / 6, 0, err);
    if (st == SCM_OK)
        st = add_marker(g, line, 2, c2, 2, red, s / 6, 0, err);
    if (st == SCM_OK)
        st = add_marker(g, ring, 6, o, 13, blue, s / 6, 0, err);
    if (st == SCM_OK)
        st = scm_graphic_render(g, NULL, 0, NULL, 0, out, err);
    scm_graphic_destroy(g);
    return st;
}
#endif

/* Renders the scene to out (.png, .svg or .pdf), with overlay drawn over it
 * when not NULL. */
static int render_to(scm_scene *sc, const char *out, const options *o,
                     const scm_display_list *overlay)
{
#if SCM_HAS_CAIRO
    scm_display_list *dl = NULL;
    scm_render_options ro = scm_render_default_options();
    scm_image_format format;
    scm_error err;
    const char *ext = extension(out);
    int status = 0;
    if (strcmp(ext, "png") == 0)
        format = SCM_FORMAT_PNG;
    else if (strcmp(ext, "svg") == 0)
        format = SCM_FORMAT_SVG;
    else if (strcmp(ext, "pdf") == 0)
        format = SCM_FORMAT_PDF;
    else
        return usage("-o takes a .png, .svg or .pdf file");
    ro.width = o->width;
    ro.height = o->height;
    ro.margin = 0.05 * (o->width < o->height ? o->width : o->height);
    ro.fit = !o->no_fit; /* --no-fit: one unit a pixel, as drawn */
    ro.background[0] = ro.background[1] = ro.background[2] = ro.background[3] = 1;
    if (scm_display_list_create(NULL, &dl, &err) != SCM_OK ||
        scm_scene_render(sc, dl, &err) != SCM_OK ||
        (overlay != NULL && scm_display_list_append(dl, overlay, NULL, &err) != SCM_OK) ||
        scm_cairo_write_file(dl, format, out, &ro, &err) != SCM_OK)
        status = refused(&err);
    scm_display_list_destroy(dl);
    return status;
#else
    (void)sc;
    (void)out;
    (void)o;
    (void)overlay;
    fprintf(stderr, "scm: this libscm was built without cairo: cannot render\n");
    return EXIT_REFUSED;
#endif
}

static json_t *state_json(const scm_scene *sc)
{
    json_t *state = json_object();
    size_t f, j;
    for (f = 0; f < scm_scene_factor_count(sc); f++) {
        scm_complex *c = scm_scene_factor_complex(sc, f);
        size_t simplex, n = scm_complex_symbol_count(c), size;
        double *w = calloc(n, sizeof *w);
        const size_t *syms;
        json_t *simplex_names = json_array(), *weights = json_object();
        scm_scene_get_factor(sc, f, &simplex, w, n, NULL);
        syms = scm_complex_simplex_symbols(c, simplex, &size);
        for (j = 0; j < size; j++) {
            json_array_append_new(simplex_names,
                                  json_string(scm_complex_symbol_name(c, syms[j])));
            json_object_set_new(weights, scm_complex_symbol_name(c, syms[j]),
                                json_real(w[syms[j]]));
        }
        json_object_set_new(state, scm_scene_factor_name(sc, f),
                            json_pack("{s:o,s:o}", "simplex", simplex_names, "weights",
                                      weights));
        free(w);
    }
    return state;
}

static const char *stop_name(scm_tug_stop stop)
{
    switch (stop) {
    case SCM_TUG_CONVERGED:
        return "converged";
    case SCM_TUG_STALLED:
        return "stalled";
    case SCM_TUG_ITERATION_LIMIT:
        return "iteration_limit";
    }
    return "unknown";
}

/* The drag: o->steps equal moves from where the point is to --to, one tug
 * call each; the totals over the calls and the last call's stop. */
/* What the moves of a drag did, summed. */
typedef struct drag_totals {
    size_t steps, zones, restarts;
} drag_totals;

/* Drags the point from `from` to o->to as a mouse would: o->steps equal
 * moves, one tug call each, calling each(closure, scene, move) before the
 * first and after every move (each may be NULL). 0 or an exit status. */
static int drag(scm_scene *sc, size_t point, const double from[2], const options *o,
                const scm_tug_options *opts, scm_tug_report *rep, drag_totals *t,
                int (*each)(void *, const scm_scene *, int), void *closure)
{
    scm_error err;
    int i, status = each ? each(closure, sc, 0) : 0;
    for (i = 1; i <= o->steps && status == 0; i++) {
        double goal[2];
        goal[0] = from[0] + (o->to[0] - from[0]) * i / o->steps;
        goal[1] = from[1] + (o->to[1] - from[1]) * i / o->steps;
        if (!isfinite(goal[0]) || !isfinite(goal[1])) {
            fprintf(stderr, "scm: --to %g,%g is too far from the point at %g,%g: the drag's "
                    "moves overflow\n", o->to[0], o->to[1], from[0], from[1]);
            return EXIT_REFUSED;
        }
        if (scm_scene_tug(sc, point, goal, NULL, 0, opts, rep, &err) != SCM_OK)
            return refused(&err);
        t->steps += rep->steps;
        t->zones += rep->zones_entered;
        t->restarts += rep->restarts;
        if (each)
            status = each(closure, sc, i);
    }
    return status;
}

static int tug_animation(scm_file *f, size_t point, const double from[2], const options *o,
                         const scm_tug_options *opts, scm_tug_report *rep, drag_totals *t);

static int tug(scm_file *f, const options *o)
{
    scm_scene *sc = scm_file_scene(f);
    size_t point;
    double from[2], at[2];
    scm_tug_options opts = scm_tug_default_options();
    scm_tug_report rep = scm_tug_report_init();
    drag_totals totals = {0, 0, 0};
    scm_error err;
    char spec[4096];
    int status;
    if (o->point == NULL || !o->have_to)
        return usage("tug needs --point NAME and --to X,Y");
    if (o->out != NULL && !is_picture_name(o->out)) /* refused before --animate writes */
        return usage("-o takes a .png, .svg or .pdf file");
    if (o->max_iterations > 0)
        opts.max_iterations = (size_t)o->max_iterations;
    if (scm_scene_tug_point_index(sc, o->point, &point, &err) != SCM_OK ||
        scm_scene_tug_point_position(sc, point, from, &err) != SCM_OK)
        return refused(&err);
    if (o->animate != NULL) /* the same drag, drawn: moves the scene as the drag does */
        status = tug_animation(f, point, from, o, &opts, &rep, &totals);
    else
        status = drag(sc, point, from, o, &opts, &rep, &totals, NULL, NULL);
    if (status != 0)
        return status;
    scm_scene_tug_point_position(sc, point, at, NULL);
    if (o->json) {
        print_json(json_pack("{s:o,s:[f,f],s:f,s:s,s:I,s:I,s:I,s:f,s:i}", "state",
                             state_json(sc), "point", at[0], at[1], "residual",
                             rep.residual_after, "stop", stop_name(rep.stop), "steps",
                             (json_int_t)totals.steps, "zones_entered",
                             (json_int_t)totals.zones, "restarts",
                             (json_int_t)totals.restarts, "stationarity",
                             rep.stationarity, "moves", o->steps));
    } else {
        scm_scene_get_spec(sc, spec, sizeof spec, NULL, NULL);
        printf("%s\nresidual %.3g (point at %.6g, %.6g)\n", spec, rep.residual_after, at[0],
               at[1]);
        if (rep.stop == SCM_TUG_STALLED)
            printf("stopped short: a local optimum, no move brings the point closer\n");
        else if (rep.stop == SCM_TUG_ITERATION_LIMIT)
            printf("stopped short: the last move hit the iteration limit (raise "
                   "--max-iterations or --steps)\n");
    }
    if (o->out == NULL)
        return 0;
#if SCM_HAS_CAIRO
    {
        /* The picture shows the drag: where the point was, the target and
         * where it is, the view fitted to all of it. */
        scm_display_list *marks = NULL, *now = NULL;
        double box[4], size = 10;
        int status;
        if (scm_display_list_create(NULL, &now, &err) == SCM_OK &&
            scm_scene_render(sc, now, NULL) == SCM_OK &&
            scm_display_list_bounds(now, box, NULL) == SCM_OK) { /* with start and target */
            const double start[4] = {from[0], from[1], from[0], from[1]};
            const double target[4] = {o->to[0], o->to[1], o->to[0], o->to[1]};
            int any = 1;
            join_box(box, start, &any);
            join_box(box, target, &any);
            size = 0.03 * hypot(box[2] - box[0], box[3] - box[1]);
        }
        scm_display_list_destroy(now);
        if (!(size > 0))
            size = 10;
        if (scm_display_list_create(NULL, &marks, &err) != SCM_OK ||
            drag_markers(from, o->to, at, size, marks, &err) != SCM_OK) {
            scm_display_list_destroy(marks);
            return refused(&err);
        }
        status = render_to(sc, o->out, o, marks);
        scm_display_list_destroy(marks);
        return status;
    }
#else
    return render_to(sc, o->out, o, NULL);
#endif
}

#if SCM_HAS_CAIRO
/* Animated SVG: each frame's SVG (its ids made unique) shown for 1/fps s. */
static void write_frame_svg(FILE *out, const char *svg, int frame, double fps, int frames)
{
    const char *body = strstr(svg, "<svg"), *p;
    if (body == NULL)
        return;
    fprintf(out, "<g visibility=\"hidden\">\n<set attributeName=\"visibility\" to=\"visible\" "
                 "begin=\"%gs;all.end+%gs\" dur=\"%gs\"/>\n",
            frame / fps, frame / fps, 1 / fps);
    (void)frames;
    for (p = body; *p; p++) { /* ids and references get the frame's prefix */
        if (strncmp(p, "id=\"", 4) == 0) {
            fprintf(out, "id=\"f%d-", frame);
            p += 3;
        } else if (strncmp(p, "#", 1) == 0 && p > body && (p[-1] == '(' || p[-1] == '"')) {
            fprintf(out, "#f%d-", frame);
        } else if (strncmp(p, "<?xml", 5) == 0) {
            p = strstr(p, "?>") ? strstr(p, "?>") + 1 : p;
        } else {
            fputc(*p, out);
        }
    }
    fprintf(out, "</g>\n");
}
#endif

#if SCM_HAS_CAIRO
/* More frames than this is a mistake (--fps 1e9), not an animation. */
#define MAX_FRAMES 100000

/* The clip animate plays (if any), started on f's scene, which is at the
 * --state already. */
static scm_status start_animation(scm_file *f, const options *o, scm_error *err)
{
    scm_scene *sc = scm_file_scene(f);
    size_t c;
    scm_status st = SCM_OK;
    if (o->clip)
        st = scm_file_clip_index(f, o->clip, &c, err);
    if (st == SCM_OK && o->clip)
        st = scm_scene_play_clip(sc, scm_file_clip(f, c), NULL, NULL, scm_scene_time(sc),
                                 o->loop, NULL, err);
    return st;
}

/* The box every frame covers: the animation run once on a fresh copy of
 * the file, so the view holds it all (a walker leaves the first frame). */
static scm_status animation_box(const options *o, int frames, double box[4], scm_error *err)
{
    scm_file *copy = NULL;
    scm_display_list *dl = NULL;
    scm_status st = scm_file_load(NULL, o->file, &copy, err);
    int i, any = 0;
    if (st == SCM_OK && o->state != NULL) /* as main set the file's own */
        st = scm_scene_set_spec(scm_file_scene(copy), o->state, err);
    if (st == SCM_OK)
        st = start_animation(copy, o, err);
    if (st == SCM_OK)
        st = scm_display_list_create(NULL, &dl, err);
    for (i = 0; i < frames && st == SCM_OK; i++) {
        double b[4];
        if (i > 0)
            st = scm_scene_step(scm_file_scene(copy), 1.0 / o->fps, err);
        if (st == SCM_OK)
            st = scm_scene_render(scm_file_scene(copy), dl, err);
        if (st != SCM_OK || scm_display_list_bounds(dl, b, NULL) != SCM_OK)
            continue;
        join_box(box, b, &any);
    }
    if (st == SCM_OK && !any)
        box[0] = box[1] = 0, box[2] = box[3] = 1;
    scm_display_list_destroy(dl);
    scm_file_destroy(copy);
    return st;
}

/* Removes what a failed animation wrote: the frames, and the folder when
 * animate made it. */
static void remove_frames(const char *folder, int frames, int made_folder)
{
    int i;
    for (i = 0; i < frames; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/frame-%05d.png", folder, i);
        remove(path);
    }
    if (made_folder)
        rmdir(folder);
}
#endif

#if SCM_HAS_CAIRO
/* Where an animation's frames go: a folder of PNGs, an animated SVG
 * (written beside OUT, renamed over it when complete) or a video through
 * ffmpeg. */
typedef struct sink {
    const char *out;
    scm_render_options ro;
    double fps;
    int folder, made_folder, written;
    char target[4200]; /* out, or the file a link at out points to */
    char temp[4300];   /* beside target, renamed over it; "" to write in place */
    long mode;         /* the target's permissions, kept; -1: a new file */
    FILE *svg;
    child video;       /* ffmpeg, writing temp (or target) */
    unsigned char *rgba;
} sink;

/* Where an atomic write of out lands, as scm_cairo_write_file does it:
 * out, or the file a link at out points to (the link stays); whether that
 * is not a regular file (a device, a FIFO), which is written in place,
 * without a temporary beside it; and its permissions (-1: none yet). 0, or
 * an exit status (said). */
static int output_target(const char *out, char *target, size_t size, int *in_place,
                         long *mode)
{
    struct stat info;
    char *real = NULL;
    int n, exists = stat(out, &info) == 0;
    *in_place = exists && !S_ISREG(info.st_mode);
    *mode = exists ? (long)(info.st_mode & 07777) : -1;
#if !defined(_WIN32)
    if (exists && S_ISREG(info.st_mode))
        real = realpath(out, NULL);
#endif
    n = snprintf(target, size, "%s", real ? real : out);
    free(real);
    if (n < 0 || (size_t)n >= size) {
        fprintf(stderr, "scm: the name %s is too long\n", out);
        return EXIT_USAGE;
    }
    return 0;
}

/* k->temp: beside k->target, ending as it does ("dir/walk.mp4" gives
 * "dir/walk.tmp-PID.mp4": ffmpeg takes the format from the extension);
 * empty when the target is written in place. */
static void temp_name(sink *k, int in_place)
{
    const char *slash = strrchr(k->target, '/'), *dot = strrchr(k->target, '.');
    if (dot == NULL || (slash != NULL && dot < slash))
        dot = k->target + strlen(k->target);
    k->temp[0] = '\0';
    if (!in_place)
        snprintf(k->temp, sizeof k->temp, "%.*s.tmp-%ld%s", (int)(dot - k->target),
                 k->target, (long)getpid(), dot);
}

/* The finished file in place: the temporary renamed over the target, or
 * (status not 0) removed. Returns the final status. */
static int replace_target(const sink *k, int status)
{
    if (k->temp[0] == '\0')
        return status;
#if !defined(_WIN32)
    if (status == 0 && k->mode >= 0)
        (void)chmod(k->temp, (mode_t)k->mode); /* the file keeps its permissions */
#endif
    if (status == 0 && rename(k->temp, k->target) != 0) {
        fprintf(stderr, "scm: cannot replace %s: %s\n", k->out, strerror(errno));
        status = EXIT_IO;
    }
    if (status != 0)
        remove(k->temp);
    return status;
}

/* Starts ffmpeg reading raw RGBA frames of ro's size on its standard
 * input and encoding them into k->temp (renamed over the target when
 * complete) or the target itself. ffmpeg gets an argument vector, never a
 * shell command: the output name reaches it as it was typed, behind
 * "file:" so that no name is read as an option ("-x.mp4") or another
 * protocol ("pipe:x.mp4"). 0, or an exit status (said). */
static int video_open(sink *k, const char *out, const scm_render_options *ro, double fps)
{
    char size[64], rate[64], file[4400];
    char *argv[] = {"ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgba",
                    "-s", size, "-r", rate, "-i", "pipe:0", "-pix_fmt", "yuv420p", file, NULL};
    int rc;
    snprintf(size, sizeof size, "%dx%d", ro->width, ro->height);
    snprintf(rate, sizeof rate, "%.17g", fps);
    snprintf(file, sizeof file, "file:%s", k->temp[0] ? k->temp : k->target);
    k->rgba = malloc((size_t)ro->width * ro->height * 4);
    if (k->rgba == NULL) {
        fprintf(stderr, "scm: no memory for a %dx%d frame\n", ro->width, ro->height);
        return EXIT_REFUSED;
    }
    rc = child_start(argv, &k->video);
    if (rc == ENOENT) {
        fprintf(stderr, "scm: writing %s needs ffmpeg, which is not installed (write a "
                        "folder of PNG frames or an .svg instead)\n", out);
        return EXIT_REFUSED;
    }
    if (rc == ENOSYS) {
        fprintf(stderr, "scm: cannot write %s: video output is not supported on Windows "
                        "(write a folder of PNG frames or an .svg instead)\n", out);
        return EXIT_REFUSED;
    }
    if (rc != 0) {
        fprintf(stderr, "scm: cannot start ffmpeg for %s: %s (write a folder of PNG frames "
                        "or an .svg instead)\n", out, strerror(rc));
        return EXIT_IO;
    }
    return 0;
}

/* Ends ffmpeg's input and waits for it; on success (status 0 and ffmpeg's
 * own) the video replaces out, otherwise what ffmpeg wrote is removed.
 * Returns the final status. */
static int video_close(sink *k, int status)
{
    int flushed = fflush(k->video.in) == 0, code;
    if (!flushed && status == 0) {
        fprintf(stderr, "scm: writing frames to ffmpeg for %s failed: %s\n", k->out,
                strerror(errno));
        status = EXIT_IO;
    }
    code = child_finish(&k->video);
    if (code != 0 && status == 0) {
        fprintf(stderr, "scm: ffmpeg failed writing %s (%s %d)\n", k->out,
                code > 255 ? "signal" : "exit status", code > 255 ? code - 256 : code);
        status = EXIT_IO;
    }
    return status;
}

/* Whether an animation's OUT names a folder: no extension in its last
 * part. */
static int folder_name(const char *out)
{
    return strchr(out, '.') == NULL || strrchr(out, '/') > strrchr(out, '.');
}

/* OUT is a folder, an .svg or a video ffmpeg takes the format of from
 * the extension; anything else is refused before a frame is drawn (ffmpeg
 * would fail only at the end, naming the temporary). 0 or EXIT_USAGE
 * (said). */
static int check_animation_out(const char *option, const char *out)
{
    static const char *const kinds[] = {"svg", "mp4", "webm", "gif"};
    const char *ext = extension(out);
    char problem[4400];
    size_t i;
    if (folder_name(out))
        return 0;
    for (i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
        if (strcmp(ext, kinds[i]) == 0)
            return 0;
    snprintf(problem, sizeof problem,
             "%s %s: unknown extension '.%s' (write a folder of PNG frames, an .svg, "
             ".mp4, .webm or .gif)", option, out, ext);
    return usage(problem);
}

/* Opens the sink for frames of ro's size; 0 or an exit status (said). */
static int sink_open(sink *k, const char *out, const scm_render_options *ro, double fps,
                     double seconds, int loop)
{
    const char *ext = extension(out);
    int status, in_place;
    memset(k, 0, sizeof *k);
    k->out = out;
    k->ro = *ro;
    k->fps = fps;
    k->folder = folder_name(out);
    if (k->folder) {
        int made = make_folder(out);
        k->made_folder = made == 1;
        if (made < 0) {
            fprintf(stderr, "scm: cannot create folder %s\n", out);
            return EXIT_IO;
        }
        return 0;
    }
    if ((status = output_target(out, k->target, sizeof k->target, &in_place, &k->mode)) != 0)
        return status;
    temp_name(k, in_place);
    if (strcmp(ext, "svg") == 0) {
        k->svg = fopen(k->temp[0] ? k->temp : k->target, "w");
        if (k->svg == NULL) {
            fprintf(stderr, "scm: cannot write %s: %s\n", out, strerror(errno));
            return EXIT_IO;
        }
        fprintf(k->svg, "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
                        "xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"%d\" height=\"%d\">\n"
                        "<animate id=\"all\" attributeName=\"x\" from=\"0\" to=\"0\" begin=\"0s%s\" "
                        "dur=\"%gs\"/>\n",
                ro->width, ro->height, loop ? ";all.end" : "", seconds);
    } else if ((status = video_open(k, out, ro, fps)) != 0) {
        return status;
    }
    return 0;
}

/* Writes frame i; 0 or an exit status (said). */
static int sink_frame(sink *k, const scm_display_list *dl, int i)
{
    size_t bytes = (size_t)k->ro.width * k->ro.height * 4;
    scm_error err;
    if (k->folder) {
        char path[4096];
        snprintf(path, sizeof path, "%s/frame-%05d.png", k->out, i);
        if (scm_cairo_write_file(dl, SCM_FORMAT_PNG, path, &k->ro, &err) != SCM_OK)
            return refused(&err);
        k->written = i + 1;
    } else if (k->svg != NULL) {
        memory_sink b = {NULL, 0, 0};
        scm_status st = scm_cairo_write(dl, SCM_FORMAT_SVG, &k->ro, memory_sink_write, &b, &err);
        if (st == SCM_OK)
            write_frame_svg(k->svg, b.data, i, k->fps, 0);
        free(b.data);
        if (st != SCM_OK)
            return refused(&err);
    } else {
        if (scm_cairo_render_rgba(dl, &k->ro, k->rgba, bytes, &err) != SCM_OK)
            return refused(&err);
        if (fwrite(k->rgba, 1, bytes, k->video.in) != bytes) {
            fprintf(stderr, "scm: writing frames to ffmpeg for %s failed: %s\n", k->out,
                    strerror(errno));
            return EXIT_IO;
        }
    }
    return 0;
}

/* Finishes (status 0) or cleans up after a failure: what a failed run wrote
 * is removed. Returns the final status. */
static int sink_close(sink *k, int status)
{
    if (k->svg != NULL) {
        int failed;
        fprintf(k->svg, "</svg>\n");
        failed = fflush(k->svg) != 0 || ferror(k->svg);
        failed = fclose(k->svg) != 0 || failed;
        if (failed && status == 0) {
            fprintf(stderr, "scm: writing %s failed: %s\n", k->out, strerror(errno));
            status = EXIT_IO;
        }
    }
    if (k->video.in != NULL)
        status = video_close(k, status);
    if (!k->folder)
        status = replace_target(k, status);
    if (status != 0 && k->folder)
        remove_frames(k->out, k->written, k->made_folder);
    free(k->rgba);
    return status;
}

/* The render options of an animation of o's size whose frames all fit
 * box. */
static scm_render_options animation_view(const options *o, const double box[4])
{
    scm_render_options ro = scm_render_default_options();
    ro.width = o->width;
    ro.height = o->height;
    ro.margin = 0.05 * (o->width < o->height ? o->width : o->height);
    ro.background[0] = ro.background[1] = ro.background[2] = ro.background[3] = 1;
    fixed_view_box(box, 1.1, &ro); /* one view for the whole animation */
    return ro;
}

/* A box no view can fit (1e300 wide: its scale underflows, and cairo
 * could not invert it) is refused before anything is written. 0, or
 * EXIT_REFUSED (said). */
static int check_animation_view(const scm_render_options *ro, const double box[4])
{
    double det = ro->view[0] * ro->view[3] - ro->view[1] * ro->view[2];
    if (isfinite(det) && det != 0 && isfinite(1 / det) && isfinite(ro->view[4]) &&
        isfinite(ro->view[5]))
        return 0;
    fprintf(stderr, "scm: the animation's bounds [%g, %g, %g, %g] are too large or too small "
                    "to fit into %d x %d\n", box[0], box[1], box[2], box[3], ro->width,
            ro->height);
    return EXIT_REFUSED;
}

/* scm tug --animate: the drag once on a fresh copy of the file for the box
 * its frames cover, then on the scene itself, a frame before the first
 * move and after every move. */
typedef struct drag_frames {
    scm_display_list *dl;
    double box[4];
    int any;
    sink *k;
} drag_frames;

static int join_frame(void *closure, const scm_scene *sc, int move)
{
    drag_frames *d = closure;
    double b[4];
    scm_error err;
    (void)move;
    if (scm_scene_render((scm_scene *)sc, d->dl, &err) != SCM_OK)
        return refused(&err);
    if (scm_display_list_bounds(d->dl, b, NULL) == SCM_OK)
        join_box(d->box, b, &d->any);
    return 0;
}

static int write_move(void *closure, const scm_scene *sc, int move)
{
    drag_frames *d = closure;
    scm_error err;
    if (scm_scene_render((scm_scene *)sc, d->dl, &err) != SCM_OK)
        return refused(&err);
    return sink_frame(d->k, d->dl, move);
}

static int tug_animation(scm_file *f, size_t point, const double from[2], const options *o,
                         const scm_tug_options *opts, scm_tug_report *rep, drag_totals *t)
{
    scm_file *copy = NULL;
    drag_frames d;
    drag_totals ignored = {0, 0, 0};
    scm_tug_report r = scm_tug_report_init();
    scm_render_options ro;
    scm_error err;
    sink k;
    double fps = o->fps > 0 ? o->fps : 15;
    int status = check_animation_out("--animate", o->animate);
    if (status != 0)
        return status;
    memset(&d, 0, sizeof d);
    if (scm_file_load(NULL, o->file, &copy, &err) != SCM_OK ||
        (o->state && scm_scene_set_spec(scm_file_scene(copy), o->state, &err) != SCM_OK) ||
        scm_display_list_create(NULL, &d.dl, &err) != SCM_OK) {
        scm_file_destroy(copy);
        return refused(&err);
    }
    status = drag(scm_file_scene(copy), point, from, o, opts, &r, &ignored, join_frame, &d);
    scm_file_destroy(copy);
    if (status == 0) {
        if (!d.any)
            d.box[0] = d.box[1] = 0, d.box[2] = d.box[3] = 1;
        ro = animation_view(o, d.box);
        status = check_animation_view(&ro, d.box);
    }
    if (status == 0) {
        status = sink_open(&k, o->animate, &ro, fps, (o->steps + 1) / fps, 1);
        d.k = &k;
        if (status == 0)
            status = drag(scm_file_scene(f), point, from, o, opts, rep, t, write_move, &d);
        status = sink_close(&k, status);
    }
    scm_display_list_destroy(d.dl);
    if (status == 0 && !o->json)
        printf("%d frame%s written to %s (the drag)\n", o->steps + 1, o->steps + 1 == 1 ? "" : "s",
               o->animate);
    return status;
}
#else
static int tug_animation(scm_file *f, size_t point, const double from[2], const options *o,
                         const scm_tug_options *opts, scm_tug_report *rep, drag_totals *t)
{
    (void)f, (void)point, (void)from, (void)o, (void)opts, (void)rep, (void)t;
    fprintf(stderr, "scm: this libscm was built without cairo: cannot animate\n");
    return EXIT_REFUSED;
}
#endif

static int animate(scm_file *f, const options *o)
{
#if SCM_HAS_CAIRO
    scm_scene *sc = scm_file_scene(f);
    scm_display_list *dl = NULL;
    scm_render_options ro;
    scm_error err;
    sink k;
    double box[4] = {0, 0, 1, 1};
    int frames, i, status;
    if (!o->out || !(o->fps > 0) || !(o->seconds > 0) || (!o->clip && !o->behaviors))
        return usage("animate needs (--clip NAME | --behaviors) --seconds S --fps F -o OUT");
    if (!(o->seconds * o->fps <= MAX_FRAMES)) {
        char problem[160];
        snprintf(problem, sizeof problem, "--seconds %g x --fps %g is more than %d frames",
                 o->seconds, o->fps, MAX_FRAMES);
        return usage(problem);
    }
    if ((status = check_animation_out("-o", o->out)) != 0)
        return status;
    frames = (int)ceil(o->seconds * o->fps);
    if (start_animation(f, o, &err) != SCM_OK || animation_box(o, frames, box, &err) != SCM_OK)
        return refused(&err);
    ro = animation_view(o, box);
    if ((status = check_animation_view(&ro, box)) != 0)
        return status;
    if (scm_display_list_create(NULL, &dl, &err) != SCM_OK)
        return refused(&err);
    status = sink_open(&k, o->out, &ro, o->fps, o->seconds, o->loop);
    for (i = 0; i < frames && status == 0; i++) {
        if (i > 0 && scm_scene_step(sc, 1.0 / o->fps, &err) != SCM_OK)
            status = refused(&err);
        else if (scm_scene_render(sc, dl, &err) != SCM_OK)
            status = refused(&err);
        else
            status = sink_frame(&k, dl, i);
    }
    status = sink_close(&k, status);
    scm_display_list_destroy(dl);
    if (status == 0)
        printf("%d frame%s written to %s (%s)\n", frames, frames == 1 ? "" : "s", o->out,
               o->clip == NULL ? "behaviours" : o->loop ? "the clip loops" : "the clip once");
    return status;
#else
    (void)f;
    (void)o;
    fprintf(stderr, "scm: this libscm was built without cairo: cannot animate\n");
    return EXIT_REFUSED;
#endif
}

/* The command line's work; main adds the check of stdout. */
static int run(int argc, char **argv)
{
    options o;
    scm_file *f = NULL;
    scm_error err;
    int status = parse_args(argc, argv, &o);
    if (status != 0)
        return status < 0 ? 0 : status;
    if (strcmp(o.command, "validate") != 0 && strcmp(o.command, "info") != 0 &&
        strcmp(o.command, "eval") != 0 && strcmp(o.command, "render") != 0 &&
        strcmp(o.command, "tug") != 0 && strcmp(o.command, "animate") != 0)
        return usage("unknown command");
    if (scm_file_load(NULL, o.file, &f, &err) != SCM_OK)
        return refused(&err);
    if (o.state != NULL && scm_scene_set_spec(scm_file_scene(f), o.state, &err) != SCM_OK) {
        scm_file_destroy(f);
        if (err.status != SCM_ERR_INVALID_ARGUMENT) /* unknown names, no such point */
            return refused(&err);
        fprintf(stderr, "scm: --state: %s\n", err.message); /* malformed: usage */
        return EXIT_USAGE;
    }
    if (strcmp(o.command, "validate") == 0) {
        int warnings = warn_symmetric_differences(scm_file_scene(f));
        printf("%s: valid", o.file);
        printf(warnings ? " (%d warning%s)\n" : "\n", warnings, warnings == 1 ? "" : "s");
    }
    else if (strcmp(o.command, "info") == 0)
        status = info(f, &o);
    else if (strcmp(o.command, "eval") == 0)
        status = eval_models(f, &o);
    else if (strcmp(o.command, "render") == 0)
        status = o.out ? render_to(scm_file_scene(f), o.out, &o, NULL)
                       : usage("render needs -o OUT");
    else if (strcmp(o.command, "tug") == 0)
        status = tug(f, &o);
    else
        status = animate(f, &o);
    scm_file_destroy(f);
    return status;
}

/* What did not reach stdout (a full disk, a closed file) is a failed
 * write, not a success: status, or EXIT_IO (said) when it was 0. */
static int finish_output(int status)
{
    if (fflush(stdout) == 0 && !ferror(stdout))
        return status;
    fprintf(stderr, "scm: writing to stdout failed: %s\n", strerror(errno));
    return status == 0 ? EXIT_IO : status;
}

int main(int argc, char **argv)
{
    int status = run(argc, argv);
    return finish_output(status);
}
