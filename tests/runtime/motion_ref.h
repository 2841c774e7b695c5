/* motion_ref.h — the hair update of furrt.h "motion" in plain C, written from the formulas
 * in the header (not from the shader), for one texel: the test runs it on the values the GPU
 * read back and compares the GPU's result. Doubles throughout, so that the comparison
 * measures the shader's float error, not this code's. */
#ifndef FURBAKE_TEST_MOTION_REF_H
#define FURBAKE_TEST_MOTION_REF_H

#include <math.h>

typedef struct motion_ref_params {
    double dt0, dt1;      /* this frame's and the previous frame's step */
    int history;          /* position frames known: 1..3 */
    double gravity[3], wind[3], drag;
    double k, zeta, smax; /* stiffness, damping ratio, sin(bend limit) */
    double L;             /* hair length, world */
    double h;             /* sub-step */
    int substeps;
} motion_ref_params;

static inline double mr_dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The displacement's world vector and its length for coordinates (a, b) in the basis tu, tv. */
static inline double mr_world_len(const double s[2], const double *tu, const double *tv)
{
    double w[3];
    for (int i = 0; i < 3; i++)
        w[i] = s[0] * tu[i] + s[1] * tv[i];
    return sqrt(mr_dot(w, w));
}

/* One texel: positions p0 (now), p1, p2 (earlier), basis tu, tv (now) and pu, pv (the last
 * frame's, where the root's change of velocity is taken), state in (a, b, va, vb);
 * writes the state out and the world displacement / L (disp[0..2]) and energy (disp[3]). */
static inline void motion_ref_texel(const motion_ref_params *q, const double *p0, const double *p1,
                                    const double *p2, const double *tu, const double *tv,
                                    const double *pu, const double *pv, const double in[4],
                                    double out[4], double disp[4])
{
    /* The root's mean velocity over this frame and its change since the last. */
    double vroot[3] = {0, 0, 0}, dv[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
        if (q->history >= 2)
            vroot[i] = (p0[i] - p1[i]) / q->dt0;
        /* two frames: the root started from standstill */
        dv[i] = vroot[i] - (q->history >= 3 ? (p1[i] - p2[i]) / q->dt1 : 0.0);
    }
    /* The tangent-plane part of a world vector x in the (tu, tv) basis: solve
     * [tu tv]^T [tu tv] y = [tu tv]^T x (least squares: the normal part drops out). */
#define MR_TANGENT(a, b, x, ya, yb)                                             \
    do {                                                                        \
        double E_ = mr_dot(a, a), F_ = mr_dot(a, b), G_ = mr_dot(b, b);         \
        double det_ = E_ * G_ - F_ * F_;                                        \
        double ru_ = mr_dot(a, x), rv_ = mr_dot(b, x);                          \
        ya = (G_ * ru_ - F_ * rv_) / det_ / q->L;                               \
        yb = (E_ * rv_ - F_ * ru_) / det_ / q->L;                               \
    } while (0)
    double f[3];
    for (int i = 0; i < 3; i++)
        f[i] = q->gravity[i] + q->wind[i] - q->drag * vroot[i];
    double fa, fb, da, db;
    MR_TANGENT(tu, tv, f, fa, fb);
    MR_TANGENT(pu, pv, dv, da, db);
#undef MR_TANGENT
    /* The hair keeps its world velocity when the root's changes: an impulse against it. */
    double s[2] = {in[0], in[1]}, v[2] = {in[2] - da, in[3] - db};
    double c = 2.0 * q->zeta * sqrt(q->k);
    for (int n = 0; n < q->substeps; n++) {
        /* backward Euler: v' = v + h (f - k s' - c v'), s' = s + h v' */
        double h = q->h;
        for (int i = 0; i < 2; i++) {
            double fi = i == 0 ? fa : fb;
            v[i] = (v[i] + h * (fi - q->k * s[i])) / (1.0 + h * c + h * h * q->k);
            s[i] += h * v[i];
        }
        double len = mr_world_len(s, tu, tv);
        if (len > q->smax) {
            s[0] *= q->smax / len;
            s[1] *= q->smax / len;
            /* remove the outward part of v (metric inner product) */
            double sw[3], vw[3];
            for (int i = 0; i < 3; i++) {
                sw[i] = s[0] * tu[i] + s[1] * tv[i];
                vw[i] = v[0] * tu[i] + v[1] * tv[i];
            }
            double o = mr_dot(vw, sw) / mr_dot(sw, sw);
            if (o > 0) {
                v[0] -= o * s[0];
                v[1] -= o * s[1];
            }
        }
    }
    out[0] = s[0], out[1] = s[1], out[2] = v[0], out[3] = v[1];
    double sw[3], vw[3];
    for (int i = 0; i < 3; i++) {
        sw[i] = s[0] * tu[i] + s[1] * tv[i];
        vw[i] = v[0] * tu[i] + v[1] * tv[i];
        disp[i] = sw[i];
    }
    disp[3] = 0.5 * q->L * q->L * (mr_dot(vw, vw) + q->k * mr_dot(sw, sw)) -
              q->L * mr_dot(q->gravity, sw);
}

#endif
