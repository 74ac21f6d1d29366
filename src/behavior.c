/* behavior.c: behaviours that drive scenes: oscillators, mass-springs,
 * squash and stretch. They act on factors and tug points only. */
#include <math.h>
#include <string.h>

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
    return d;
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
    return d;
}

size_t scm_scene_behavior_count(const scm_scene *sc) { return sc ? sc->n_behaviors : 0; }

void scm__scene_free_behaviors(scm_scene *sc)
{
    size_t i;
    for (i = 0; i < sc->n_behaviors; i++)
        scm__free(&sc->alloc, sc->behaviors[i].path);
    scm__free(&sc->alloc, sc->behaviors);
}

static scm_status push_behavior(scm_scene *sc, sbehavior *b, size_t *index, const char *fn,
                                scm_error *err)
{
    if (!scm__grow(&sc->alloc, (void **)&sc->behaviors, &sc->behaviors_cap, sc->n_behaviors,
                   sizeof *b))
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    sc->behaviors[sc->n_behaviors] = *b;
    if (index != NULL)
        *index = sc->n_behaviors;
    sc->n_behaviors++;
    return scm__ok(err);
}

/* Reads a def of the given size into `out` (defaults for missing fields). */
#define READ_DEF(out, in, deflt, fn, err)                                         \
    do {                                                                          \
        (out) = (deflt);                                                          \
        if ((in) != NULL) {                                                       \
            scm_status st_ = scm__check_def((in)->struct_size, sizeof(size_t),    \
                                            sizeof *(in), fn, err);               \
            if (st_ != SCM_OK)                                                    \
                return st_;                                                       \
            memcpy(&(out), (in), (in)->struct_size);                              \
            (out).struct_size = sizeof(out);                                      \
        }                                                                         \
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
    size_t i, n;
    SCM__CHECK_ARG(err, fn, sc);
    if (factor >= sc->n_factors)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: factor %zu is out of range", fn,
                         factor);
    memset(&b, 0, sizeof b);
    READ_DEF(b.osc, def, scm_oscillator_default_def(), fn, err);
    if (!(b.osc.period > 0) || !isfinite(b.osc.period) || !isfinite(b.osc.phase))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: period %g or phase %g", fn,
                         b.osc.period, b.osc.phase);
    c = sc->factors[factor].complex;
    b.kind = BEHAVIOR_OSCILLATOR;
    b.factor = factor;
    b.path = scm__calloc(&sc->alloc, c->n_symbols + 1, sizeof(size_t));
    if (b.path == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    if (b.osc.path == NULL) {
        n = own_path(c, b.path, &b.closed);
        if (n == 0) {
            scm__free(&sc->alloc, b.path);
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: factor '%s' is neither a "
                             "ring nor a chain; give a path", fn, sc->factors[factor].name);
        }
    } else {
        n = b.osc.n_path;
        if (n < 2 || n > c->n_symbols + 1) {
            scm__free(&sc->alloc, b.path);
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
                scm__free(&sc->alloc, b.path);
                return st;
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
            scm__free(&sc->alloc, b.path);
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
        scm_status st = push_behavior(sc, &b, behavior, fn, err);
        if (st == SCM_OK)
            st = run_oscillator(sc, &sc->behaviors[sc->n_behaviors - 1], sc->time, err);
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
    nsym = scm_complex_symbol_count(sc->factors[b->factor].complex);
    memset(sc->dense, 0, nsym * sizeof(double));
    sc->dense[b->path[e]] += 1 - frac;
    sc->dense[b->path[(e + 1) % b->n_path]] += frac;
    sc->factors[b->factor].driven = 1;
    return scm__scene_set_dense(sc, b->factor, sc->dense, err);
}

/* ---- mass-spring ------------------------------------------------------- */

scm_status scm_scene_add_mass_spring(scm_scene *sc, size_t tug_point,
                                     const scm_mass_spring_def *def, size_t *behavior,
                                     scm_error *err)
{
    static const char fn[] = "scm_scene_add_mass_spring";
    sbehavior b;
    scm_status st;
    SCM__CHECK_ARG(err, fn, sc);
    if (tug_point >= sc->n_points)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: tug point %zu is out of range", fn,
                         tug_point);
    memset(&b, 0, sizeof b);
    READ_DEF(b.ms, def, scm_mass_spring_default_def(), fn, err);
    if (!(b.ms.mass > 0) || !(b.ms.stiffness >= 0) || !(b.ms.damping >= 0) ||
        !(b.ms.viscosity >= 0) || !(b.ms.substep > 0 && b.ms.substep <= 0.1) ||
        !isfinite(b.ms.mass + b.ms.stiffness + b.ms.damping + b.ms.viscosity))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: mass %g must be > 0, stiffness "
                         "%g, damping %g, viscosity %g >= 0, substep %g in (0, 0.1]", fn,
                         b.ms.mass, b.ms.stiffness, b.ms.damping, b.ms.viscosity,
                         b.ms.substep);
    b.kind = BEHAVIOR_MASS_SPRING;
    b.point = tug_point;
    st = scm_scene_tug_point_position(sc, tug_point, b.pos, err);
    if (st != SCM_OK)
        return st;
    b.anchor[0] = b.anchor_prev[0] = b.pos[0];
    b.anchor[1] = b.anchor_prev[1] = b.pos[1];
    return push_behavior(sc, &b, behavior, fn, err);
}

static scm_status check_behavior(const scm_scene *sc, size_t i, int kind, const char *fn,
                                 scm_error *err)
{
    SCM__CHECK_ARG(err, fn, sc);
    if (i >= sc->n_behaviors || sc->behaviors[i].kind != kind)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: behaviour %zu is not a "
                         "mass-spring", fn, i);
    return SCM_OK;
}

scm_status scm_scene_set_anchor(scm_scene *sc, size_t i, double x, double y, scm_error *err)
{
    static const char fn[] = "scm_scene_set_anchor";
    scm_status st = check_behavior(sc, i, BEHAVIOR_MASS_SPRING, fn, err);
    if (st != SCM_OK)
        return st;
    if (!isfinite(x) || !isfinite(y))
        return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: anchor (%g, %g)", fn, x, y);
    sc->behaviors[i].anchor[0] = x;
    sc->behaviors[i].anchor[1] = y;
    return scm__ok(err);
}

scm_status scm_scene_get_mass(const scm_scene *sc, size_t i, double position[2],
                              double velocity[2], scm_error *err)
{
    static const char fn[] = "scm_scene_get_mass";
    scm_status st = check_behavior(sc, i, BEHAVIOR_MASS_SPRING, fn, err);
    if (st != SCM_OK)
        return st;
    if (position != NULL)
        memcpy(position, sc->behaviors[i].pos, 2 * sizeof(double));
    if (velocity != NULL)
        memcpy(velocity, sc->behaviors[i].vel, 2 * sizeof(double));
    return scm__ok(err);
}

/* Symplectic Euler: velocity from the forces, then position; then the tug
 * point follows the mass and the mass stays where the point could go (its
 * velocity from the distance actually moved), so the model's reach acts as
 * a constraint. */
static scm_status run_mass_spring(scm_scene *sc, sbehavior *b, double dt, scm_error *err)
{
    const scm_mass_spring_def *d = &b->ms;
    size_t steps = (size_t)ceil(dt / d->substep - 1e-9), k;
    double h = dt / (double)(steps ? steps : 1), anchor_vel[2];
    anchor_vel[0] = (b->anchor[0] - b->anchor_prev[0]) / dt;
    anchor_vel[1] = (b->anchor[1] - b->anchor_prev[1]) / dt;
    b->anchor_prev[0] = b->anchor[0];
    b->anchor_prev[1] = b->anchor[1];
    for (k = 0; k < steps; k++) {
        double f[2], before[2], got[2];
        size_t i;
        scm_status st;
        for (i = 0; i < 2; i++) {
            f[i] = d->stiffness * (b->anchor[i] - b->pos[i]) -
                   d->damping * (b->vel[i] - anchor_vel[i]) - d->viscosity * b->vel[i];
            b->vel[i] += h * f[i] / d->mass;
            before[i] = b->pos[i];
            b->pos[i] += h * b->vel[i];
        }
        st = scm__scene_tug(sc, b->point, b->pos, NULL, 0, NULL, NULL, err);
        if (st == SCM_OK)
            st = scm_scene_tug_point_position(sc, b->point, got, err);
        if (st != SCM_OK)
            return st;
        for (i = 0; i < 2; i++) {
            b->vel[i] = (got[i] - before[i]) / h;
            b->pos[i] = got[i];
        }
    }
    return SCM_OK;
}

/* ---- squash and stretch ------------------------------------------------ */

scm_status scm_scene_add_squash_stretch(scm_scene *sc, size_t model, size_t factor,
                                        const scm_squash_def *def, size_t *behavior,
                                        scm_error *err)
{
    static const char fn[] = "scm_scene_add_squash_stretch";
    sbehavior b;
    const scm_complex *c;
    size_t i, pair[2];
    scm_status st;
    SCM__CHECK_ARG(err, fn, sc);
    if (model >= sc->n_models || factor >= sc->n_factors)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: model %zu or factor %zu is out of "
                         "range", fn, model, factor);
    memset(&b, 0, sizeof b);
    READ_DEF(b.sq, def, scm_squash_default_def(), fn, err);
    if (!(b.sq.full_speed > 0) || !(b.sq.impact_time > 0) || !(b.sq.substep > 0) ||
        !(b.sq.restitution >= 0 && b.sq.restitution <= 1) || !isfinite(b.sq.gravity) ||
        !isfinite(b.sq.velocity[0]) || !isfinite(b.sq.velocity[1]) || !(b.sq.radius >= 0))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: full_speed, impact_time and "
                         "substep must be > 0, restitution in [0, 1]", fn);
    c = sc->factors[factor].complex;
    st = scm_complex_symbol_index(c, b.sq.squash ? b.sq.squash : "", &b.sym_squash, err);
    if (st == SCM_OK)
        st = scm_complex_symbol_index(c, b.sq.neutral ? b.sq.neutral : "", &b.sym_neutral,
                                      err);
    if (st == SCM_OK)
        st = scm_complex_symbol_index(c, b.sq.stretch ? b.sq.stretch : "", &b.sym_stretch,
                                      err);
    if (st != SCM_OK)
        return scm__fail(err, st, "%s: factor '%s' lacks the squash, neutral or stretch "
                         "symbol", fn, sc->factors[factor].name);
    for (i = 0; i < 2; i++) { /* squash - neutral and neutral - stretch share simplices */
        pair[0] = b.sym_neutral;
        pair[1] = i == 0 ? b.sym_squash : b.sym_stretch;
        if (scm__complex_find_simplex(c, pair, 2, SCM__NONE) == SCM__NONE)
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: factor '%s': neutral and %s "
                             "share no simplex", fn, sc->factors[factor].name,
                             i == 0 ? "squash" : "stretch");
    }
    b.kind = BEHAVIOR_SQUASH;
    b.model = model;
    b.factor = factor;
    b.prev[0] = sc->models[model].placement[0];
    b.prev[1] = sc->models[model].placement[1];
    b.sq_vel[0] = b.sq.velocity[0];
    b.sq_vel[1] = b.sq.velocity[1];
    return push_behavior(sc, &b, behavior, fn, err);
}

static scm_status run_squash(scm_scene *sc, sbehavior *b, double dt, scm_error *err)
{
    const scm_squash_def *d = &b->sq;
    double *place = sc->models[b->model].placement, speed, amount;
    size_t nsym = scm_complex_symbol_count(sc->factors[b->factor].complex);
    size_t steps = (size_t)ceil(dt / d->substep - 1e-9), k;
    double h = dt / (double)(steps ? steps : 1);
    if (!d->ballistic) { /* the host moved it: read the flight */
        double vy_before = b->sq_vel[1];
        b->sq_vel[0] = (place[0] - b->prev[0]) / dt;
        b->sq_vel[1] = (place[1] - b->prev[1]) / dt;
        if (place[1] + d->radius >= d->ground && vy_before > 0 && b->sq_vel[1] <= 0)
            b->impact_left = d->impact_time;
        else if (b->impact_left > 0)
            b->impact_left -= dt;
    } else {
        for (k = 0; k < steps; k++) {
            b->sq_vel[1] += d->gravity * h;
            place[0] += b->sq_vel[0] * h;
            place[1] += b->sq_vel[1] * h;
            if (place[1] + d->radius > d->ground && b->sq_vel[1] > 0) {
                place[1] = d->ground - d->radius;
                b->sq_vel[1] = -b->sq_vel[1] * d->restitution;
                b->impact_left = d->impact_time;
            } else if (b->impact_left > 0) {
                b->impact_left -= h;
            }
        }
    }
    b->prev[0] = place[0];
    b->prev[1] = place[1];
    speed = sqrt(b->sq_vel[0] * b->sq_vel[0] + b->sq_vel[1] * b->sq_vel[1]);
    memset(sc->dense, 0, nsym * sizeof(double));
    if (b->impact_left > 0) { /* squashed, easing back to neutral */
        amount = b->impact_left / d->impact_time;
        sc->dense[b->sym_squash] = amount;
        sc->dense[b->sym_neutral] = 1 - amount;
        place[2] = 0; /* flat against the ground */
    } else {
        amount = speed / d->full_speed;
        amount = amount > 1 ? 1 : amount;
        sc->dense[b->sym_stretch] = amount;
        sc->dense[b->sym_neutral] = 1 - amount;
        if (speed > 1e-9) /* the model's y axis along the flight */
            place[2] = atan2(b->sq_vel[1], b->sq_vel[0]) - M_PI / 2;
    }
    sc->factors[b->factor].driven = 1;
    return scm__scene_set_dense(sc, b->factor, sc->dense, err);
}

scm_status scm__scene_run_behaviors(scm_scene *sc, double dt, scm_error *err)
{
    size_t i;
    for (i = 0; i < sc->n_behaviors; i++) {
        sbehavior *b = &sc->behaviors[i];
        scm_status st = SCM_OK;
        switch (b->kind) {
        case BEHAVIOR_OSCILLATOR:
            st = run_oscillator(sc, b, sc->time + dt, err);
            break;
        case BEHAVIOR_MASS_SPRING:
            st = run_mass_spring(sc, b, dt, err);
            break;
        case BEHAVIOR_SQUASH:
            st = run_squash(sc, b, dt, err);
            break;
        }
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}
