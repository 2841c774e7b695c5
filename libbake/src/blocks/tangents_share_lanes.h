/* tangents_share_lanes.h — bake__mikk_share1 on W lanes at once, for tangents_share.c,
 * which includes it once per vector width with the vector type V, LANES(name) naming
 * this width's functions, LANES_TARGET its target attribute and the operations below
 * (SPLAT, ADD, SUB, MUL, DIV, SQRT, AND, OR, ANDNOT, LT, LE, GT, NLT, NEQ, LOAD, STORE,
 * MASK, ZERO). Each lane does bake__mikk_share1's float operations in its order. */

static inline LANES_TARGET V LANES(pick)(V mask, V a, V b) { return OR(AND(mask, a), ANDNOT(mask, b)); }

static inline LANES_TARGET V LANES(dot)(V ax, V ay, V az, V bx, V by, V bz)
{
    return ADD(ADD(MUL(ax, bx), MUL(ay, by)), MUL(az, bz));
}

/* Lanes i .. i + W - 1 of bake__mikk_shares' columns. */
static inline LANES_TARGET void LANES(shares_at)(const float *in, size_t stride, size_t i, float *out)
{
#define COL(c) LOAD(&in[(c) * stride + i])
    const V px = COL(0), py = COL(1), pz = COL(2), nx = COL(3), ny = COL(4), nz = COL(5);
    const V ox = COL(12), oy = COL(13), oz = COL(14);
    /* project_normalize(n, os) */
    const V d = LANES(dot)(nx, ny, nz, ox, oy, oz);
    const V vx = SUB(ox, MUL(d, nx)), vy = SUB(oy, MUL(d, ny)), vz = SUB(oz, MUL(d, nz));
    const V len = SQRT(LANES(dot)(vx, vy, vz, vx, vy, vz));
    const V nonzero = NEQ(len, ZERO()), inv = DIV(SPLAT(1.0f), len);
    const V qx = LANES(pick)(nonzero, MUL(inv, vx), vx), qy = LANES(pick)(nonzero, MUL(inv, vy), vy),
            qz = LANES(pick)(nonzero, MUL(inv, vz), vz);
    /* the edges to the corners before (a) and after (b), projected */
    const V e1x = SUB(COL(6), px), e1y = SUB(COL(7), py), e1z = SUB(COL(8), pz);
    const V e2x = SUB(COL(9), px), e2y = SUB(COL(10), py), e2z = SUB(COL(11), pz);
#undef COL
    const V d1 = LANES(dot)(nx, ny, nz, e1x, e1y, e1z), d2 = LANES(dot)(nx, ny, nz, e2x, e2y, e2z);
    const V a1x = SUB(e1x, MUL(d1, nx)), a1y = SUB(e1y, MUL(d1, ny)), a1z = SUB(e1z, MUL(d1, nz));
    const V a2x = SUB(e2x, MUL(d2, nx)), a2y = SUB(e2y, MUL(d2, ny)), a2z = SUB(e2z, MUL(d2, nz));
    const V den = MUL(SQRT(LANES(dot)(a1x, a1y, a1z, a1x, a1y, a1z)), SQRT(LANES(dot)(a2x, a2y, a2z, a2x, a2y, a2z)));
    V cosa = LANES(pick)(GT(den, ZERO()), DIV(LANES(dot)(a1x, a1y, a1z, a2x, a2y, a2z), den), ZERO());
    cosa = LANES(pick)(GT(cosa, SPLAT(1.0f)), SPLAT(1.0f), cosa);
    cosa = LANES(pick)(LT(cosa, SPLAT(-1.0f)), SPLAT(-1.0f), cosa);
    float a[W], c[W];
    STORE(c, cosa);
    for (int l = 0; l < W; l++)
        a[l] = acosf(c[l]);
    const V angle = LOAD(a);
    STORE(&out[i], MUL(angle, qx));
    STORE(&out[stride + i], MUL(angle, qy));
    STORE(&out[2 * stride + i], MUL(angle, qz));
}

/* All of bake__mikk_shares' lanes, W at a time (the columns are long enough). */
static LANES_TARGET void LANES(shares)(size_t k, const float *in, size_t stride, float *out)
{
    for (size_t i = 0; i < k; i += W)
        LANES(shares_at)(in, stride, i, out);
}

/* Lanes i .. i + W - 1 of bake__mikk_tris' columns: bake__mikk_tri1's operations lane by lane. */
static inline LANES_TARGET void LANES(tris_at)(const float *in, size_t stride, size_t i, float *os, uint8_t *flags)
{
#define COL(c) LOAD(&in[(c) * stride + i])
    const V v1x = COL(0), v1y = COL(1), v1z = COL(2), v2x = COL(3), v2y = COL(4), v2z = COL(5);
    const V v3x = COL(6), v3y = COL(7), v3z = COL(8);
    const V t1x = COL(9), t1y = COL(10), t2x = COL(11), t2y = COL(12), t3x = COL(13), t3y = COL(14);
#undef COL
    const V degenerate = OR(OR(AND(AND(EQ(v1x, v2x), EQ(v1y, v2y)), EQ(v1z, v2z)),
                               AND(AND(EQ(v1x, v3x), EQ(v1y, v3y)), EQ(v1z, v3z))),
                            AND(AND(EQ(v2x, v3x), EQ(v2y, v3y)), EQ(v2z, v3z)));
    const V t21x = SUB(t2x, t1x), t21y = SUB(t1y, t2y), t31x = SUB(t3x, t1x), t31y = SUB(t1y, t3y);
    const V d1x = SUB(v2x, v1x), d1y = SUB(v2y, v1y), d1z = SUB(v2z, v1z);
    const V d2x = SUB(v3x, v1x), d2y = SUB(v3y, v1y), d2z = SUB(v3z, v1z);
    const V area2 = SUB(MUL(t21x, t31y), MUL(t21y, t31x));
    const V vosx = SUB(MUL(t31y, d1x), MUL(t21y, d2x)), vosy = SUB(MUL(t31y, d1y), MUL(t21y, d2y)),
            vosz = SUB(MUL(t31y, d1z), MUL(t21y, d2z));
    const V nt31x = XOR(t31x, BITS(0x80000000u)); /* -t31x, exactly */
    const V votx = ADD(MUL(nt31x, d1x), MUL(t21x, d2x)), voty = ADD(MUL(nt31x, d1y), MUL(t21x, d2y)),
            votz = ADD(MUL(nt31x, d1z), MUL(t21x, d2z));
    const V orient = GT(area2, ZERO());
    const V abs_area = AND(area2, BITS(0x7fffffff));
#define NOT_ZERO(x) GT(AND(x, BITS(0x7fffffff)), SPLAT(FLT_MIN))
    const V area_nz = NOT_ZERO(area2);
    const V len_os = SQRT(LANES(dot)(vosx, vosy, vosz, vosx, vosy, vosz));
    const V len_ot = SQRT(LANES(dot)(votx, voty, votz, votx, voty, votz));
    const V k = DIV(LANES(pick)(orient, SPLAT(1.0f), SPLAT(-1.0f)), len_os);
    const V has_os = ANDNOT(degenerate, AND(area_nz, NOT_ZERO(len_os)));
    const V good = AND(area_nz, AND(NOT_ZERO(DIV(len_os, abs_area)), NOT_ZERO(DIV(len_ot, abs_area))));
#undef NOT_ZERO
    STORE(&os[i], AND(has_os, MUL(k, vosx)));
    STORE(&os[stride + i], AND(has_os, MUL(k, vosy)));
    STORE(&os[2 * stride + i], AND(has_os, MUL(k, vosz)));
    const int deg = MASK(degenerate), ori = MASK(orient), any = ~MASK(good);
    for (int l = 0; l < W; l++)
        flags[i + (size_t)l] = deg >> l & 1 ? TRI_DEGENERATE
                                           : (uint8_t)((any >> l & 1 ? TRI_GROUP_WITH_ANY : 0) |
                                                       (ori >> l & 1 ? TRI_ORIENT : 0));
}

static LANES_TARGET void LANES(tris)(size_t k, const float *in, size_t stride, float *os, uint8_t *flags)
{
    for (size_t i = 0; i < k; i += W)
        LANES(tris_at)(in, stride, i, os, flags);
}
