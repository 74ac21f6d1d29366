/* The reproducible sine, cosine and arc tangent (src/detmath.c) against the
 * C library: within a few units in the last place over random arguments,
 * and C99 Annex F's special values exactly. */
#include "support.h"

#include <float.h>
#include <math.h>
#include <stdint.h>

#include "detmath.h"

/* Units in the last place of want between got and want. */
static double ulps(double got, double want)
{
    double unit = want == 0 ? DBL_MIN : nextafter(fabs(want), INFINITY) - fabs(want);
    return fabs(got - want) / unit;
}

static uint64_t rng = 88172645463325252ULL;
static double uniform(double lo, double hi)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return lo + (hi - lo) * ((double)(rng >> 11) / 9007199254740992.0);
}

static void sine_and_cosine_near_the_c_library(void **unused)
{
    double worst_sin = 0, worst_cos = 0;
    int i;
    (void)unused;
    for (i = 0; i < 200000; i++) {
        /* Most where drawings turn, some far out (Cody-Waite's range) --
         * those only against glibc: mingw's sine (the x87's fsin) loses
         * thousands of ulp there, so elsewhere they check sin^2 + cos^2. */
        double x = i % 10 ? uniform(-8, 8) : uniform(-4e6, 4e6);
        double s = scm__sin(x), c = scm__cos(x);
#if !defined(__GLIBC__)
        if (fabs(x) > 8) {
            assert_true(fabs(s * s + c * c - 1) <= 4 * DBL_EPSILON);
            continue;
        }
#endif
        /* Near a zero the result is tiny and its ulp too: measure those
         * against the argument's ulp instead, as the reduction's error is. */
        double es = fabs(sin(x)) < 1e-3 ? fabs(s - sin(x)) / DBL_EPSILON : ulps(s, sin(x));
        double ec = fabs(cos(x)) < 1e-3 ? fabs(c - cos(x)) / DBL_EPSILON : ulps(c, cos(x));
        worst_sin = fmax(worst_sin, es);
        worst_cos = fmax(worst_cos, ec);
    }
    print_message("worst error: sin %.2f ulp, cos %.2f ulp\n", worst_sin, worst_cos);
    assert_true(worst_sin <= 4.0);
    assert_true(worst_cos <= 4.0);
}

static void arc_tangent_near_the_c_library(void **unused)
{
    double worst = 0;
    int i;
    (void)unused;
    for (i = 0; i < 200000; i++) {
        double y = uniform(-10, 10), x = uniform(-10, 10);
        if (i % 7 == 0)
            y *= 1e-200; /* angles near 0 and pi */
        if (i % 11 == 0)
            x *= 1e-200; /* near +-pi/2 */
        worst = fmax(worst, ulps(scm__atan2(y, x), atan2(y, x)));
    }
    print_message("worst error: atan2 %.2f ulp\n", worst);
    assert_true(worst <= 4.0);
}

static void special_values(void **unused)
{
    (void)unused;
    assert_true(scm__sin(0.0) == 0.0 && !signbit(scm__sin(0.0)));
    assert_true(scm__sin(-0.0) == 0.0 && signbit(scm__sin(-0.0)));
    assert_true(scm__cos(0.0) == 1.0 && scm__cos(-0.0) == 1.0);
    assert_true(isnan(scm__sin(INFINITY)) && isnan(scm__cos(-INFINITY)) && isnan(scm__sin(NAN)));
    assert_true(scm__sin(1e-300) == 1e-300);
    assert_true(fabs(scm__sin(0.52359877559829887) - 0.5) <= DBL_EPSILON / 2); /* pi/6 */
    assert_true(scm__atan2(0.0, 1.0) == 0.0 && !signbit(scm__atan2(0.0, 1.0)));
    assert_true(scm__atan2(-0.0, 1.0) == 0.0 && signbit(scm__atan2(-0.0, 1.0)));
    assert_true(scm__atan2(0.0, -1.0) == atan2(0.0, -1.0));
    assert_true(scm__atan2(-0.0, -0.0) == atan2(-0.0, -0.0));
    assert_true(scm__atan2(0.0, -0.0) == atan2(0.0, -0.0));
    assert_true(scm__atan2(1.0, 0.0) == atan2(1.0, 0.0));
    assert_true(scm__atan2(-1.0, -0.0) == atan2(-1.0, -0.0));
    assert_true(scm__atan2(INFINITY, INFINITY) == atan2(INFINITY, INFINITY));
    assert_true(scm__atan2(-INFINITY, -INFINITY) == atan2(-INFINITY, -INFINITY));
    assert_true(scm__atan2(1.0, -INFINITY) == atan2(1.0, -INFINITY));
    assert_true(scm__atan2(-1.0, INFINITY) == 0.0 && signbit(scm__atan2(-1.0, INFINITY)));
    assert_true(scm__atan2(INFINITY, 3.0) == atan2(INFINITY, 3.0));
    assert_true(isnan(scm__atan2(NAN, 1.0)) && isnan(scm__atan2(1.0, NAN)));
    assert_true(scm__atan2(1.0, 1.0) == atan2(1.0, 1.0));
    assert_true(scm__atan2(DBL_MAX, DBL_MIN) == atan2(DBL_MAX, DBL_MIN));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sine_and_cosine_near_the_c_library),
        cmocka_unit_test(arc_tangent_near_the_c_library),
        cmocka_unit_test(special_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
