/* detmath.h: sine, cosine and arc tangent that give the same bits on every
 * target. C libraries round these differently (wasi-libc's musl differs from
 * glibc in 3% of sines and 18% of arc tangents), so a rotation frame or a
 * placement would break the floating-point contract (README, Platforms).
 * These use only +, -, *, / and exact C functions (floor, fmod, fabs,
 * copysign), so with the build's -ffp-contract=off they are reproducible;
 * they are within a few units in the last place of the true values
 * (tests/test_detmath.c measures it against the C library). */
#ifndef SCM_DETMATH_H
#define SCM_DETMATH_H

double scm__sin(double x);
double scm__cos(double x);
/* The angle of (x, y), in [-pi, pi], with C99 Annex F's special cases. */
double scm__atan2(double y, double x);

#endif
