/* fur_texcodec.c — texture level sizes, and decoders of the block-compressed formats
 * (FORMAT.md "Textures"): RGTC2 (two BC4 blocks, R then G) and BC1 without alpha. The runtime
 * decodes with them where its GL lacks a format; tools read texels through them. */
#include "fur/fur.h"

#include <string.h>

uint64_t fur_texture_level_bytes(uint32_t format, uint32_t width, uint32_t height)
{
    const uint64_t bw = ((uint64_t)width + 3) / 4, bh = ((uint64_t)height + 3) / 4;
    switch (format) {
    case FUR_TEXTURE_RG8: return 2ull * width * height;
    case FUR_TEXTURE_RGBA8: return 4ull * width * height;
    case FUR_TEXTURE_RGTC2: return 16 * bw * bh;
    case FUR_TEXTURE_BC1: return 8 * bw * bh;
    default: return 0;
    }
}

/* One BC4 block (8 bytes) into its 16 values, row by row. Two endpoints r0, r1 and a 3-bit
 * index per texel (48 bits, little-endian, texel 0 lowest): r0 > r1 gives r0, r1 and six
 * values between them; otherwise r0, r1, four between, 0 and 255. Interpolants round to
 * nearest. */
void fur_bc4_palette(unsigned r0, unsigned r1, unsigned pal[8])
{
    pal[0] = r0;
    pal[1] = r1;
    if (r0 > r1) {
        for (unsigned k = 2; k < 8; k++)
            pal[k] = ((8 - k) * r0 + (k - 1) * r1 + 3) / 7;
    } else {
        for (unsigned k = 2; k < 6; k++)
            pal[k] = ((6 - k) * r0 + (k - 1) * r1 + 2) / 5;
        pal[6] = 0;
        pal[7] = 255;
    }
}

static void bc4_block(const uint8_t *b, uint8_t out[16])
{
    unsigned pal[8];
    fur_bc4_palette(b[0], b[1], pal);
    uint64_t bits = 0;
    for (int i = 0; i < 6; i++)
        bits |= (uint64_t)b[2 + i] << (8 * i);
    for (int i = 0; i < 16; i++)
        out[i] = (uint8_t)pal[(bits >> (3 * i)) & 7];
}

static void rgb565(unsigned c, unsigned rgb[3])
{
    unsigned r = (c >> 11) & 31, g = (c >> 5) & 63, b = c & 31;
    rgb[0] = (r << 3) | (r >> 2);
    rgb[1] = (g << 2) | (g >> 4);
    rgb[2] = (b << 3) | (b >> 2);
}

/* One BC1 block (8 bytes) into 16 RGBA8 texels: colours c0, c1 (RGB565), then a 2-bit index
 * per texel (texel 0 lowest). c0 > c1: c0, c1, (2 c0 + c1) / 3, (c0 + 2 c1) / 3; otherwise
 * c0, c1, (c0 + c1) / 2 and black. Alpha is 255 (the format carries none). */
static void bc1_block(const uint8_t *b, uint8_t out[64])
{
    unsigned c0 = b[0] | (unsigned)b[1] << 8, c1 = b[2] | (unsigned)b[3] << 8, pal[4][3];
    rgb565(c0, pal[0]);
    rgb565(c1, pal[1]);
    for (int k = 0; k < 3; k++) {
        if (c0 > c1) {
            pal[2][k] = (2 * pal[0][k] + pal[1][k] + 1) / 3;
            pal[3][k] = (pal[0][k] + 2 * pal[1][k] + 1) / 3;
        } else {
            pal[2][k] = (pal[0][k] + pal[1][k] + 1) / 2;
            pal[3][k] = 0;
        }
    }
    uint32_t bits = b[4] | (uint32_t)b[5] << 8 | (uint32_t)b[6] << 16 | (uint32_t)b[7] << 24;
    for (int i = 0; i < 16; i++) {
        const unsigned *c = pal[(bits >> (2 * i)) & 3];
        out[4 * i] = (uint8_t)c[0];
        out[4 * i + 1] = (uint8_t)c[1];
        out[4 * i + 2] = (uint8_t)c[2];
        out[4 * i + 3] = 255;
    }
}

int fur_texture_decode(uint32_t format, uint32_t width, uint32_t height, const uint8_t *src, uint8_t *dst)
{
    if (format != FUR_TEXTURE_RGTC2 && format != FUR_TEXTURE_BC1)
        return -1;
    const size_t texel = format == FUR_TEXTURE_RGTC2 ? 2 : 4, block = format == FUR_TEXTURE_RGTC2 ? 16 : 8;
    const uint32_t bw = (width + 3) / 4, bh = (height + 3) / 4;
    for (uint32_t by = 0; by < bh; by++)
        for (uint32_t bx = 0; bx < bw; bx++) {
            const uint8_t *b = src + block * ((size_t)by * bw + bx);
            uint8_t px[64];
            if (format == FUR_TEXTURE_RGTC2) {
                uint8_t r[16], g[16];
                bc4_block(b, r);
                bc4_block(b + 8, g);
                for (int i = 0; i < 16; i++) {
                    px[2 * i] = r[i];
                    px[2 * i + 1] = g[i];
                }
            } else {
                bc1_block(b, px);
            }
            /* texels of a block past a level's edge (levels under 4 wide) are dropped */
            for (uint32_t y = 0; y < 4 && 4 * by + y < height; y++)
                for (uint32_t x = 0; x < 4 && 4 * bx + x < width; x++)
                    memcpy(dst + texel * ((size_t)(4 * by + y) * width + 4 * bx + x), px + texel * (4 * y + x),
                           texel);
        }
    return 0;
}
