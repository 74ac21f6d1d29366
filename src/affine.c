/* affine.c: the rendering map's primitives (section 3): affine transforms,
 * a frame's transform from its parameters (with derivatives), and bindings
 * resolved through nested instances. Used by graphic.c, graphic_frames.c,
 * mesh.c and mesh_buffer.c; it needs none of them. */
#include <string.h>

#include "affine.h"
#include "detmath.h"

/* ---- affine transforms ------------------------------------------------- */

void scm__affine_compose(const double *a, const double *b, double *out)
{
    double r[6];
    r[0] = a[0] * b[0] + a[2] * b[1];
    r[1] = a[1] * b[0] + a[3] * b[1];
    r[2] = a[0] * b[2] + a[2] * b[3];
    r[3] = a[1] * b[2] + a[3] * b[3];
    r[4] = a[0] * b[4] + a[2] * b[5] + a[4];
    r[5] = a[1] * b[4] + a[3] * b[5] + a[5];
    memcpy(out, r, sizeof r);
}

void scm__affine_apply(const double *t, double x, double y, double *out)
{
    out[0] = t[0] * x + t[2] * y + t[4];
    out[1] = t[1] * x + t[3] * y + t[5];
}

void scm__local_transform(scm_transform_kind kind, const double *v, double *t,
                          double (*dv)[6])
{
    double c, s;
    size_t k;
    if (dv != NULL)
        memset(dv, 0, 6 * sizeof *dv);
    switch (kind) {
    case SCM_TRANSFORM_TRANSLATE:
        t[0] = 1, t[1] = 0, t[2] = 0, t[3] = 1, t[4] = v[0], t[5] = v[1];
        if (dv != NULL)
            dv[0][4] = 1, dv[1][5] = 1;
        break;
    case SCM_TRANSFORM_ROTATE: /* T(p) R(angle) T(-p) */
        c = scm__cos(v[0]), s = scm__sin(v[0]);
        t[0] = c, t[1] = s, t[2] = -s, t[3] = c;
        t[4] = v[1] - c * v[1] + s * v[2];
        t[5] = v[2] - s * v[1] - c * v[2];
        if (dv != NULL) {
            dv[0][0] = -s, dv[0][1] = c, dv[0][2] = -c, dv[0][3] = -s;
            dv[0][4] = s * v[1] + c * v[2];
            dv[0][5] = -c * v[1] + s * v[2];
            dv[1][4] = 1 - c, dv[1][5] = -s;
            dv[2][4] = s, dv[2][5] = 1 - c;
        }
        break;
    case SCM_TRANSFORM_SCALE: /* T(p) S T(-p) */
        t[0] = v[0], t[1] = 0, t[2] = 0, t[3] = v[1];
        t[4] = v[2] - v[0] * v[2];
        t[5] = v[3] - v[1] * v[3];
        if (dv != NULL) {
            dv[0][0] = 1, dv[0][4] = -v[2];
            dv[1][3] = 1, dv[1][5] = -v[3];
            dv[2][4] = 1 - v[0];
            dv[3][5] = 1 - v[1];
        }
        break;
    case SCM_TRANSFORM_AFFINE:
        memcpy(t, v, 6 * sizeof(double));
        if (dv != NULL)
            for (k = 0; k < 6; k++)
                dv[k][k] = 1;
        break;
    case SCM_TRANSFORM_RUBBER: /* origin in the parent; R(a) diag(s, 1) R(-a) */
        c = scm__cos(v[2]), s = scm__sin(v[2]);
        t[0] = v[3] * c * c + s * s;
        t[1] = t[2] = (v[3] - 1) * c * s;
        t[3] = v[3] * s * s + c * c;
        t[4] = v[0], t[5] = v[1];
        if (dv != NULL) {
            dv[0][4] = 1, dv[1][5] = 1;
            dv[2][0] = 2 * c * s * (1 - v[3]);
            dv[2][1] = dv[2][2] = (v[3] - 1) * (c * c - s * s);
            dv[2][3] = 2 * c * s * (v[3] - 1);
            dv[3][0] = c * c, dv[3][1] = dv[3][2] = c * s, dv[3][3] = s * s;
        }
        break;
    }
}

void scm__frame_world(const gframe *f, const double *v, const double *parent, double *out)
{
    double local[6];
    scm__local_transform(f->kind, v, local, NULL);
    if (f->kind == SCM_TRANSFORM_RUBBER) {
        /* Orientation and stretch stay absolute; only the origin follows
         * the parent (the paper's chaining rule). */
        double origin[2];
        scm__affine_apply(parent, local[4], local[5], origin);
        memcpy(out, local, 4 * sizeof(double));
        out[4] = origin[0], out[5] = origin[1];
        return;
    }
    scm__affine_compose(parent, local, out);
}

double scm__resolve(const gnest *ctx, scm_binding b, int64_t *param)
{
    while (b.param >= 0 && ctx->bind != NULL) { /* up through the instances */
        b = ctx->bind[b.param];
        ctx = ctx->outer;
    }
    *param = b.param;
    if (b.param < 0)
        return b.value;
    if (ctx->values->dense != NULL)
        return ctx->values->dense[b.param];
    {
        size_t i;
        for (i = 0; i < ctx->values->n_keys; i++)
            if (ctx->values->keys[i] == (size_t)b.param)
                return ctx->values->vals[i];
    }
    return 0.0; /* collecting dependencies: values do not matter */
}
