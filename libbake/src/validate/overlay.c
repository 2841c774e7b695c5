/* overlay.c — the validation overlay: the UV layout as an artist reads it.
 *
 * The view is a square over [0,1]^2 grown to take in every UV (up to 4 tiles
 * each way). Background dark, the [0,1] tile lighter with a grid of 8x8 cells.
 * Triangles are filled by stretch: log2(stretch / median stretch) on a
 * blue (denser texels than average) - grey - orange (sparser) ramp, and then
 * coloured by problem, the worst winning:
 *   red      outside [0,1], no whole-tile shift fixes it
 *   yellow   outside [0,1], fixable by a whole-tile shift
 *   magenta  overlaps another triangle (drawn half-transparent: overlaps add up)
 *   cyan     flipped (mirrored) UVs
 *   white    degenerate (zero UV or 3D area): marked with a cross at its vertices
 * Edges are drawn when the triangles are big enough in the picture to show them.
 */
#include "bake/validate.h"

#include <math.h>
#include <string.h>

typedef struct view {
    double u0, v0, scale; /* pixel = (uv - uv0) * scale */
    uint32_t size;
    uint8_t *rgba;
} view;

static void blend(view *vw, int x, int y, const float c[3], float a)
{
    if (x < 0 || y < 0 || (uint32_t)x >= vw->size || (uint32_t)y >= vw->size)
        return;
    uint8_t *p = &vw->rgba[((size_t)y * vw->size + (size_t)x) * 4];
    for (int k = 0; k < 3; k++) {
        float v = p[k] * (1.0f - a) + c[k] * 255.0f * a;
        p[k] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v + 0.5f);
    }
    p[3] = 255;
}

static void to_px(const view *vw, const float *uv, double *x, double *y)
{
    *x = (uv[0] - vw->u0) * vw->scale;
    *y = (uv[1] - vw->v0) * vw->scale;
}

/* Fills a triangle (pixel centres inside, top-left rule not needed for a picture). */
static void fill_tri(view *vw, const double p[3][2], const float c[3], float a)
{
    double minx = fmin(p[0][0], fmin(p[1][0], p[2][0])), maxx = fmax(p[0][0], fmax(p[1][0], p[2][0]));
    double miny = fmin(p[0][1], fmin(p[1][1], p[2][1])), maxy = fmax(p[0][1], fmax(p[1][1], p[2][1]));
    int x0 = (int)fmax(floor(minx), 0), x1 = (int)fmin(ceil(maxx), vw->size - 1.0);
    int y0 = (int)fmax(floor(miny), 0), y1 = (int)fmin(ceil(maxy), vw->size - 1.0);
    double area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
    if (area == 0 || !isfinite(area))
        return;
    if (x1 - x0 < 1 && y1 - y0 < 1) { /* smaller than a pixel: still show it */
        blend(vw, (int)p[0][0], (int)p[0][1], c, a);
        return;
    }
    for (int y = y0; y <= y1; y++)
        for (int x = x0; x <= x1; x++) {
            double px = x + 0.5, py = y + 0.5;
            double w0 = (p[1][0] - px) * (p[2][1] - py) - (p[2][0] - px) * (p[1][1] - py);
            double w1 = (p[2][0] - px) * (p[0][1] - py) - (p[0][0] - px) * (p[2][1] - py);
            double w2 = (p[0][0] - px) * (p[1][1] - py) - (p[1][0] - px) * (p[0][1] - py);
            if (area > 0 ? (w0 >= 0 && w1 >= 0 && w2 >= 0) : (w0 <= 0 && w1 <= 0 && w2 <= 0))
                blend(vw, x, y, c, a);
        }
}

static void line(view *vw, double x0, double y0, double x1, double y1, const float c[3], float a)
{
    double dx = x1 - x0, dy = y1 - y0;
    double n = fmax(fabs(dx), fabs(dy));
    if (!isfinite(n) || n > 4.0 * vw->size)
        return;
    int steps = (int)ceil(n);
    for (int i = 0; i <= steps; i++) {
        double t = steps ? (double)i / steps : 0;
        blend(vw, (int)floor(x0 + dx * t), (int)floor(y0 + dy * t), c, a);
    }
}

static void ramp(double t, float out[3])
{
    /* t in [-1,1]: blue - grey - orange */
    static const float lo[3] = {0.25f, 0.45f, 0.95f}, mid[3] = {0.55f, 0.57f, 0.60f},
                       hi[3] = {0.95f, 0.55f, 0.15f};
    if (t < -1) t = -1;
    if (t > 1) t = 1;
    const float *b = t < 0 ? lo : hi;
    float f = (float)fabs(t);
    for (int k = 0; k < 3; k++)
        out[k] = mid[k] + (b[k] - mid[k]) * f;
}

bake_result bake_report_overlay(const bake_mesh *mesh, const bake_report *report, uint32_t size,
                                uint8_t *rgba)
{
    if (!mesh || !report || !rgba || size < 16 || size > 16384)
        return BAKE_ERR_ARGUMENT;
    view vw = {0, 0, size, size, rgba};

    const float *uv = report->uv_set < mesh->uv_set_count ? mesh->uv[report->uv_set] : NULL;
    /* View: [0,1] grown to the UVs' bounds, at most 4 tiles beyond each side. */
    double lo[2] = {0, 0}, hi[2] = {1, 1};
    for (uint32_t i = 0; uv && i < mesh->vertex_count; i++)
        for (int k = 0; k < 2; k++) {
            double x = uv[2 * i + k];
            if (!isfinite(x))
                continue;
            lo[k] = fmin(lo[k], fmax(x, -4.0));
            hi[k] = fmax(hi[k], fmin(x, 5.0));
        }
    double span = fmax(hi[0] - lo[0], hi[1] - lo[1]);
    double margin = span * 0.02;
    vw.u0 = lo[0] - margin;
    vw.v0 = lo[1] - margin;
    vw.scale = size / (span + 2 * margin);

    /* Background, the [0,1] tile and its grid. */
    for (size_t i = 0; i < (size_t)size * size; i++) {
        rgba[4 * i + 0] = 24;
        rgba[4 * i + 1] = 24;
        rgba[4 * i + 2] = 28;
        rgba[4 * i + 3] = 255;
    }
    {
        const float tile[3] = {0.16f, 0.17f, 0.19f};
        double p[3][2], q[3][2];
        const float c00[2] = {0, 0}, c10[2] = {1, 0}, c11[2] = {1, 1}, c01[2] = {0, 1};
        to_px(&vw, c00, &p[0][0], &p[0][1]);
        to_px(&vw, c10, &p[1][0], &p[1][1]);
        to_px(&vw, c11, &p[2][0], &p[2][1]);
        memcpy(q[0], p[0], sizeof q[0]);
        memcpy(q[1], p[2], sizeof q[1]);
        to_px(&vw, c01, &q[2][0], &q[2][1]);
        fill_tri(&vw, p, tile, 1.0f);
        fill_tri(&vw, q, tile, 1.0f);
        const float grid[3] = {0.30f, 0.31f, 0.34f}, border[3] = {0.7f, 0.7f, 0.72f};
        for (int g = 0; g <= 8; g++) {
            float a0[2] = {g / 8.0f, 0}, a1[2] = {g / 8.0f, 1}, b0[2] = {0, g / 8.0f}, b1[2] = {1, g / 8.0f};
            double x0, y0, x1, y1;
            const float *c = (g == 0 || g == 8) ? border : grid;
            to_px(&vw, a0, &x0, &y0);
            to_px(&vw, a1, &x1, &y1);
            line(&vw, x0, y0, x1, y1, c, 1.0f);
            to_px(&vw, b0, &x0, &y0);
            to_px(&vw, b1, &x1, &y1);
            line(&vw, x0, y0, x1, y1, c, 1.0f);
        }
    }
    if (!uv)
        return BAKE_OK;

    const double median = report->stretch.p50 > 0 && isfinite(report->stretch.p50) ? report->stretch.p50 : 1.0;
    /* Edges only when an average triangle spans a few pixels. */
    double px_area = report->uv_area * vw.scale * vw.scale / (report->triangle_count ? report->triangle_count : 1);
    int edges = px_area > 40.0;
    static const float red[3] = {1.0f, 0.15f, 0.15f}, yellow[3] = {1.0f, 0.9f, 0.1f},
                       magenta[3] = {1.0f, 0.2f, 0.9f}, cyan[3] = {0.1f, 0.9f, 1.0f},
                       white[3] = {1, 1, 1}, edge[3] = {0.08f, 0.08f, 0.1f};

    for (int pass = 0; pass < 2; pass++) /* problems last, so they sit on top */
        for (uint32_t t = 0; t < mesh->triangle_count; t++) {
            uint8_t f = report->triangle_flags ? report->triangle_flags[t] : 0;
            int problem = (f & (BAKE_TRI_OUTSIDE | BAKE_TRI_OVERLAP | BAKE_TRI_FLIPPED |
                                BAKE_TRI_DEGENERATE_UV | BAKE_TRI_DEGENERATE_3D)) != 0;
            if (problem != pass || (f & (BAKE_TRI_BAD_INDEX | BAKE_TRI_NONFINITE)))
                continue;
            const uint32_t *ix = &mesh->indices[3 * (size_t)t];
            double p[3][2];
            for (int k = 0; k < 3; k++)
                to_px(&vw, &uv[2 * (size_t)ix[k]], &p[k][0], &p[k][1]);
            float c[3];
            float a = 1.0f;
            if (f & BAKE_TRI_OUTSIDE)
                memcpy(c, (f & BAKE_TRI_OUTSIDE_FIXABLE) ? yellow : red, sizeof c);
            else if (f & BAKE_TRI_OVERLAP) {
                memcpy(c, magenta, sizeof c);
                a = 0.5f;
            } else if (f & BAKE_TRI_FLIPPED)
                memcpy(c, cyan, sizeof c);
            else {
                double s = report->triangle_stretch ? report->triangle_stretch[t] : 0;
                ramp(s > 0 ? log2(s / median) / 2.0 : 0.0, c);
            }
            if (f & (BAKE_TRI_DEGENERATE_UV | BAKE_TRI_DEGENERATE_3D)) {
                for (int k = 0; k < 3; k++) {
                    line(&vw, p[k][0] - 3, p[k][1] - 3, p[k][0] + 3, p[k][1] + 3, white, 1.0f);
                    line(&vw, p[k][0] - 3, p[k][1] + 3, p[k][0] + 3, p[k][1] - 3, white, 1.0f);
                }
                continue;
            }
            fill_tri(&vw, p, c, a);
            if (edges)
                for (int k = 0; k < 3; k++)
                    line(&vw, p[k][0], p[k][1], p[(k + 1) % 3][0], p[(k + 1) % 3][1], edge, 0.6f);
        }
    return BAKE_OK;
}
