/* detmath.c: see detmath.h. Range reduction by Cody and Waite's method
 * with pi/2 split in three, then Taylor polynomials in Horner form on
 * [-pi/4, pi/4] (truncation below 1e-19 there); the arc tangent reduced to
 * [-tan(pi/12), tan(pi/12)] by two identities, then its series. */
#include <math.h>

#include "detmath.h"

/* pi/2 = PIO2_1 + PIO2_2 + PIO2_3 to about 2^-114: the first two have 30
 * significant bits, so k * PIO2_1 and k * PIO2_2 are exact for |k| < 2^23. */
static const double PIO2_1 = 0x1.921fb54p+0;
static const double PIO2_2 = 0x1.10b46118p-30;
static const double PIO2_3 = 0x1.313198a2e037p-61;
static const double TWO_OVER_PI = 0.6366197723675814;
/* Beyond this, arguments are first reduced by fmod with 2*pi's double:
 * less accurate (angles that large are not drawings'), still the same
 * everywhere. */
static const double REDUCE_LIMIT = 4194304.0; /* 2^22 */
static const double TWO_PI = 6.283185307179586;

/* sin(r) and cos(r) for |r| <= about pi/4: the Taylor series to r^17 and
 * r^18 (n! folded by the compiler, correctly rounded). */
static double sin_poly(double r)
{
    double z = r * r, p = 1.0 / 355687428096000.0; /* 1/17! */
    p = -1.0 / 1307674368000.0 + z * p;            /* 15! */
    p = 1.0 / 6227020800.0 + z * p;                /* 13! */
    p = -1.0 / 39916800.0 + z * p;                 /* 11! */
    p = 1.0 / 362880.0 + z * p;
    p = -1.0 / 5040.0 + z * p;
    p = 1.0 / 120.0 + z * p;
    p = -1.0 / 6.0 + z * p;
    return r + r * z * p;
}

static double cos_poly(double r)
{
    double z = r * r, hz = 0.5 * z, w = 1.0 - hz;
    double p = -1.0 / 6402373705728000.0; /* 1/18! */
    p = 1.0 / 20922789888000.0 + z * p;   /* 16! */
    p = -1.0 / 87178291200.0 + z * p;     /* 14! */
    p = 1.0 / 479001600.0 + z * p;        /* 12! */
    p = -1.0 / 3628800.0 + z * p;
    p = 1.0 / 40320.0 + z * p;
    p = -1.0 / 720.0 + z * p;
    p = 1.0 / 24.0 + z * p;
    /* 1 - z/2 + z^2 p, with 1 - z/2's rounding error added back. */
    return w + (((1.0 - w) - hz) + z * z * p);
}

/* x - k pi/2 in [-pi/4, pi/4] (about), and k mod 4. */
static double reduce(double x, int *quadrant)
{
    double k;
    if (fabs(x) >= REDUCE_LIMIT)
        x = fmod(x, TWO_PI);
    k = floor(x * TWO_OVER_PI + 0.5);
    *quadrant = (int)((long)k & 3);
    return ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
}

double scm__sin(double x)
{
    int q;
    double r;
    if (!isfinite(x))
        return x - x; /* NaN, for NaN and the infinities */
    if (fabs(x) < 0x1p-27)
        return x; /* sin x = x in doubles here; keeps the sign of -0 */
    r = reduce(x, &q);
    switch (q) {
    case 0: return sin_poly(r);
    case 1: return cos_poly(r);
    case 2: return -sin_poly(r);
    default: return -cos_poly(r);
    }
}

double scm__cos(double x)
{
    int q;
    double r;
    if (!isfinite(x))
        return x - x;
    r = reduce(x, &q);
    switch (q) {
    case 0: return cos_poly(r);
    case 1: return -sin_poly(r);
    case 2: return -cos_poly(r);
    default: return sin_poly(r);
    }
}

/* pi and its fractions as a double and the rest. */
static const double PI_HI = 3.141592653589793, PI_LO = 1.2246467991473532e-16;
static const double PIO2_HI = 1.5707963267948966, PIO2_LO = 6.123233995736766e-17;
static const double PIO6_HI = 0.5235987755982989, PIO6_LO = -5.360408832255455e-17;
static const double PIO4 = 0.7853981633974483;
static const double SQRT3 = 1.7320508075688772;
static const double TAN_PI_12 = 0.2679491924311227;

/* atan(v) for |v| <= tan(pi/12): the series to v^31 (the next term is
 * below 2^-60 of v there). */
static double atan_series(double v)
{
    double z = v * v, p = 0;
    int n;
    for (n = 31; n >= 3; n -= 2) /* the coefficient of v^n is (-1)^((n-1)/2) / n */
        p = (((n - 1) / 2) % 2 == 0 ? 1.0 : -1.0) / (double)n + z * p;
    return v + v * z * p;
}

/* atan(t) for t >= 0 (infinity included): atan(t) = pi/2 - atan(1/t) above
 * 1, and atan(u) = pi/6 + atan((u sqrt3 - 1) / (sqrt3 + u)) above
 * tan(pi/12). */
static double atan_nonnegative(double t)
{
    int inverted = t > 1.0;
    double u = inverted ? 1.0 / t : t, a;
    if (u > TAN_PI_12)
        a = PIO6_HI + (atan_series((u * SQRT3 - 1.0) / (SQRT3 + u)) + PIO6_LO);
    else
        a = atan_series(u);
    return inverted ? PIO2_HI - (a - PIO2_LO) : a;
}

double scm__atan2(double y, double x)
{
    double a;
    if (isnan(x) || isnan(y))
        return x + y;
    if (y == 0.0) /* +-0, or +-pi when x is negative or -0 */
        return signbit(x) ? copysign(PI_HI, y) : y;
    if (x == 0.0)
        return copysign(PIO2_HI, y);
    if (isinf(x)) {
        if (isinf(y))
            return copysign(x > 0 ? PIO4 : 3.0 * PIO4, y);
        return x > 0 ? copysign(0.0, y) : copysign(PI_HI, y);
    }
    if (isinf(y))
        return copysign(PIO2_HI, y);
    a = atan_nonnegative(fabs(y) / fabs(x)); /* an overflow to inf or to 0 is still right */
    if (x < 0)
        a = PI_HI - (a - PI_LO);
    return copysign(a, y);
}
