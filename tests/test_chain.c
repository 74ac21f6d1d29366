/* test_chain.c: a scene tug point's chain -- the image a tug drives to its
 * goal, and its Jacobian -- is the point as drawn. Random scenes of nested
 * graphics (a graphic instanced in a frame, often a rubber sheet, of an
 * instanced graphic), parameters bound through the instances, placements
 * with rotations, models attached to frames and tug points, and semi- and
 * non-conservative parameters (the picture drawn from accumulated values);
 * at random states the chain's image equals the whole-configuration
 * position, the point in the rendered display list and an independent
 * evaluation of the paper's map written here, and the chain's Jacobian the
 * drawn point's finite differences; every converged tug ends where the
 * point is drawn. */
#include "support.h"

#include <math.h>
#include <string.h>

#define NONE ((size_t)-1)
#define MAX_FRAMES 6
#define MAX_POINTS 3
#define MAX_INSTANCES 2
#define MAX_TUGS 16
#define MAX_PARAMS 6
#define MAX_MODELS 4
#define MAX_SCENE_POINTS 48
#define TOL 1e-9

/* ---- a mirror of each graphic built, for the independent evaluation ---- */

typedef struct mframe {
    size_t parent;
    scm_transform_kind kind;
    size_t n;
    scm_binding b[6];
} mframe;

typedef struct minstance {
    size_t frame, child, item; /* child: index into the scene's graphics */
    scm_binding bind[MAX_PARAMS];
} minstance;

/* A tug point: point `point` of the graphic's one path (inst NONE), or the
 * child's tug point `point` of instance inst. */
typedef struct mtug {
    size_t inst, point;
} mtug;

typedef struct mgraphic {
    size_t n_params;
    size_t n_frames; /* frames[0] is the root */
    mframe frames[MAX_FRAMES];
    size_t n_points;
    scm_binding pts[MAX_POINTS][2];
    size_t pt_frame[MAX_POINTS];
    size_t n_instances;
    minstance inst[MAX_INSTANCES];
    size_t n_tugs;
    mtug tugs[MAX_TUGS];
    scm_graphic *g;
} mgraphic;

typedef struct mmodel {
    size_t n_params, graphic;
    size_t parent;
    scm_attach_def attach;
    double placement[3];
} mmodel;

typedef struct mscene {
    size_t n_factors;
    scm_complex *complexes[3];
    size_t n_graphics; /* 0: the leaf, 1: the middle, 2 + m: model m's */
    mgraphic graphics[2 + MAX_MODELS];
    size_t n_models;
    mmodel models[MAX_MODELS];
    size_t n_points, point_model[MAX_SCENE_POINTS], point_tug[MAX_SCENE_POINTS];
} mscene;

static double uniform(test_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * rng_uniform(r);
}

/* A parameter of n (half the time, when there are any) or a constant. */
static scm_binding any_binding(test_rng *r, size_t n, double lo, double hi)
{
    if (n > 0 && rng_below(r, 2) == 0)
        return scm_param(rng_below(r, n));
    return scm_const(uniform(r, lo, hi));
}

static size_t kind_params(scm_transform_kind kind)
{
    static const size_t n[] = {2, 3, 4, 6, 4};
    return n[kind];
}

/* Frame f's bindings for its kind: constants near the identity where a
 * transform scales, anything where it turns or moves. */
static void random_frame(test_rng *r, mframe *f, size_t n_params)
{
    size_t k;
    f->n = kind_params(f->kind);
    for (k = 0; k < f->n; k++)
        f->b[k] = any_binding(r, n_params, -8, 8);
    switch (f->kind) {
    case SCM_TRANSFORM_ROTATE:
        f->b[0] = any_binding(r, n_params, -3, 3);
        break;
    case SCM_TRANSFORM_SCALE:
        f->b[0] = any_binding(r, n_params, 0.5, 1.5);
        f->b[1] = any_binding(r, n_params, 0.5, 1.5);
        break;
    case SCM_TRANSFORM_AFFINE:
        for (k = 0; k < 4; k++)
            f->b[k] = any_binding(r, n_params, k == 0 || k == 3 ? 0.6 : -0.4,
                                  k == 0 || k == 3 ? 1.4 : 0.4);
        break;
    case SCM_TRANSFORM_RUBBER:
        f->b[2] = any_binding(r, n_params, -3, 3);
        f->b[3] = any_binding(r, n_params, 0.5, 2);
        break;
    default:
        break;
    }
}

/* A graphic of n_params parameters: frames (frame 1 a rubber sheet), one
 * path of points in random frames (item 0), and an instance of each of
 * the n_children graphics in `children`, each in a random frame (the
 * rubber sheet half the time), its first parameter bound to this one's
 * first (a parameter bound through every level), the others at random.
 * Tug points: the path's points, then every tug point of each child. */
static void build_graphic(test_rng *r, mscene *ms, size_t index, size_t n_params,
                          const size_t *children, size_t n_children)
{
    mgraphic *mg = &ms->graphics[index];
    scm_path_op ops[MAX_POINTS];
    scm_binding points[2 * MAX_POINTS];
    scm_path_def pd = scm_path_def_init();
    size_t f, i, c, item;
    memset(mg, 0, sizeof *mg);
    mg->n_params = n_params;
    expect_ok(scm_graphic_create(NULL, n_params, &mg->g, NULL));
    mg->n_frames = 2 + rng_below(r, MAX_FRAMES - 1);
    for (f = 1; f < mg->n_frames; f++) {
        mframe *fr = &mg->frames[f];
        size_t got;
        fr->parent = f == 1 ? 0 : rng_below(r, f);
        fr->kind = f == 1 ? SCM_TRANSFORM_RUBBER : (scm_transform_kind)rng_below(r, 5);
        random_frame(r, fr, n_params);
        expect_ok(scm_graphic_add_frame(mg->g, fr->parent, fr->kind, fr->b, fr->n, &got, NULL));
        assert_int_equal(got, f);
    }
    mg->n_points = 2 + rng_below(r, MAX_POINTS - 1);
    for (i = 0; i < mg->n_points; i++) {
        ops[i] = i == 0 ? SCM_PATH_MOVE : SCM_PATH_LINE;
        mg->pts[i][0] = points[2 * i] = any_binding(r, n_params, -10, 10);
        mg->pts[i][1] = points[2 * i + 1] = any_binding(r, n_params, -10, 10);
        mg->pt_frame[i] = rng_below(r, mg->n_frames);
    }
    pd.n_ops = pd.n_points = mg->n_points;
    pd.ops = ops;
    pd.points = points;
    pd.frames = mg->pt_frame;
    pd.stroke = 1;
    expect_ok(scm_graphic_add_path(mg->g, &pd, &item, NULL));
    assert_int_equal(item, 0);
    for (i = 0; i < mg->n_points; i++) {
        char name[16];
        snprintf(name, sizeof name, "t%zu", mg->n_tugs);
        expect_ok(scm_graphic_add_tug_point(mg->g, name, 0, i, NULL, NULL));
        mg->tugs[mg->n_tugs].inst = NONE;
        mg->tugs[mg->n_tugs++].point = i;
    }
    for (c = 0; c < n_children; c++) {
        minstance *in = &mg->inst[mg->n_instances];
        const mgraphic *child = &ms->graphics[children[c]];
        in->child = children[c];
        in->frame = rng_below(r, 2) ? 1 : rng_below(r, mg->n_frames);
        for (i = 0; i < child->n_params; i++)
            in->bind[i] = i == 0 ? scm_param(0) : any_binding(r, n_params, -2, 2);
        expect_ok(scm_graphic_add_instance(mg->g, in->frame, child->g, in->bind,
                                           child->n_params, &in->item, NULL));
        for (i = 0; i < child->n_tugs && mg->n_tugs < MAX_TUGS; i++) {
            char name[16];
            snprintf(name, sizeof name, "t%zu", mg->n_tugs);
            expect_ok(scm_graphic_add_tug_nested(mg->g, name, in->item, i, NULL, NULL));
            mg->tugs[mg->n_tugs].inst = mg->n_instances;
            mg->tugs[mg->n_tugs++].point = i;
        }
        mg->n_instances++;
    }
}

static void free_mirror(mscene *ms)
{
    size_t i;
    for (i = 0; i < ms->n_graphics; i++)
        scm_graphic_destroy(ms->graphics[i].g);
    for (i = 0; i < ms->n_factors; i++)
        scm_complex_destroy(ms->complexes[i]);
}

/* A random scene's structure (graphics, models, attachments, placements,
 * points), built once and instanced as often as wanted by make_scene. */
static void random_mirror(test_rng *r, mscene *ms)
{
    size_t m, i, leaf = 0;
    memset(ms, 0, sizeof *ms);
    ms->n_factors = 1 + rng_below(r, 3);
    for (i = 0; i < ms->n_factors; i++)
        ms->complexes[i] = random_complex(r, 4, 3);
    build_graphic(r, ms, 0, 1 + rng_below(r, 3), NULL, 0);
    build_graphic(r, ms, 1, 1 + rng_below(r, 3), &leaf, 1);
    ms->n_graphics = 2;
    ms->n_models = 1 + rng_below(r, MAX_MODELS);
    for (m = 0; m < ms->n_models; m++) {
        mmodel *mo = &ms->models[m];
        size_t children[2] = {1, 0}; /* the middle graphic, and the leaf half the time */
        mo->n_params = 1 + rng_below(r, MAX_PARAMS);
        mo->graphic = ms->n_graphics++;
        build_graphic(r, ms, mo->graphic, mo->n_params, children, 1 + rng_below(r, 2));
        mo->parent = m > 0 && rng_below(r, 4) != 0 ? rng_below(r, m) : NONE;
        mo->attach = scm_attach_default_def();
        if (mo->parent != NONE) {
            const mgraphic *pg = &ms->graphics[ms->models[mo->parent].graphic];
            if (rng_below(r, 3) == 0)
                mo->attach.tug_point = rng_below(r, pg->n_tugs);
            else
                mo->attach.frame = rng_below(r, pg->n_frames);
            mo->attach.parent_follows = rng_below(r, 4) != 0;
        }
        mo->placement[0] = uniform(r, -20, 20);
        mo->placement[1] = uniform(r, -20, 20);
        mo->placement[2] = uniform(r, -3, 3);
        for (i = 0; i < ms->graphics[mo->graphic].n_tugs && ms->n_points < MAX_SCENE_POINTS;
             i++) {
            ms->point_model[ms->n_points] = m;
            ms->point_tug[ms->n_points++] = i;
        }
    }
}

/* Model m's factors: 1 or 2 distinct scene factors, fixed by m. */
static size_t model_factors(const mscene *ms, size_t m, size_t *f)
{
    size_t n = ms->n_factors > 1 && m % 2 == 0 ? 2 : 1;
    f[0] = m % ms->n_factors;
    f[1] = (m + 1) % ms->n_factors;
    return n;
}

static const char *factor_name(size_t f)
{
    static const char *names[] = {"f0", "f1", "f2"};
    return names[f];
}

/* Makes model's parameter semi-conservative with random relative values
 * in every zone: the map jumps at zone boundaries, so the values drawn
 * (the actual ones, accumulated) part from the map as the state crosses
 * them. */
static void semi_conservative(test_rng *r, scm_model *model, const scm_space *sp,
                              size_t param)
{
    size_t z, k;
    expect_ok(scm_model_set_param_mode(model, param, SCM_PARAM_SEMI_CONSERVATIVE, NULL));
    for (z = 0; z < scm_space_zone_count(sp); z++) {
        double rel[64];
        size_t n = scm_space_zone_corner_count(sp, z);
        assert_true(n <= 64);
        for (k = 0; k < n; k++)
            rel[k] = uniform(r, -1.5, 1.5);
        expect_ok(scm_model_set_zone_relative(model, param, z, rel, n, NULL));
    }
}

/* Makes model's parameter non-conservative with random antisymmetric
 * differences in every zone: its value is its history's. */
static void non_conservative(test_rng *r, scm_model *model, const scm_space *sp, size_t param)
{
    size_t z, a, b;
    expect_ok(scm_model_set_param_mode(model, param, SCM_PARAM_NON_CONSERVATIVE, NULL));
    for (z = 0; z < scm_space_zone_count(sp); z++) {
        double dx[64 * 64];
        size_t n = scm_space_zone_corner_count(sp, z);
        assert_true(n <= 64);
        for (a = 0; a < n; a++) {
            dx[a * n + a] = 0;
            for (b = a + 1; b < n; b++) {
                dx[a * n + b] = uniform(r, -1.5, 1.5);
                dx[b * n + a] = -dx[a * n + b];
            }
        }
        expect_ok(scm_model_set_zone_differences(model, param, z, dx, n * n, NULL));
    }
}

/* The scene of the mirror, its vertex configurations from seed. */
static scm_scene *make_scene(const mscene *ms, uint64_t seed)
{
    test_rng r;
    scm_scene *sc = NULL;
    size_t f, m, p;
    r.s = seed;
    expect_ok(scm_scene_create(NULL, &sc, NULL));
    for (f = 0; f < ms->n_factors; f++)
        expect_ok(scm_scene_add_factor(sc, factor_name(f), ms->complexes[f], NULL, NULL));
    for (m = 0; m < ms->n_models; m++) {
        const mmodel *mo = &ms->models[m];
        static const char *params[] = {"a", "b", "c", "d", "e", "f"};
        size_t fac[2], n = model_factors(ms, m, fac), v, nv;
        scm_complex *cx[2];
        const char *names[2];
        scm_space *sp = NULL;
        scm_model *model = NULL;
        double configs[64 * MAX_PARAMS];
        char name[8];
        for (f = 0; f < n; f++) {
            cx[f] = ms->complexes[fac[f]];
            names[f] = factor_name(fac[f]);
        }
        expect_ok(scm_space_create(NULL, n, cx, NULL, &sp, NULL));
        expect_ok(scm_model_create(NULL, sp, mo->n_params, params, &model, NULL));
        nv = scm_space_vertex_count(sp);
        assert_true(nv * mo->n_params <= sizeof configs / sizeof configs[0]);
        for (v = 0; v < nv * mo->n_params; v++)
            configs[v] = uniform(&r, -1.5, 1.5);
        expect_ok(scm_model_set_vertices(model, configs, nv * mo->n_params, NULL));
        switch (rng_below(&r, 3)) {
        case 0:
            semi_conservative(&r, model, sp, mo->n_params - 1);
            break;
        case 1:
            non_conservative(&r, model, sp, mo->n_params - 1);
            break;
        default:
            break;
        }
        snprintf(name, sizeof name, "m%zu", m);
        expect_ok(scm_scene_add_model(sc, name, model, names, n, ms->graphics[mo->graphic].g,
                                      NULL, NULL));
        expect_ok(scm_scene_set_placement(sc, m, mo->placement[0], mo->placement[1],
                                          mo->placement[2], NULL));
        if (mo->parent != NONE)
            expect_ok(scm_scene_attach(sc, m, mo->parent, &mo->attach, NULL));
        scm_model_destroy(model);
        scm_space_destroy(sp);
    }
    for (p = 0; p < ms->n_points; p++) {
        char name[16];
        snprintf(name, sizeof name, "p%zu", p);
        expect_ok(scm_scene_add_tug_point(sc, name, ms->point_model[p], ms->point_tug[p],
                                          NULL, 0, NULL, NULL));
    }
    return sc;
}

/* ---- the paper's map, written out independently ------------------------ */

/* Affine maps as a 2x2 matrix m (row-major) and a translation v. */
typedef struct aff {
    double m[2][2], v[2];
} aff;

static aff aff_identity(void)
{
    aff a;
    memset(&a, 0, sizeof a);
    a.m[0][0] = a.m[1][1] = 1;
    return a;
}

static aff aff_mul(aff a, aff b) /* a after b */
{
    aff c;
    int i, j;
    for (i = 0; i < 2; i++) {
        for (j = 0; j < 2; j++)
            c.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j];
        c.v[i] = a.m[i][0] * b.v[0] + a.m[i][1] * b.v[1] + a.v[i];
    }
    return c;
}

static void aff_apply(aff a, const double *p, double *out)
{
    double x = p[0], y = p[1];
    out[0] = a.m[0][0] * x + a.m[0][1] * y + a.v[0];
    out[1] = a.m[1][0] * x + a.m[1][1] * y + a.v[1];
}

static aff aff_rotation(double angle)
{
    aff a = aff_identity();
    a.m[0][0] = a.m[1][1] = cos(angle);
    a.m[0][1] = -sin(angle);
    a.m[1][0] = sin(angle);
    return a;
}

static aff aff_translation(double x, double y)
{
    aff a = aff_identity();
    a.v[0] = x;
    a.v[1] = y;
    return a;
}

/* A binding's value, resolved up through the instances to the model's
 * configuration (a child's parameter is its instance's binding). */
typedef struct rctx {
    const scm_binding *bind; /* NULL at the model's own graphic */
    const struct rctx *outer;
    const double *config;
} rctx;

static double value(const rctx *c, scm_binding b)
{
    for (; b.param >= 0 && c->bind != NULL; c = c->outer)
        b = c->bind[b.param];
    return b.param < 0 ? b.value : c->config[b.param];
}

/* Frame f's transform to the picture's coordinates given the graphic's
 * root's: rotations and scales about their pivots in the parent; a rubber
 * sheet's origin in the parent, its axis and stretch in the picture's own
 * coordinates whatever the parents do (the paper's footnote 7). */
static aff frame_world(const mgraphic *mg, size_t f, const rctx *c, aff root)
{
    const mframe *fr = &mg->frames[f];
    double v[6];
    aff parent, local = aff_identity();
    size_t k;
    if (f == 0)
        return root;
    parent = frame_world(mg, fr->parent, c, root);
    for (k = 0; k < fr->n; k++)
        v[k] = value(c, fr->b[k]);
    switch (fr->kind) {
    case SCM_TRANSFORM_TRANSLATE:
        local = aff_translation(v[0], v[1]);
        break;
    case SCM_TRANSFORM_ROTATE:
        local = aff_mul(aff_translation(v[1], v[2]),
                        aff_mul(aff_rotation(v[0]), aff_translation(-v[1], -v[2])));
        break;
    case SCM_TRANSFORM_SCALE: {
        aff s = aff_identity();
        s.m[0][0] = v[0];
        s.m[1][1] = v[1];
        local = aff_mul(aff_translation(v[2], v[3]),
                        aff_mul(s, aff_translation(-v[2], -v[3])));
        break;
    }
    case SCM_TRANSFORM_AFFINE:
        local.m[0][0] = v[0], local.m[1][0] = v[1], local.m[0][1] = v[2];
        local.m[1][1] = v[3], local.v[0] = v[4], local.v[1] = v[5];
        break;
    case SCM_TRANSFORM_RUBBER: {
        aff s = aff_identity(), sheet;
        double origin[2];
        s.m[0][0] = v[3];
        sheet = aff_mul(aff_rotation(v[2]), aff_mul(s, aff_rotation(-v[2])));
        aff_apply(parent, v, origin);
        sheet.v[0] = origin[0];
        sheet.v[1] = origin[1];
        return sheet;
    }
    }
    return aff_mul(parent, local);
}

/* Tug point t of graphic mg (root at `root`) in the picture's coordinates. */
static void tug_position(const mscene *ms, const mgraphic *mg, size_t t, const rctx *c,
                         aff root, double *xy)
{
    const mtug *tg = &mg->tugs[t];
    if (tg->inst == NONE) {
        double q[2];
        q[0] = value(c, mg->pts[tg->point][0]);
        q[1] = value(c, mg->pts[tg->point][1]);
        aff_apply(frame_world(mg, mg->pt_frame[tg->point], c, root), q, xy);
    } else {
        const minstance *in = &mg->inst[tg->inst];
        rctx inner;
        inner.bind = in->bind;
        inner.outer = c;
        inner.config = NULL;
        tug_position(ms, &ms->graphics[in->child], tg->point, &inner,
                     frame_world(mg, in->frame, c, root), xy);
    }
}

/* Model m's picture-to-scene transform: its placement (turn, then move)
 * after what carries it -- its parent's frame as the parent's picture has
 * it, or a move to the parent's tug point keeping the scene's axes --
 * after the parent's own transform. */
static aff model_world(const mscene *ms, const scm_scene *sc, size_t m)
{
    const mmodel *mo = &ms->models[m];
    aff placed = aff_mul(aff_translation(mo->placement[0], mo->placement[1]),
                         aff_rotation(mo->placement[2]));
    aff parent, carrier;
    double config[MAX_PARAMS];
    rctx c;
    const mmodel *pm;
    if (mo->parent == NONE)
        return placed;
    pm = &ms->models[mo->parent];
    parent = model_world(ms, sc, mo->parent);
    expect_ok(scm_scene_model_eval(sc, mo->parent, config, pm->n_params, NULL));
    c.bind = NULL;
    c.outer = NULL;
    c.config = config;
    if (mo->attach.tug_point == SCM_SCENE_NONE) {
        carrier = aff_mul(parent, frame_world(&ms->graphics[pm->graphic], mo->attach.frame, &c,
                                              aff_identity()));
    } else {
        double local[2], at[2];
        tug_position(ms, &ms->graphics[pm->graphic], mo->attach.tug_point, &c,
                     aff_identity(), local);
        aff_apply(parent, local, at);
        carrier = aff_translation(at[0], at[1]);
    }
    return aff_mul(carrier, placed);
}

static void reference_position(const mscene *ms, const scm_scene *sc, size_t p, double *xy)
{
    size_t m = ms->point_model[p];
    double config[MAX_PARAMS], local[2];
    rctx c;
    expect_ok(scm_scene_model_eval(sc, m, config, ms->models[m].n_params, NULL));
    c.bind = NULL;
    c.outer = NULL;
    c.config = config;
    tug_position(ms, &ms->graphics[ms->models[m].graphic], ms->point_tug[p], &c,
                 aff_identity(), local);
    aff_apply(model_world(ms, sc, m), local, xy);
}

/* ---- the point as drawn ------------------------------------------------ */

/* Scene point p in the scene's display list: its path point, found by the
 * item's model and nesting. */
static void drawn_position(const mscene *ms, scm_scene *sc, scm_display_list *dl, size_t p,
                           double *xy)
{
    size_t m = ms->point_model[p], nest[4], n_nest = 0, point, i;
    const mgraphic *mg = &ms->graphics[ms->models[m].graphic];
    const mtug *tg = &mg->tugs[ms->point_tug[p]];
    while (tg->inst != NONE) { /* down to the path point */
        const minstance *in = &mg->inst[tg->inst];
        nest[n_nest++] = in->item;
        mg = &ms->graphics[in->child];
        tg = &mg->tugs[tg->point];
    }
    point = tg->point;
    expect_ok(scm_scene_render(sc, dl, NULL));
    for (i = 0; i < scm_display_list_count(dl); i++) {
        scm_display_item it = scm_display_item_init();
        expect_ok(scm_display_list_item(dl, i, &it, NULL));
        if (it.kind == SCM_ITEM_PATH && it.model == m && it.n_nesting == n_nest &&
            it.path == 0 &&
            (n_nest == 0 || memcmp(it.nesting, nest, n_nest * sizeof *nest) == 0)) {
            xy[0] = it.points[2 * point];
            xy[1] = it.points[2 * point + 1];
            return;
        }
    }
    fail_msg("point %zu is not drawn", p);
}

/* ---- states ------------------------------------------------------------ */

/* Every factor inside a random simplex, every weight at least 0.1 / n. */
static void interior_state(test_rng *r, const mscene *ms, scm_scene *sc)
{
    size_t f, j;
    for (f = 0; f < ms->n_factors; f++) {
        size_t s = rng_below(r, scm_complex_simplex_count(ms->complexes[f]));
        size_t n = scm_complex_simplex_size(ms->complexes[f], s);
        double w[SCM_MAX_SIMPLEX_SIZE], sum = 0;
        for (j = 0; j < n; j++)
            sum += w[j] = 0.1 + rng_uniform(r);
        for (j = 0; j < n; j++)
            w[j] /= sum;
        expect_ok(scm_scene_set_factor(sc, f, s, w, n, NULL));
    }
}

/* dst's factors at src's state (the same owning simplices). */
static void copy_state(const scm_scene *src, scm_scene *dst)
{
    size_t f, j;
    for (f = 0; f < scm_scene_factor_count(src); f++) {
        const scm_complex *cx = scm_scene_factor_complex(src, f);
        double dense[64], w[SCM_MAX_SIMPLEX_SIZE];
        size_t s, n;
        const size_t *sym;
        expect_ok(scm_scene_get_factor(src, f, &s, dense, scm_complex_symbol_count(cx), NULL));
        sym = scm_complex_simplex_symbols(cx, s, &n);
        for (j = 0; j < n; j++)
            w[j] = dense[sym[j]];
        expect_ok(scm_scene_set_factor(dst, f, s, w, n, NULL));
    }
}

static size_t symbol_offset(const mscene *ms, size_t factor)
{
    size_t f, off = 0;
    for (f = 0; f < factor; f++)
        off += scm_complex_symbol_count(ms->complexes[f]);
    return off;
}

static size_t total_symbols(const mscene *ms)
{
    return symbol_offset(ms, ms->n_factors);
}

/* |got - want| <= TOL * max(1, |want|) for both coordinates, saying which
 * point and what was compared. */
static void same_point(const double *got, const double *want, size_t p, const char *what)
{
    size_t i;
    for (i = 0; i < 2; i++)
        if (!(fabs(got[i] - want[i]) <= TOL * fmax(1.0, fabs(want[i]))))
            fail_msg("point %zu: %s (%.15g, %.15g), want (%.15g, %.15g)", p, what, got[0],
                     got[1], want[0], want[1]);
}

/* A copy of sc (its state and hysteretic values included) whose points
 * have no chains yet: their positions from whole configurations. */
static scm_scene *fresh(const scm_scene *sc)
{
    scm_scene *copy = NULL;
    expect_ok(scm_scene_clone(sc, NULL, &copy, NULL));
    return copy;
}

/* The drawn point after moving weight t from symbol a to symbol b of
 * factor f's owning simplex (positions ia, ib in it), w its weights. */
static void drawn_moved(const mscene *ms, scm_scene *sc, scm_display_list *dl, size_t p,
                        size_t f, size_t s, const double *w, size_t n, size_t ia, size_t ib,
                        double t, double *xy)
{
    double moved[SCM_MAX_SIMPLEX_SIZE];
    memcpy(moved, w, n * sizeof *w);
    moved[ia] -= t;
    moved[ib] += t;
    expect_ok(scm_scene_set_factor(sc, f, s, moved, n, NULL));
    drawn_position(ms, sc, dl, p, xy);
    expect_ok(scm_scene_set_factor(sc, f, s, w, n, NULL));
}

/* The chain's Jacobian of point p against central differences of the
 * drawn point (Richardson-extrapolated, so rounding dominates), along
 * every move of weight between the first symbol of a factor's owning
 * simplex and another: J_b - J_a, as scm_scene_tug_point_jacobian says.
 * The moves are made on a copy (hysteretic values accumulate there). */
static void check_jacobian(const mscene *ms, scm_scene *sc, scm_display_list *dl, size_t p)
{
    double jac[2 * 3 * 4], h = 1e-4;
    size_t total = total_symbols(ms), f;
    scm_scene *copy = fresh(sc);
    expect_ok(scm_scene_tug_point_jacobian(sc, p, jac, 2 * total, NULL));
    for (f = 0; f < ms->n_factors; f++) {
        double w[SCM_MAX_SIMPLEX_SIZE], dense[64];
        size_t s, n, j, off = symbol_offset(ms, f);
        const size_t *sym;
        expect_ok(scm_scene_get_factor(copy, f, &s, dense,
                                       scm_complex_symbol_count(ms->complexes[f]), NULL));
        sym = scm_complex_simplex_symbols(ms->complexes[f], s, &n);
        for (j = 0; j < n; j++)
            w[j] = dense[sym[j]];
        for (j = 1; j < n; j++) {
            double d[2][2], plus[2], minus[2], fd[2], an[2], scale;
            size_t i, k;
            if (w[0] < h || w[j] < h)
                continue; /* a move off the simplex */
            for (k = 0; k < 2; k++) {
                double t = k == 0 ? h : h / 2;
                drawn_moved(ms, copy, dl, p, f, s, w, n, 0, j, t, plus);
                drawn_moved(ms, copy, dl, p, f, s, w, n, 0, j, -t, minus);
                for (i = 0; i < 2; i++)
                    d[k][i] = (plus[i] - minus[i]) / (2 * t);
            }
            for (i = 0; i < 2; i++) {
                fd[i] = (4 * d[1][i] - d[0][i]) / 3;
                an[i] = jac[i * total + off + sym[j]] - jac[i * total + off + sym[0]];
            }
            scale = fmax(1.0, fmax(fabs(fd[0]), fabs(fd[1])));
            for (i = 0; i < 2; i++)
                if (!(fabs(an[i] - fd[i]) <= TOL * scale))
                    fail_msg("point %zu, factor %zu, symbols %zu -> %zu: the chain's d%c is "
                             "%.15g, the drawn point's %.15g", p, f, sym[0], sym[j],
                             i ? 'y' : 'x', an[i], fd[i]);
        }
    }
    scm_scene_destroy(copy);
}

/* Point p of sc: through its chain (built by asking for its Jacobian), from
 * a copy's whole configurations, as drawn and by the reference. */
static void check_point(const mscene *ms, scm_scene *sc, scm_display_list *dl, size_t p)
{
    double chain[2], whole[2], drawn[2], ref[2], jac[2 * 3 * 4];
    scm_scene *copy = fresh(sc);
    expect_ok(scm_scene_tug_point_jacobian(sc, p, jac, 2 * total_symbols(ms), NULL));
    expect_ok(scm_scene_tug_point_position(sc, p, chain, NULL)); /* through the chain */
    expect_ok(scm_scene_tug_point_position(copy, p, whole, NULL));
    drawn_position(ms, sc, dl, p, drawn);
    reference_position(ms, sc, p, ref);
    same_point(drawn, ref, p, "drawn at");
    same_point(whole, ref, p, "whole-configuration position");
    same_point(chain, ref, p, "chain's image");
    scm_scene_destroy(copy);
}

/* Where point p is drawn with its own model's factors (which a tug of it
 * may always move) a little way off in their simplices: a goal a tug can
 * reach. */
static void reachable_goal(test_rng *r, const mscene *ms, const scm_scene *sc,
                           scm_display_list *dl, size_t p, double *goal)
{
    size_t fac[2], n_fac = model_factors(ms, ms->point_model[p], fac), i, j;
    scm_scene *copy = fresh(sc);
    for (i = 0; i < n_fac; i++) {
        double dense[64], w[SCM_MAX_SIMPLEX_SIZE], sum = 0;
        const size_t *sym;
        size_t s, n;
        expect_ok(scm_scene_get_factor(copy, fac[i], &s, dense,
                                       scm_complex_symbol_count(ms->complexes[fac[i]]), NULL));
        sym = scm_complex_simplex_symbols(ms->complexes[fac[i]], s, &n);
        for (j = 0; j < n; j++)
            sum += w[j] = 0.8 * dense[sym[j]] + 0.2 * rng_uniform(r);
        for (j = 0; j < n; j++)
            w[j] /= sum;
        expect_ok(scm_scene_set_factor(copy, fac[i], s, w, n, NULL));
    }
    drawn_position(ms, copy, dl, p, goal);
    scm_scene_destroy(copy);
}

/* Tugs point p toward a goal near it; a converged tug's point (the chain's
 * image the tugger drove, |goal - point| = the residual it reports) is
 * where the point is drawn at the state it left, and the point agrees
 * every way. */
static void check_tug(test_rng *r, const mscene *ms, scm_scene *sc, scm_display_list *dl,
                      size_t p, size_t *converged)
{
    double goal[2], drawn[2];
    scm_tug_report rep = scm_tug_report_init();
    scm_error err;
    reachable_goal(r, ms, sc, dl, p, goal);
    if (scm_scene_tug(sc, p, goal, NULL, 0, NULL, &rep, &err) != SCM_OK)
        fail_msg("point %zu: %s", p, err.message);
    check_point(ms, sc, dl, p);
    drawn_position(ms, sc, dl, p, drawn);
    if (rep.stop == SCM_TUG_CONVERGED) {
        double off = hypot(drawn[0] - goal[0], drawn[1] - goal[1]);
        if (!(fabs(off - rep.residual_after) <= TOL * fmax(1.0, fabs(goal[0]) + fabs(goal[1]))))
            fail_msg("point %zu converged with residual %g, but is drawn %g from the goal", p,
                     rep.residual_after, off);
        (*converged)++;
    }
}

/* ---- the two cases that were wrong, written out ------------------------ */

/* g (NULL: a new graphic of n_params parameters) with a path of n points
 * (bindings xy, all in frame `frame`) and a tug point "end" at its last
 * point. */
static scm_graphic *line_graphic(size_t n_params, const scm_binding *xy, size_t n,
                                 scm_graphic *g, size_t frame)
{
    static const scm_path_op ops[] = {SCM_PATH_MOVE, SCM_PATH_LINE, SCM_PATH_LINE};
    scm_path_def pd = scm_path_def_init();
    if (g == NULL)
        expect_ok(scm_graphic_create(NULL, n_params, &g, NULL));
    pd.n_ops = pd.n_points = n;
    pd.ops = ops;
    pd.points = xy;
    pd.frame = frame;
    pd.stroke = 1;
    expect_ok(scm_graphic_add_path(g, &pd, NULL, NULL));
    expect_ok(scm_graphic_add_tug_point(g, "end", 0, n - 1, NULL, NULL));
    return g;
}

/* A scene of one factor {a, b} and models each of one parameter over it,
 * going from lo[m] at a to hi[m] at b, with graphics g[m]. */
static scm_scene *line_scene(size_t n_models, scm_graphic **g, const double *lo,
                             const double *hi)
{
    static const char *model_names[] = {"m0", "m1"}, *param[] = {"p"}, *factor[] = {"F"};
    scm_complex *cx = make_complex("a b", "a b");
    scm_scene *sc = NULL;
    size_t m;
    expect_ok(scm_scene_create(NULL, &sc, NULL));
    expect_ok(scm_scene_add_factor(sc, "F", cx, NULL, NULL));
    for (m = 0; m < n_models; m++) {
        scm_space *sp = make_space(1, (scm_complex *[]){scm_complex_reference(cx)});
        scm_model *model = NULL;
        double v[2];
        v[0] = lo[m];
        v[1] = hi[m];
        expect_ok(scm_model_create(NULL, sp, 1, param, &model, NULL));
        expect_ok(scm_model_set_vertices(model, v, 2, NULL));
        expect_ok(scm_scene_add_model(sc, model_names[m], model, factor, 1, g[m], NULL, NULL));
        scm_model_destroy(model);
        scm_space_destroy(sp);
    }
    scm_complex_destroy(cx);
    return sc;
}

static void set_f(scm_scene *sc, double wa)
{
    double w[2];
    w[0] = wa;
    w[1] = 1 - wa;
    expect_ok(scm_scene_set_factor(sc, 0, 0, w, 2, NULL));
}

/* Where point p's path point is drawn (its model's path 0, not nested, or
 * nested in n_nest instances at items nest). */
static void drawn_end(scm_scene *sc, size_t m, const size_t *nest, size_t n_nest, double *xy)
{
    scm_display_list *dl = NULL;
    size_t i;
    int found = 0;
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    expect_ok(scm_scene_render(sc, dl, NULL));
    for (i = 0; i < scm_display_list_count(dl); i++) {
        scm_display_item it = scm_display_item_init();
        expect_ok(scm_display_list_item(dl, i, &it, NULL));
        if (it.model == m && it.n_nesting == n_nest &&
            (n_nest == 0 || memcmp(it.nesting, nest, n_nest * sizeof *nest) == 0)) {
            xy[0] = it.points[it.n_points * 2 - 2];
            xy[1] = it.points[it.n_points * 2 - 1];
            found = 1;
        }
    }
    scm_display_list_destroy(dl);
    assert_true(found);
}

/* The scene: the tug point two graphics down, the inner graphic on
 * a rubber sheet of the middle one, the model's parameter bound through
 * both instances, the model placed with a turn. The tug converges, and the
 * point is drawn where the tug left it (before, the chain saw the sheet's
 * axis in the scene's coordinates, not the turned picture's: 3 units
 * off). */
static void a_point_two_graphics_down(void **unused)
{
    scm_binding inner_xy[4], mid_sheet[4], top_turn[3], bind[1];
    scm_graphic *inner, *mid, *top;
    scm_scene *sc, *twin;
    scm_tug_report rep = scm_tug_report_init();
    double goal[2], at[2], drawn[2], lo = 1, hi = 4;
    size_t item, nest[2];
    (void)unused;
    inner_xy[0] = scm_const(0), inner_xy[1] = scm_const(0);
    inner_xy[2] = scm_param(0), inner_xy[3] = scm_const(5);
    inner = line_graphic(1, inner_xy, 2, NULL, 0);
    mid_sheet[0] = scm_const(20), mid_sheet[1] = scm_const(0);
    mid_sheet[2] = scm_const(0.3), mid_sheet[3] = scm_param(0);
    expect_ok(scm_graphic_create(NULL, 1, &mid, NULL));
    expect_ok(scm_graphic_add_frame(mid, 0, SCM_TRANSFORM_RUBBER, mid_sheet, 4, NULL, NULL));
    bind[0] = scm_param(0);
    expect_ok(scm_graphic_add_instance(mid, 1, inner, bind, 1, &item, NULL));
    expect_ok(scm_graphic_add_tug_nested(mid, "end", item, 0, NULL, NULL));
    nest[1] = item;
    top_turn[0] = scm_const(0.2), top_turn[1] = scm_const(0), top_turn[2] = scm_const(0);
    expect_ok(scm_graphic_create(NULL, 1, &top, NULL));
    expect_ok(scm_graphic_add_frame(top, 0, SCM_TRANSFORM_ROTATE, top_turn, 3, NULL, NULL));
    expect_ok(scm_graphic_add_instance(top, 1, mid, bind, 1, &item, NULL));
    expect_ok(scm_graphic_add_tug_nested(top, "end", item, 0, NULL, NULL));
    nest[0] = item;
    sc = line_scene(1, &top, &lo, &hi);
    twin = line_scene(1, &top, &lo, &hi);
    expect_ok(scm_scene_add_tug_point(sc, "end", 0, 0, NULL, 0, NULL, NULL));
    expect_ok(scm_scene_add_tug_point(twin, "end", 0, 0, NULL, 0, NULL, NULL));
    expect_ok(scm_scene_set_placement(sc, 0, 100, 50, 0.9, NULL));
    expect_ok(scm_scene_set_placement(twin, 0, 100, 50, 0.9, NULL));
    set_f(twin, 0.2); /* the goal: where the point is drawn there */
    drawn_end(twin, 0, nest, 2, goal);
    set_f(sc, 0.5);
    set_f(twin, 0.5);
    expect_ok(scm_scene_tug(sc, 0, goal, NULL, 0, NULL, &rep, NULL));
    assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
    expect_ok(scm_scene_tug_point_position(sc, 0, at, NULL));
    assert_near(at[0], goal[0], 1e-9);
    assert_near(at[1], goal[1], 1e-9);
    copy_state(sc, twin);
    drawn_end(twin, 0, nest, 2, drawn);
    assert_near(drawn[0], goal[0], 1e-9);
    assert_near(drawn[1], goal[1], 1e-9);
    expect_ok(scm_scene_tug_point_position(twin, 0, at, NULL));
    assert_near(at[0], goal[0], 1e-9);
    assert_near(at[1], goal[1], 1e-9);
    scm_scene_destroy(sc);
    scm_scene_destroy(twin);
    scm_graphic_destroy(inner);
    scm_graphic_destroy(mid);
    scm_graphic_destroy(top);
}

/* A model attached to a rubber sheet of a turned parent rides the sheet as
 * the parent's picture draws it: the child's point (1, 0) is drawn, and
 * placed, on the parent's point (1, 0) of the sheet (before, the child
 * took the sheet's axis in the scene's coordinates, missing the parent's
 * turn). */
static void a_child_rides_the_sheet_as_drawn(void **unused)
{
    scm_binding sheet[4], line[4];
    scm_graphic *g[2];
    scm_scene *sc;
    scm_attach_def at = scm_attach_default_def();
    double lo[2] = {1.5, 0}, hi[2] = {2.5, 1}, mark[2], dot[2], pm[2], pd[2];
    size_t frame, p_mark, p_dot;
    (void)unused;
    sheet[0] = scm_const(5), sheet[1] = scm_const(0);
    sheet[2] = scm_const(0.5), sheet[3] = scm_param(0);
    line[0] = line[1] = line[3] = scm_const(0); /* (0, 0) to (1, 0) */
    line[2] = scm_const(1);
    expect_ok(scm_graphic_create(NULL, 1, &g[0], NULL));
    expect_ok(scm_graphic_add_frame(g[0], 0, SCM_TRANSFORM_RUBBER, sheet, 4, &frame, NULL));
    line_graphic(1, line, 2, g[0], frame);
    g[1] = line_graphic(1, line, 2, NULL, 0);
    sc = line_scene(2, g, lo, hi);
    expect_ok(scm_scene_set_placement(sc, 0, 10, 20, 0.7, NULL));
    at.frame = frame;
    expect_ok(scm_scene_attach(sc, 1, 0, &at, NULL));
    expect_ok(scm_scene_add_tug_point(sc, "mark", 0, 0, NULL, 0, &p_mark, NULL));
    expect_ok(scm_scene_add_tug_point(sc, "dot", 1, 0, NULL, 0, &p_dot, NULL));
    set_f(sc, 0.25);
    drawn_end(sc, 0, NULL, 0, mark);
    drawn_end(sc, 1, NULL, 0, dot);
    assert_near(dot[0], mark[0], 1e-12);
    assert_near(dot[1], mark[1], 1e-12);
    expect_ok(scm_scene_tug_point_position(sc, p_mark, pm, NULL));
    expect_ok(scm_scene_tug_point_position(sc, p_dot, pd, NULL));
    assert_near(pm[0], mark[0], 1e-12);
    assert_near(pm[1], mark[1], 1e-12);
    assert_near(pd[0], mark[0], 1e-12);
    assert_near(pd[1], mark[1], 1e-12);
    scm_scene_destroy(sc);
    scm_graphic_destroy(g[0]);
    scm_graphic_destroy(g[1]);
}

/* Each random scene at a few interior states, its points and Jacobians
 * compared, then every point tugged; then a clone of the scene (sharing
 * its family's chains) placed elsewhere, tugged the same way. */
static void chains_are_the_drawn_points(void **unused)
{
    test_rng r;
    size_t round, converged = 0, tugs = 0, compared = 0;
    scm_display_list *dl = NULL;
    (void)unused;
    r.s = 0x5eed0c4a1ull;
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    for (round = 0; round < 40; round++) {
        mscene ms;
        scm_scene *sc, *clone = NULL;
        scm_scene_def cdef = scm_scene_default_def();
        size_t state, p, m;
        random_mirror(&r, &ms);
        sc = make_scene(&ms, rng_next(&r));
        for (state = 0; state < 3; state++) {
            interior_state(&r, &ms, sc);
            for (p = 0; p < ms.n_points; p++, compared++) {
                check_point(&ms, sc, dl, p);
                check_jacobian(&ms, sc, dl, p);
            }
        }
        for (p = 0; p < ms.n_points; p++, tugs++)
            check_tug(&r, &ms, sc, dl, p, &converged);
        cdef.share_scratch = 1;
        expect_ok(scm_scene_clone(sc, &cdef, &clone, NULL));
        for (m = 0; m < ms.n_models; m++) { /* moved: the mirror too */
            double *pl = ms.models[m].placement;
            pl[0] = uniform(&r, -20, 20);
            pl[1] = uniform(&r, -20, 20);
            pl[2] = uniform(&r, -3, 3);
            expect_ok(scm_scene_set_placement(clone, m, pl[0], pl[1], pl[2], NULL));
        }
        interior_state(&r, &ms, clone);
        for (p = 0; p < ms.n_points; p++, compared++)
            check_point(&ms, clone, dl, p);
        for (p = 0; p < ms.n_points; p++, tugs++)
            check_tug(&r, &ms, clone, dl, p, &converged);
        scm_scene_destroy(clone);
        scm_scene_destroy(sc);
        free_mirror(&ms);
    }
    scm_display_list_destroy(dl);
    print_message("%zu points compared, %zu tugs, %zu converged\n", compared, tugs, converged);
    assert_true(converged > tugs / 2); /* the check above ran, most of the time */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_point_two_graphics_down),
        cmocka_unit_test(a_child_rides_the_sheet_as_drawn),
        cmocka_unit_test(chains_are_the_drawn_points),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
