/* s1xs2: the paper's example state space S1 x S2 (section 2.3), driven.
 *
 * S1 = {o,p,q,r} with simplices {o,p,q}, {q,r}; S2 = {u,v,w} with {u,v},
 * {v,w}. A model with two parameters (the x, y of a point) gets one
 * configuration per vertex, twelve in all; the program evaluates the map at
 * the paper's states and along a path through all four zones, then tugs the
 * point: drags it, as a mouse would, to places that only other zones reach.
 *
 * Build against an installed libscm with:
 *     cc s1xs2.c $(pkg-config --cflags --libs scm) -o s1xs2
 */
#include <stdio.h>

#include <scm/scm.h>

static int check(scm_status st, const scm_error *err)
{
    if (st != SCM_OK)
        fprintf(stderr, "s1xs2: %s: %s\n", scm_status_name(st), err->message);
    return st == SCM_OK;
}

static scm_complex *chain_or_triangle(const char *const *symbols, size_t n_symbols,
                                      const size_t *sizes, const char *const *members,
                                      size_t n_simplices, scm_error *err)
{
    scm_complex *c = NULL;
    if (!check(scm_complex_create_named(NULL, n_symbols, symbols, n_simplices, sizes,
                                        members, &c, err),
               err))
        return NULL;
    return c;
}

static void print_state_and_point(const scm_state *state, const scm_model *model)
{
    double w[7], x[2];
    size_t i;
    scm_error err;
    scm_state_get_weights(state, w, 7, &err);
    scm_model_eval(model, state, x, 2, &err);
    printf("  (");
    for (i = 0; i < 7; i++)
        printf("%s%.4f", i == 0 ? "" : (i == 4 ? "; " : ", "), w[i]);
    printf(")  zone %zu  ->  x = %8.4f, y = %8.4f\n", scm_state_zone(state), x[0], x[1]);
}

int main(void)
{
    static const char *const s1_symbols[] = {"o", "p", "q", "r"};
    static const char *const s1_members[] = {"o", "p", "q", "q", "r"};
    static const size_t s1_sizes[] = {3, 2};
    static const char *const s2_symbols[] = {"u", "v", "w"};
    static const char *const s2_members[] = {"u", "v", "v", "w"};
    static const size_t s2_sizes[] = {2, 2};
    static const char *const params[] = {"x", "y"};
    /* x[a][b]: S1 spreads points along x, S2 lifts them along y, and the
     * corner (r, w) is pulled aside, so the map is visibly bilinear. */
    static const double configs[12][2] = {
        {0, 0}, {0, 1}, {0, 2},       /* o x {u,v,w} */
        {1, 0}, {1, 1}, {1, 2},       /* p */
        {2, 0}, {2, 1}, {2, 2},       /* q */
        {3, 0}, {3, 1}, {4.5, 3},     /* r */
    };
    const double paper_state[] = {0.25, 0.5, 0.25, 0.0, 3.0 / 7.0, 4.0 / 7.0, 0.0};
    const double paper_vertex[] = {0, 0, 1, 0, 0, 1, 0};
    scm_error err;
    scm_complex *factors[2] = {NULL, NULL};
    scm_space *space = NULL;
    scm_model *model = NULL;
    scm_state *state = NULL;
    /* S2 u->v, S1 o->q, q->r, S2 v->w, S1 r->q, q->p: zones 0, 2, 3, 1. */
    static const struct { size_t factor, from, to; } legs[] = {
        {1, 0, 1}, {0, 0, 2}, {0, 2, 3}, {1, 1, 2}, {0, 3, 2}, {0, 2, 1},
    };
    /* Where to drag the point: all inside the image, in zones 0, 1, 2, 3;
     * each drag crosses a zone boundary. */
    static const double drags[][2] = {{1.5, 0.5}, {2.0, 1.5}, {2.8, 0.4}, {4.0, 2.5}};
    scm_tugger *tugger = NULL;
    size_t leg;
    int ok = 0, step;

    printf("libscm %s: the paper's S1 x S2\n", scm_version_string());
    factors[0] = chain_or_triangle(s1_symbols, 4, s1_sizes, s1_members, 2, &err);
    factors[1] = chain_or_triangle(s2_symbols, 3, s2_sizes, s2_members, 2, &err);
    if (factors[0] == NULL || factors[1] == NULL)
        goto done;
    if (!check(scm_space_create(NULL, 2, factors, NULL, &space, &err), &err) ||
        !check(scm_model_create(NULL, space, 2, params, &model, &err), &err) ||
        !check(scm_model_set_vertices(model, &configs[0][0], 24, &err), &err) ||
        !check(scm_state_create(NULL, space, &state, &err), &err))
        goto done;
    printf("%zu vertices, %zu zones\n", scm_space_vertex_count(space),
           scm_space_zone_count(space));

    printf("the paper's states:\n");
    if (!check(scm_state_set_weights(state, paper_state, 7, &err), &err))
        goto done;
    print_state_and_point(state, model);
    if (!check(scm_state_set_weights(state, paper_vertex, 7, &err), &err))
        goto done;
    print_state_and_point(state, model);

    printf("driving one factor at a time through all four zones:\n");
    if (!check(scm_state_set_vertex_index(state, 0, &err), &err))
        goto done;
    print_state_and_point(state, model);
    for (leg = 0; leg < sizeof legs / sizeof legs[0]; leg++) {
        /* Slide the weight of one factor from one symbol to another. */
        for (step = 1; step <= 2; step++) {
            double w[4] = {0}, t = step / 2.0;
            size_t f = legs[leg].factor, n = f == 0 ? 4 : 3;
            w[legs[leg].from] = 1 - t;
            w[legs[leg].to] = t;
            if (!check(scm_state_set_factor_weights(state, f, w, n, &err), &err))
                goto done;
            print_state_and_point(state, model);
        }
    }

    printf("tugging the point from (0, 0), ten drags a move:\n");
    if (!check(scm_tugger_create(NULL, space, 2, &tugger, &err), &err) ||
        !check(scm_state_set_vertex_index(state, 0, &err), &err))
        goto done;
    for (leg = 0; leg < sizeof drags / sizeof drags[0]; leg++) {
        static const size_t xy[] = {0, 1};
        double from[2], goal[2];
        scm_tug_report report = scm_tug_report_init();
        scm_model_eval(model, state, from, 2, &err);
        for (step = 1; step <= 10; step++) {
            goal[0] = from[0] + (drags[leg][0] - from[0]) * step / 10.0;
            goal[1] = from[1] + (drags[leg][1] - from[1]) * step / 10.0;
            if (!check(scm_tugger_tug_params(tugger, state, model, xy, 2, goal, NULL, NULL,
                                             &report, &err),
                       &err))
                goto done;
        }
        printf("  to (%.2f, %.2f): residual %.1e,", drags[leg][0], drags[leg][1],
               report.residual_after);
        print_state_and_point(state, model);
    }

    printf("bad input is refused with a reason:\n");
    {
        const double outside[] = {0.5, 0, 0, 0.5, 1, 0, 0};
        scm_status st = scm_state_set_weights(state, outside, 7, &err);
        printf("  %s: %s\n", scm_status_name(st), err.message);
        ok = st == SCM_ERR_NOT_IN_COMPLEX;
    }
done:
    scm_tugger_destroy(tugger);
    scm_state_destroy(state);
    scm_model_destroy(model);
    scm_space_destroy(space);
    scm_complex_destroy(factors[0]);
    scm_complex_destroy(factors[1]);
    return ok ? 0 : 1;
}
