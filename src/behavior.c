/* behavior.c: behaviours that drive scenes: oscillators, mass-springs,
 * squash and stretch. They plug into the scene as drivers (scene.h) and act
 * on factors, tug points and placements only. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "detmath.h"
#include "complex.h"
#include "scene.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

scm_oscillator_def scm_oscillator_default_def(void)
{
    scm_oscillator_def d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.period = 2.0;
    d.ping_pong = -1;
    return d;
}

/* The rule's name (docs/design.md); scm_oscillator_default_def stays for 0.1's hosts. */
scm_oscillator_def scm_oscillator_def_init(void)
{
    return scm_oscillator_default_def();
}

scm_mass_spring_def scm_mass_spring_default_def(void)
{
    scm_mass_spring_def d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.mass = 1.0;
    d.stiffness = 40.0;
    d.damping = 2.0;
    d.viscosity = 0.5;
    d.substep = 1.0 / 240.0;
    d.anchor_point = SCM_SCENE_NONE;
    return d;
}

/* The rule's name (docs/design.md); scm_mass_spring_default_def stays for 0.1's hosts. */
scm_mass_spring_def scm_mass_spring_def_init(void)
{
    return scm_mass_spring_default_def();
}

scm_squash_def scm_squash_default_def(void)
{
    scm_squash_def d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.squash = "squash";
    d.neutral = "neutral";
    d.stretch = "stretch";
    d.full_speed = 400.0;
    d.ground = 1e300;
    d.impact_time = 0.2;
    d.gravity = 980.0;
    d.restitution = 0.75;
    d.substep = 1.0 / 240.0;
    d.ground_point = SCM_SCENE_NONE;
    return d;
}

/* The rule's name (docs/design.md); scm_squash_default_def stays for 0.1's hosts. */
scm_squash_def scm_squash_def_init(void)
{
    return scm_squash_default_def();
}

enum { BEHAVIOR_OSCILLATOR, BEHAVIOR_MASS_SPRING, BEHAVIOR_SQUASH };

/* One behaviour: a driver of the scene. */
typedef struct sbehavior {
    int kind, disabled;
    char fault[192]; /* why the behaviour stopped itself, or "" */
    size_t factor, point, model;
    double *dense; /* scratch: one weight per symbol of the factor */
    /* oscillator */
    scm_oscillator_def osc;
    size_t *path, n_path;
    int closed;
    /* mass-spring */
    scm_mass_spring_def ms;
    double anchor[2], anchor_prev[2], pos[2], vel[2];
    /* squash and stretch */
    scm_squash_def sq;
    size_t sym_squash, sym_neutral, sym_stretch;
    double prev[2], sq_vel[2], impact_left;
} sbehavior;

static void free_behavior(void *self, const scm_allocator *a)
{
    sbehavior *b = self;
    scm__free(a, b->path);
    scm__free(a, b->dense);
    scm__free(a, b);
}

static scm_status run_behavior(void *self, scm_scene *sc, double now, double dt,
                               scm_error *err);

static scm_status clone_behavior(const void *self, scm_scene *to, void **out,
                                 scm_error *err);

static const scm__driver_ops behavior_ops = {SCM__PHASE_BEHAVIORS, run_behavior,
                                             free_behavior, clone_behavior};

/* The behaviour with its motion state, for a clone of its scene. */
static scm_status clone_behavior(const void *self, scm_scene *to, void **out,
                                 scm_error *err)
{
    const sbehavior *b = self;
    const scm_allocator *a = scm__scene_allocator(to);
    sbehavior *copy = scm__memdup(a, b, 1, sizeof *b);
    if (copy != NULL) {
        copy->path = scm__memdup(a, b->path, b->n_path, sizeof *b->path);
        copy->dense = b->dense == NULL ? NULL
                      : scm__memdup(a, b->dense, scm_complex_symbol_count(
                                    scm_scene_factor_complex(to, b->factor)), sizeof(double));
        if ((b->n_path > 0 && copy->path == NULL) || (b->dense != NULL && copy->dense == NULL)) {
            free_behavior(copy, a);
            copy = NULL;
        }
    }
    *out = copy;
    return copy ? SCM_OK : scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
}

size_t scm_scene_behavior_count(const scm_scene *sc)
{
    return scm__scene_driver_count(sc, &behavior_ops);
}

/* The behaviour b (a copy, with its arrays) handed to the scene, which
 * owns it from then on; *added is the scene's copy. */
static scm_status push_behavior(scm_scene *sc, const sbehavior *b, size_t *index,
                                sbehavior **added, const char *fn, scm_error *err)
{
    const scm_allocator *a = scm__scene_allocator(sc);
    sbehavior *copy = scm__calloc(a, 1, sizeof *copy);
    scm_status st;
    if (copy == NULL) {
        scm__free(a, b->path);
        scm__free(a, b->dense);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    *copy = *b;
    st = scm__scene_add_driver(sc, &behavior_ops, copy, err);
    if (st != SCM_OK)
        return scm__fail(err, st, "%s: out of memory", fn);
    if (index != NULL)
        *index = scm_scene_behavior_count(sc) - 1;
    if (added != NULL)
        *added = copy;
    return scm__ok(err);
}

/* The factor's dense-weight scratch, for behaviours that set a factor. */
static scm_status alloc_dense(scm_scene *sc, sbehavior *b, const char *fn, scm_error *err)
{
    size_t n = scm_complex_symbol_count(scm_scene_factor_complex(sc, b->factor));
    b->dense = scm__calloc(scm__scene_allocator(sc), n, sizeof(double));
    return b->dense ? SCM_OK : scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
}

/* Reads a def of the given size into `out` (defaults for missing fields). */
#define READ_DEF(out, in, deflt, fn, err)                                         \
    do {                                                                          \
        scm_status st_;                                                           \
        (out) = (deflt);                                                          \
        if ((st_ = scm__def_read(&(out), (in), sizeof(out), fn, err)) != SCM_OK)  \
            return st_;                                                           \
    } while (0)

/* ---- oscillator -------------------------------------------------------- */

static scm_status run_oscillator(scm_scene *sc, sbehavior *b, double t, scm_error *err);

/* The factor's ring or chain as a symbol sequence: every simplex an edge,
 * every symbol in at most two, connected. Returns the count, 0 if neither;
 * *closed tells a ring. */
static size_t own_path(const scm_complex *c, size_t *path, int *closed)
{
    size_t i, start = 0, n = 0, prev = SCM__NONE, cur, ends = 0;
    for (i = 0; i < c->n_simplices; i++)
        if (c->simplex_start[i + 1] - c->simplex_start[i] != 2)
            return 0;
    for (i = 0; i < c->n_symbols; i++) {
        size_t deg = c->incidence_start[i + 1] - c->incidence_start[i];
        if (deg > 2)
            return 0;
        if (deg == 1) {
            if (ends++ == 0)
                start = i;
        }
    }
    if (ends != 0 && ends != 2)
        return 0;
    *closed = ends == 0;
    cur = start;
    for (;;) {
        size_t k, next = SCM__NONE;
        path[n++] = cur;
        for (k = c->incidence_start[cur]; k < c->incidence_start[cur + 1]; k++) {
            size_t s = c->incidence[k], a = c->simplex_symbols[c->simplex_start[s]];
            size_t other = a == cur ? c->simplex_symbols[c->simplex_start[s] + 1] : a;
            if (other != prev && other != path[0]) {
                next = other;
                break;
            }
        }
        if (next == SCM__NONE || n == c->n_symbols)
            break;
        prev = cur;
        cur = next;
    }
    return n == c->n_symbols ? n : 0; /* a single cycle or path covers all */
}

scm_status scm_scene_add_oscillator(scm_scene *sc, size_t factor,
                                    const scm_oscillator_def *def, size_t *behavior,
                                    scm_error *err)
{
    static const char fn[] = "scm_scene_add_oscillator";
    sbehavior b;
    const scm_complex *c;
    const scm_allocator *a;
    size_t i, n;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (factor >= scm_scene_factor_count(sc))
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: factor %zu is out of range", fn,
                         factor);
    memset(&b, 0, sizeof b);
    READ_DEF(b.osc, def, scm_oscillator_default_def(), fn, err);
    if (!(b.osc.period >= SCM_BEHAVIOR_MIN_PERIOD && b.osc.period <= SCM_BEHAVIOR_MAX_VALUE))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: period %g is not in [%g, %g] "
                         "seconds", fn, b.osc.period, SCM_BEHAVIOR_MIN_PERIOD,
                         SCM_BEHAVIOR_MAX_VALUE);
    if (!(fabs(b.osc.phase) <= SCM_BEHAVIOR_MAX_VALUE))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: phase %g is not in [-%g, %g]",
                         fn, b.osc.phase, SCM_BEHAVIOR_MAX_VALUE, SCM_BEHAVIOR_MAX_VALUE);
    c = scm_scene_factor_complex(sc, factor);
    a = scm__scene_allocator(sc);
    b.kind = BEHAVIOR_OSCILLATOR;
    b.factor = factor;
    b.path = scm__calloc(a, c->n_symbols + 1, sizeof(size_t));
    if (b.path == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    if (b.osc.path == NULL) {
        n = own_path(c, b.path, &b.closed);
        if (n == 0) {
            scm__free(a, b.path);
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: factor '%s' is neither a "
                             "ring nor a chain; give a path", fn,
                             scm_scene_factor_name(sc, factor));
        }
    } else {
        n = b.osc.n_path;
        if (n < 2 || n > c->n_symbols + 1) {
            scm__free(a, b.path);
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: a path of %zu symbols (2 to "
                             "%zu)", fn, n, c->n_symbols + 1);
        }
        for (i = 0; i < n; i++) {
            scm_status st = scm_complex_symbol_index(c, b.osc.path[i] ? b.osc.path[i] : "",
                                                     &b.path[i], err);
            size_t pair[2];
            if (st == SCM_OK && i > 0) {
                pair[0] = b.path[i - 1];
                pair[1] = b.path[i];
                if (pair[0] == pair[1] ||
                    scm__complex_find_simplex(c, pair, 2, SCM__NONE) == SCM__NONE)
                    st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: path symbols %zu and "
                                   "%zu share no simplex", fn, i - 1, i);
            }
            if (st != SCM_OK) {
                scm__free(a, b.path);
                return scm__within(err, st, fn);
            }
        }
        b.closed = b.path[0] == b.path[n - 1];
        if (b.closed)
            n--; /* the last repeats the first */
    }
    if (b.osc.ping_pong == 0 && !b.closed) {
        /* Round a chain: the path closes back from its last symbol. */
        size_t pair[2];
        pair[0] = b.path[n - 1];
        pair[1] = b.path[0];
        if (scm__complex_find_simplex(c, pair, 2, SCM__NONE) == SCM__NONE) {
            scm__free(a, b.path);
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: the path's ends share no "
                             "simplex, so it cannot go round", fn);
        }
        b.closed = 1;
    }
    if (b.osc.ping_pong == -1)
        b.osc.ping_pong = !b.closed;
    b.n_path = n;
    {
        /* It acts from now: the factor shows its pose at the scene's time
         * at once, so the first frame does not jump. */
        sbehavior *added;
        scm_status st = alloc_dense(sc, &b, fn, err);
        if (st != SCM_OK) {
            scm__free(a, b.path);
            return st;
        }
        st = push_behavior(sc, &b, behavior, &added, fn, err);
        if (st == SCM_OK)
            st = run_oscillator(sc, added, scm_scene_time(sc), err);
        return st == SCM_OK ? scm__ok(err) : st;
    }
}

static scm_status run_oscillator(scm_scene *sc, sbehavior *b, double t, scm_error *err)
{
    size_t edges = b->closed ? b->n_path : b->n_path - 1, e, nsym;
    double cycles = b->osc.phase + t / b->osc.period, u, frac;
    cycles -= floor(cycles);
    if (b->osc.ping_pong) /* 0 -> 1 -> 0 over a cycle */
        u = (cycles < 0.5 ? 2 * cycles : 2 - 2 * cycles) * (double)edges;
    else
        u = cycles * (double)edges;
    e = (size_t)floor(u);
    if (e >= edges)
        e = edges - 1;
    frac = u - (double)e;
    nsym = scm_complex_symbol_count(scm_scene_factor_complex(sc, b->factor));
    memset(b->dense, 0, nsym * sizeof(double));
    b->dense[b->path[e]] += 1 - frac;
    b->dense[b->path[(e + 1) % b->n_path]] += frac;
    return scm__scene_drive_factor(sc, b->factor, b->dense, err);
}

/* ---- parameter bounds --------------------------------------------------- */

/* Fails naming `what` when v is not in [lo, hi] (NaN is in no range). */
static scm_status check_range(double v, double lo, double hi, const char *what,
                              const char *fn, scm_error *err)
{
    if (v >= lo && v <= hi)
        return SCM_OK;
    return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: %s %g is not in [%g, %g]", fn, what,
                     v, lo, hi);
}

/* Each value in its range, then what the integration needs of them
 * together (scm_behavior.h says the bounds): the first bad one named. */
static scm_status check_mass_spring(const scm_mass_spring_def *d, const char *fn,
                                    scm_error *err)
{
    const double big = SCM_BEHAVIOR_MAX_VALUE;
    scm_status st = SCM_OK;
    double stiff, damp;
    if (!(d->mass > 0))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: mass %g must be > 0", fn,
                         d->mass);
    if (st == SCM_OK)
        st = check_range(d->mass, 1 / big, big, "mass", fn, err);
    if (st == SCM_OK)
        st = check_range(d->stiffness, 0, big, "stiffness", fn, err);
    if (st == SCM_OK)
        st = check_range(d->damping, 0, big, "damping", fn, err);
    if (st == SCM_OK)
        st = check_range(d->viscosity, 0, big, "viscosity", fn, err);
    if (st == SCM_OK && !(d->substep > 0 && d->substep <= 0.1))
        st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: substep %g is not in (0, 0.1]", fn,
                       d->substep);
    if (st == SCM_OK && d->anchor_given &&
        !(fabs(d->anchor[0]) <= big && fabs(d->anchor[1]) <= big))
        st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: the given anchor (%g, %g) is not "
                       "finite within %g", fn, d->anchor[0], d->anchor[1], big);
    if (st != SCM_OK)
        return st;
    /* Symplectic Euler is stable while (w h)^2 < 4 and the explicit drag
     * h c / m < 2; one substep of each bounded by 1 leaves room for both
     * at once. */
    stiff = d->stiffness / d->mass * d->substep * d->substep;
    damp = (d->damping + d->viscosity) / d->mass * d->substep;
    if (!(stiff <= 1))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: stiffness %g is too stiff for "
                         "mass %g and substep %g (stiffness / mass * substep^2 is %g, at most "
                         "1)", fn, d->stiffness, d->mass, d->substep, stiff);
    if (!(damp <= 1))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: damping %g plus viscosity %g is "
                         "too much for mass %g and substep %g ((damping + viscosity) / mass * "
                         "substep is %g, at most 1)", fn, d->damping, d->viscosity, d->mass,
                         d->substep, damp);
    return SCM_OK;
}

static scm_status check_squash(const scm_squash_def *d, const char *fn, scm_error *err)
{
    const double big = SCM_BEHAVIOR_MAX_VALUE;
    scm_status st = check_range(d->full_speed, 1 / big, big, "full_speed", fn, err);
    if (st == SCM_OK)
        st = check_range(d->impact_time, 1 / big, big, "impact_time", fn, err);
    if (st == SCM_OK && !(d->substep > 0 && d->substep <= 0.1))
        st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: substep %g is not in (0, 0.1]", fn,
                       d->substep);
    if (st == SCM_OK)
        st = check_range(d->restitution, 0, 1, "restitution", fn, err);
    if (st == SCM_OK)
        st = check_range(d->gravity, -big, big, "gravity", fn, err);
    if (st == SCM_OK)
        st = check_range(d->velocity[0], -big, big, "velocity[0]", fn, err);
    if (st == SCM_OK)
        st = check_range(d->velocity[1], -big, big, "velocity[1]", fn, err);
    if (st == SCM_OK)
        st = check_range(d->radius, 0, big, "radius", fn, err);
    if (st == SCM_OK && isnan(d->ground)) /* 1e300 (no ground) and beyond are fine */
        st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: ground is NaN", fn);
    return st;
}

/* The behaviour stops itself, saying why (scm_scene_behavior_fault): its
 * state went where its integration cannot follow, and the scene goes on. */
static scm_status fault(sbehavior *b, const char *what, double t, const char *why)
{
    static const char *const kind[] = {"oscillator", "mass-spring", "squash and stretch"};
    b->disabled = 1;
    snprintf(b->fault, sizeof b->fault, "%s stopped at %.3f s: %s%s%.100s", kind[b->kind], t,
             what, why ? ": " : "", why ? why : "");
    return SCM_OK;
}

/* ---- mass-spring ------------------------------------------------------- */

scm_status scm_scene_add_mass_spring(scm_scene *sc, size_t tug_point,
                                     const scm_mass_spring_def *def, size_t *behavior,
                                     scm_error *err)
{
    static const char fn[] = "scm_scene_add_mass_spring";
    sbehavior b;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (tug_point >= scm_scene_tug_point_count(sc))
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: tug point %zu is out of range", fn,
                         tug_point);
    memset(&b, 0, sizeof b);
    READ_DEF(b.ms, def, scm_mass_spring_default_def(), fn, err);
    if ((st = check_mass_spring(&b.ms, fn, err)) != SCM_OK)
        return st;
    if (b.ms.anchor_point != SCM_SCENE_NONE &&
        (b.ms.anchor_point >= scm_scene_tug_point_count(sc) || b.ms.anchor_point == tug_point))
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: anchor_point %zu is not another "
                         "scene tug point (the mass is on %zu; %zu tug points)", fn,
                         b.ms.anchor_point, tug_point, scm_scene_tug_point_count(sc));
    b.kind = BEHAVIOR_MASS_SPRING;
    b.point = tug_point;
    st = scm_scene_tug_point_position(sc, tug_point, b.pos, err);
    if (st != SCM_OK)
        return scm__within(err, st, fn);
    b.anchor[0] = b.ms.anchor_given ? b.ms.anchor[0] : b.pos[0];
    b.anchor[1] = b.ms.anchor_given ? b.ms.anchor[1] : b.pos[1];
    if (b.ms.anchor_point != SCM_SCENE_NONE &&
        (st = scm_scene_tug_point_position(sc, b.ms.anchor_point, b.anchor, err)) != SCM_OK)
        return scm__within(err, st, fn);
    b.anchor_prev[0] = b.anchor[0];
    b.anchor_prev[1] = b.anchor[1];
    return push_behavior(sc, &b, behavior, NULL, fn, err);
}

/* Behaviour i, when it is a mass-spring (else NULL and an error). */
static sbehavior *mass_spring(const scm_scene *sc, size_t i, const char *fn, scm_error *err)
{
    sbehavior *b = sc ? scm__scene_driver(sc, &behavior_ops, i) : NULL;
    if (sc == NULL)
        scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: argument 'scene' is NULL", fn);
    else if (b == NULL || b->kind != BEHAVIOR_MASS_SPRING)
        scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: behaviour %zu is not a mass-spring", fn,
                  i);
    return b != NULL && b->kind == BEHAVIOR_MASS_SPRING ? b : NULL;
}

scm_status scm_scene_set_anchor(scm_scene *sc, size_t i, double x, double y, scm_error *err)
{
    static const char fn[] = "scm_scene_set_anchor";
    sbehavior *b = mass_spring(sc, i, fn, err);
    if (b == NULL)
        return SCM_ERR_INVALID_ARGUMENT; /* the only way it fails */
    if (!isfinite(x) || !isfinite(y))
        return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: anchor (%g, %g)", fn, x, y);
    b->anchor[0] = x;
    b->anchor[1] = y;
    return scm__ok(err);
}

scm_status scm_scene_get_mass(const scm_scene *sc, size_t i, double position[2],
                              double velocity[2], scm_error *err)
{
    static const char fn[] = "scm_scene_get_mass";
    const sbehavior *b = mass_spring(sc, i, fn, err);
    if (b == NULL)
        return SCM_ERR_INVALID_ARGUMENT; /* the only way it fails */
    if (position != NULL)
        memcpy(position, b->pos, 2 * sizeof(double));
    if (velocity != NULL)
        memcpy(velocity, b->vel, 2 * sizeof(double));
    return scm__ok(err);
}

/* Symplectic Euler: velocity from the forces, then position; then the tug
 * point follows the mass and the mass stays where the point could go (its
 * velocity from the distance actually moved), so the model's reach acts as
 * a constraint. */
static scm_status run_mass_spring(scm_scene *sc, sbehavior *b, double now, double dt,
                                  scm_error *err)
{
    const scm_mass_spring_def *d = &b->ms;
    size_t steps = (size_t)ceil(dt / d->substep - 1e-9), k;
    double h = dt / (double)(steps ? steps : 1), anchor_vel[2];
    if (d->anchor_point != SCM_SCENE_NONE) {
        scm_status st = scm_scene_tug_point_position(sc, d->anchor_point, b->anchor, err);
        if (st != SCM_OK)
            return st;
    }
    anchor_vel[0] = (b->anchor[0] - b->anchor_prev[0]) / dt;
    anchor_vel[1] = (b->anchor[1] - b->anchor_prev[1]) / dt;
    b->anchor_prev[0] = b->anchor[0];
    b->anchor_prev[1] = b->anchor[1];
    for (k = 0; k < steps; k++) {
        double f[2], before[2], vel[2], pos[2], got[2];
        size_t i;
        scm_status st;
        scm_error tug_err;
        for (i = 0; i < 2; i++) {
            f[i] = d->stiffness * (b->anchor[i] - b->pos[i]) -
                   d->damping * (b->vel[i] - anchor_vel[i]) - d->viscosity * b->vel[i];
            vel[i] = b->vel[i] + h * f[i] / d->mass;
            before[i] = b->pos[i];
            pos[i] = b->pos[i] + h * vel[i];
        }
        /* An anchor moved absurdly far: the mass stays where it was. */
        if (!(isfinite(pos[0]) && isfinite(pos[1]) && isfinite(vel[0]) && isfinite(vel[1])))
            return fault(b, "its mass's position or velocity went non-finite", now, NULL);
        st = scm__scene_tug(sc, b->point, pos, NULL, 0, NULL, NULL, got, &tug_err);
        if (st == SCM_ERR_NO_MEMORY)
            return scm__fail(err, st, "%s", tug_err.message);
        if (st != SCM_OK)
            return fault(b, "its tug point could not follow the mass", now, tug_err.message);
        for (i = 0; i < 2; i++) {
            b->vel[i] = (got[i] - before[i]) / h;
            b->pos[i] = got[i];
        }
    }
    return SCM_OK;
}

/* ---- squash and stretch ------------------------------------------------ */

/* Where the flight is: a ballistic model's placement (which the behaviour
 * moves), else the model's origin in the scene (placed by the host or
 * carried by what it rides on). */
static scm_status flight_position(const scm_scene *sc, const sbehavior *b, double *xy,
                                  scm_error *err)
{
    double t[6];
    scm_status st = b->sq.ballistic ? scm_scene_get_placement(sc, b->model, t, err)
                                    : scm_scene_model_transform(sc, b->model, t, err);
    if (st != SCM_OK)
        return st;
    xy[0] = b->sq.ballistic ? t[0] : t[4];
    xy[1] = b->sq.ballistic ? t[1] : t[5];
    return SCM_OK;
}

scm_status scm_scene_add_squash_stretch(scm_scene *sc, size_t model, size_t factor,
                                        const scm_squash_def *def, size_t *behavior,
                                        scm_error *err)
{
    static const char fn[] = "scm_scene_add_squash_stretch";
    sbehavior b;
    const scm_complex *c;
    size_t i, pair[2];
    scm_status st;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (model >= scm_scene_model_count(sc) || factor >= scm_scene_factor_count(sc))
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: model %zu or factor %zu is out of "
                         "range", fn, model, factor);
    memset(&b, 0, sizeof b);
    READ_DEF(b.sq, def, scm_squash_default_def(), fn, err);
    if ((st = check_squash(&b.sq, fn, err)) != SCM_OK)
        return st;
    c = scm_scene_factor_complex(sc, factor);
    st = scm_complex_symbol_index(c, b.sq.squash ? b.sq.squash : "", &b.sym_squash, err);
    if (st == SCM_OK)
        st = scm_complex_symbol_index(c, b.sq.neutral ? b.sq.neutral : "", &b.sym_neutral,
                                      err);
    if (st == SCM_OK)
        st = scm_complex_symbol_index(c, b.sq.stretch ? b.sq.stretch : "", &b.sym_stretch,
                                      err);
    if (st != SCM_OK)
        return scm__fail(err, st, "%s: factor '%s' lacks the squash, neutral or stretch "
                         "symbol", fn, scm_scene_factor_name(sc, factor));
    for (i = 0; i < 2; i++) { /* squash - neutral and neutral - stretch share simplices */
        pair[0] = b.sym_neutral;
        pair[1] = i == 0 ? b.sym_squash : b.sym_stretch;
        if (scm__complex_find_simplex(c, pair, 2, SCM__NONE) == SCM__NONE)
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: factor '%s': neutral and %s "
                             "share no simplex", fn, scm_scene_factor_name(sc, factor),
                             i == 0 ? "squash" : "stretch");
    }
    b.kind = BEHAVIOR_SQUASH;
    b.model = model;
    b.factor = factor;
    if (b.sq.ground_point != SCM_SCENE_NONE &&
        b.sq.ground_point >= scm_scene_tug_point_count(sc))
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: ground_point %zu is out of range "
                         "(%zu tug points)", fn, b.sq.ground_point,
                         scm_scene_tug_point_count(sc));
    st = flight_position(sc, &b, b.prev, err);
    if (st != SCM_OK)
        return st;
    b.sq_vel[0] = b.sq.velocity[0];
    b.sq_vel[1] = b.sq.velocity[1];
    st = alloc_dense(sc, &b, fn, err);
    return st == SCM_OK ? push_behavior(sc, &b, behavior, NULL, fn, err) : st;
}

static scm_status run_squash(scm_scene *sc, sbehavior *b, double now, double dt,
                             scm_error *err)
{
    const scm_squash_def *d = &b->sq;
    double place[3], speed, amount;
    size_t nsym = scm_complex_symbol_count(scm_scene_factor_complex(sc, b->factor));
    size_t steps = (size_t)ceil(dt / d->substep - 1e-9), k;
    double h = dt / (double)(steps ? steps : 1), ground = d->ground;
    scm_status st = SCM_OK;
    if (d->ground_point != SCM_SCENE_NONE) {
        double xy[2];
        st = scm_scene_tug_point_position(sc, d->ground_point, xy, err);
        ground = xy[1];
    }
    if (st != SCM_OK)
        return st;
    scm_scene_get_placement(sc, b->model, place, NULL);
    if (!d->ballistic) { /* moved by the host or by what it rides on: read the flight */
        double vy_before = b->sq_vel[1], pos[2], lowest;
        if ((st = flight_position(sc, b, pos, err)) != SCM_OK)
            return st;
        b->sq_vel[0] = (pos[0] - b->prev[0]) / dt;
        b->sq_vel[1] = (pos[1] - b->prev[1]) / dt;
        /* The fall turned this step: the lowest point was the last one or
         * this one (a host's frames rarely rest on the ground line). */
        lowest = pos[1] > b->prev[1] ? pos[1] : b->prev[1];
        if (lowest + d->radius >= ground && vy_before > 0 && b->sq_vel[1] <= 0)
            b->impact_left = d->impact_time;
        else if (b->impact_left > 0)
            b->impact_left -= dt;
        b->prev[0] = pos[0];
        b->prev[1] = pos[1];
    } else {
        for (k = 0; k < steps; k++) {
            b->sq_vel[1] += d->gravity * h;
            place[0] += b->sq_vel[0] * h;
            place[1] += b->sq_vel[1] * h;
            if (place[1] + d->radius > ground && b->sq_vel[1] > 0) {
                place[1] = ground - d->radius;
                if (b->sq_vel[1] > 2 * fabs(d->gravity) * h) {
                    b->sq_vel[1] = -b->sq_vel[1] * d->restitution;
                    b->impact_left = d->impact_time;
                } else { /* no faster than two substeps of gravity: at rest */
                    b->sq_vel[1] = 0;
                    if (b->impact_left > 0)
                        b->impact_left -= h;
                }
            } else if (b->impact_left > 0) {
                b->impact_left -= h;
            }
        }
        /* A flight thrown past what doubles hold: the model stays put. */
        if (!(isfinite(place[0]) && isfinite(place[1]) && isfinite(b->sq_vel[1])))
            return fault(b, "its flight went non-finite", now, NULL);
        b->prev[0] = place[0];
        b->prev[1] = place[1];
    }
    speed = sqrt(b->sq_vel[0] * b->sq_vel[0] + b->sq_vel[1] * b->sq_vel[1]);
    memset(b->dense, 0, nsym * sizeof(double));
    if (b->impact_left > 0) { /* squashed, easing back to neutral */
        amount = b->impact_left / d->impact_time;
        b->dense[b->sym_squash] = amount;
        b->dense[b->sym_neutral] = 1 - amount;
        place[2] = 0; /* flat against the ground */
    } else {
        amount = speed / d->full_speed;
        amount = amount > 1 ? 1 : amount;
        b->dense[b->sym_stretch] = amount;
        b->dense[b->sym_neutral] = 1 - amount;
        if (speed > 1e-9) /* the model's y axis along the flight */
            place[2] = scm__atan2(b->sq_vel[1], b->sq_vel[0]) - M_PI / 2;
    }
    st = scm_scene_set_placement(sc, b->model, place[0], place[1], place[2], err);
    return st == SCM_OK ? scm__scene_drive_factor(sc, b->factor, b->dense, err) : st;
}

static scm_status run_behavior(void *self, scm_scene *sc, double now, double dt,
                               scm_error *err)
{
    sbehavior *b = self;
    if (b->disabled)
        return SCM_OK;
    switch (b->kind) {
    case BEHAVIOR_OSCILLATOR:
        return run_oscillator(sc, b, now, err);
    case BEHAVIOR_MASS_SPRING:
        return run_mass_spring(sc, b, now, dt, err);
    default:
        return run_squash(sc, b, now, dt, err);
    }
}

scm_status scm_scene_enable_behavior(scm_scene *sc, size_t i, int enabled, scm_error *err)
{
    static const char fn[] = "scm_scene_enable_behavior";
    sbehavior *b;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    b = scm__scene_driver(sc, &behavior_ops, i);
    if (b == NULL)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: behaviour %zu is out of range (%zu "
                         "behaviours)", fn, i, scm_scene_behavior_count(sc));
    if (enabled && b->disabled && b->kind == BEHAVIOR_MASS_SPRING) {
        /* At rest where the point is: the model may have been tugged. */
        scm_status st = scm_scene_tug_point_position(sc, b->point, b->pos, err);
        if (st != SCM_OK)
            return st;
        b->vel[0] = b->vel[1] = 0;
        b->anchor_prev[0] = b->anchor[0]; /* the anchor at rest too */
        b->anchor_prev[1] = b->anchor[1];
    }
    b->disabled = !enabled;
    if (enabled)
        b->fault[0] = '\0';
    return scm__ok(err);
}

const char *scm_scene_behavior_fault(const scm_scene *sc, size_t i)
{
    const sbehavior *b = sc ? scm__scene_driver(sc, &behavior_ops, i) : NULL;
    return b != NULL && b->fault[0] != '\0' ? b->fault : NULL;
}
