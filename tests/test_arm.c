/* test_arm.c: the paper's arm (section 3): dragging the hand follows the
 * mouse across all four zones, and the re-parameterized outline does not
 * fold at the elbow where the plain one does. */
#include "support.h"

#include <math.h>
#include <string.h>

#include "arm_model.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The hand's position for joint angles (forward kinematics, by hand). */
static void hand_at(double shoulder, double elbow, double *xy)
{
    double a = shoulder, b = shoulder + elbow;
    xy[0] = 100 * cos(a) + 100 * cos(b);
    xy[1] = 100 * sin(a) + 100 * sin(b);
}

/* The outline flattened (16 pieces a curve) into a polygon. */
static size_t flatten(const scm_display_list *dl, double *poly, size_t cap)
{
    scm_display_item it = scm_display_item_init();
    size_t i, p = 0, n = 0;
    double cur[2] = {0, 0};
    expect_ok(scm_display_list_item(dl, 0, &it, NULL));
    for (i = 0; i < it.n_ops; i++) {
        const double *pt = it.points + 2 * p;
        if (it.ops[i] == SCM_PATH_MOVE || it.ops[i] == SCM_PATH_LINE) {
            cur[0] = pt[0], cur[1] = pt[1];
            assert_true(n < cap);
            poly[2 * n] = cur[0], poly[2 * n + 1] = cur[1], n++;
            p += 1;
        } else if (it.ops[i] == SCM_PATH_CURVE) {
            int k;
            for (k = 1; k <= 16; k++) {
                double t = k / 16.0, u = 1 - t;
                assert_true(n < cap);
                poly[2 * n] = u * u * u * cur[0] + 3 * u * u * t * pt[0] + 3 * u * t * t * pt[2] +
                              t * t * t * pt[4];
                poly[2 * n + 1] = u * u * u * cur[1] + 3 * u * u * t * pt[1] +
                                  3 * u * t * t * pt[3] + t * t * t * pt[5];
                n++;
            }
            cur[0] = pt[4], cur[1] = pt[5];
            p += 3;
        }
    }
    return n;
}

static int segments_cross(const double *a, const double *b, const double *c, const double *d)
{
    double d1 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    double d2 = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
    double d3 = (d[0] - c[0]) * (a[1] - c[1]) - (d[1] - c[1]) * (a[0] - c[0]);
    double d4 = (d[0] - c[0]) * (b[1] - c[1]) - (d[1] - c[1]) * (b[0] - c[0]);
    /* At the drawn bent poses the inner elbow points meet at the crease:
     * segments that only touch there, to rounding, do not cross. */
    const double eps = 1e-7;
    return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) &&
           ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}

/* Does the closed polygon cross itself? */
static int folds(const double *poly, size_t n)
{
    size_t i, j;
    for (i = 0; i < n; i++)
        for (j = i + 2; j < n; j++) {
            if (i == 0 && j == n - 1)
                continue; /* neighbours across the closing edge */
            if (segments_cross(poly + 2 * i, poly + 2 * ((i + 1) % n), poly + 2 * j,
                               poly + 2 * ((j + 1) % n)))
                return 1;
        }
    return 0;
}

/* Drags the hand around a loop of the joints' square, 120 moves, and
 * reports the zones visited and whether the outline ever folded. */
static void drag_loop(int reparameterized, int *zones_seen, int *ever_folded,
                      double *worst_residual)
{
    arm a;
    scm_instance *inst = NULL;
    scm_tugger *t = NULL;
    scm_display_list *dl = NULL;
    double config[30], poly[2 * 256];
    int step;
    expect_ok(arm_build(&a, reparameterized, NULL));
    expect_ok(scm_instance_create(NULL, a.model, &inst, NULL));
    expect_ok(scm_tugger_create(NULL, a.space, 2, &t, NULL));
    expect_ok(scm_display_list_create(NULL, &dl, NULL));
    *ever_folded = 0;
    *worst_residual = 0;
    memset(zones_seen, 0, 4 * sizeof(int));
    for (step = 0; step <= 120; step++) {
        /* An ellipse in (shoulder, elbow) around (0, 1) rad, reaching 1.9. */
        double phase = 2 * M_PI * step / 120.0, goal[2];
        scm_tug_report rep = scm_tug_report_init();
        hand_at(0.5 * sin(phase), 1.0 - 0.9 * cos(phase), goal);
        expect_ok(scm_instance_tug_points(inst, t, a.graphic, &a.hand, 1, goal, NULL, NULL,
                                          &rep, NULL));
        if (rep.residual_after > *worst_residual)
            *worst_residual = rep.residual_after;
        zones_seen[scm_state_zone(scm_instance_state(inst))] = 1;
        expect_ok(scm_instance_eval(inst, config, 30, NULL));
        expect_ok(scm_graphic_render(a.graphic, config, 30, NULL, 0, dl, NULL));
        if (folds(poly, flatten(dl, poly, 256)))
            *ever_folded = 1;
    }
    scm_display_list_destroy(dl);
    scm_tugger_destroy(t);
    scm_instance_destroy(inst);
    arm_free(&a);
}

static void dragging_the_hand_crosses_all_zones(void **unused)
{
    int zones[4], folded;
    double worst;
    (void)unused;
    drag_loop(1, zones, &folded, &worst);
    assert_true(zones[0] && zones[1] && zones[2] && zones[3]);
    assert_true(worst < 1e-6); /* the hand follows the mouse */
    assert_false(folded);      /* the re-parameterized outline never folds */
}

static void the_plain_outline_folds(void **unused)
{
    /* Without re-parameterization the same drag folds the outline at the
     * elbow: the artifact the paper's section 3 removes. */
    int zones[4], folded;
    double worst;
    (void)unused;
    drag_loop(0, zones, &folded, &worst);
    assert_true(worst < 1e-6);
    assert_true(folded);
}

static void hand_jacobian_matches_finite_differences(void **unused)
{
    arm a;
    double config[30], jac[60], xy[2], plus[2], minus[2];
    size_t p;
    (void)unused;
    expect_ok(arm_build(&a, 1, NULL));
    for (p = 0; p < 30; p++)
        config[p] = 0.1 * (double)p;
    config[0] = 0.3;
    config[1] = 1.2;
    expect_ok(scm_graphic_tug_point_position(a.graphic, a.hand, config, 30, xy, jac, 60, NULL));
    {
        double want[2];
        hand_at(0.3, 1.2, want);
        assert_near(xy[0], want[0], 1e-12);
        assert_near(xy[1], want[1], 1e-12);
    }
    for (p = 0; p < 2; p++) {
        double saved = config[p];
        config[p] = saved + 1e-6;
        expect_ok(scm_graphic_tug_point_position(a.graphic, a.hand, config, 30, plus, NULL, 0,
                                                 NULL));
        config[p] = saved - 1e-6;
        expect_ok(scm_graphic_tug_point_position(a.graphic, a.hand, config, 30, minus, NULL,
                                                 0, NULL));
        config[p] = saved;
        assert_near(jac[p], (plus[0] - minus[0]) / 2e-6, 1e-6);
        assert_near(jac[30 + p], (plus[1] - minus[1]) / 2e-6, 1e-6);
    }
    for (p = 2; p < 30; p++) /* the outline does not move the hand */
        assert_true(jac[p] == 0 && jac[30 + p] == 0);
    arm_free(&a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(dragging_the_hand_crosses_all_zones),
        cmocka_unit_test(the_plain_outline_folds),
        cmocka_unit_test(hand_jacobian_matches_finite_differences),
    };
    return cmocka_run_group_tests_name("arm", tests, NULL, NULL);
}
