/* The BMP check: compression, pixel offset, rows, palette indices. */
#include <stdio.h>
#include <string.h>

#include "image_formats.h"

image_verdict bmp_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                               const report *r) {
    if (n < 18) return say(r, IMAGE_CORRUPT, "the file ends inside the BMP header");
    const uint32_t offset = le32(d + 10), hsz = le32(d + 14);
    if (hsz != 12 && hsz != 40 && hsz != 56 && hsz != 108 && hsz != 124)
        return say(r, IMAGE_UNSUPPORTED,
                   "a BMP with a %lu-byte header (stb_image reads 12, 40, "
                   "56, 108 and 124)",
                   (unsigned long)hsz);
    if (n < 14 + hsz) return say(r, IMAGE_CORRUPT, "the file ends inside the BMP header");
    int64_t w, h;
    uint32_t planes, bpp, compress = 0;
    if (hsz == 12) {
        w = le16(d + 18), h = le16(d + 20), planes = le16(d + 22), bpp = le16(d + 24);
    } else {
        w = (int32_t)le32(d + 18), h = (int32_t)le32(d + 22);
        planes = le16(d + 26), bpp = le16(d + 28), compress = le32(d + 30);
    }
    if (w < 0 || h == INT32_MIN)
        return say(r, IMAGE_CORRUPT, "a BMP of size %lldx%lld", (long long)w, (long long)h);
    if (h < 0) h = -h; /* rows stored top-down */
    f->width = w, f->height = h;
    snprintf(f->kind, sizeof f->kind, "%u-bit BMP", (unsigned)bpp);
    if (planes != 1) return say(r, IMAGE_CORRUPT, "a BMP with %u planes", (unsigned)planes);
    if (bpp != 1 && bpp != 4 && bpp != 8 && bpp != 16 && bpp != 24 && bpp != 32)
        return say(r, IMAGE_UNSUPPORTED, "a BMP of %u bits per pixel", (unsigned)bpp);
    /* ImageMagick's convert writes a gray (8-bit palette) BMP RLE-compressed
     * unless told otherwise: the way out, said where the user meets it. */
    static const char rewrite[] = "convert IN.bmp -compress none OUT.bmp, or save it as PNG";
    if (compress == 1 || compress == 2)
        return say(r, IMAGE_UNSUPPORTED,
                   "an RLE-compressed BMP (stb_image reads uncompressed ones; ImageMagick "
                   "writes gray BMPs so by default: %s)", rewrite);
    if (compress != 0 && compress != 3)
        return say(r, IMAGE_UNSUPPORTED,
                   "a BMP with compression %lu (stb_image reads uncompressed ones: %s)",
                   (unsigned long)compress, rewrite);
    if (compress == 3 && bpp != 16 && bpp != 32)
        return say(r, IMAGE_CORRUPT, "a %u-bit BMP with bit fields", (unsigned)bpp);
    if (hsz == 12 && bpp < 24)
        return say(r, IMAGE_UNSUPPORTED, "an OS/2 BMP with a palette (stb_image misreads it)");
    if (w == 0 || h == 0) return IMAGE_EMPTY;
    image_verdict v = gate_size(f, lim);
    if (v != IMAGE_OK) return v;

    /* Where stb_image starts reading pixels: after the palette it sizes from
     * the offset, or right after the header (and its bit fields), which the
     * offset must then name. */
    int64_t palette = 0;
    if (bpp < 16) {
        palette = ((int64_t)offset - 14 - hsz) / 4;
        if (offset > 0x7FFFFFFFu || palette < 1 || palette > 256)
            return say(r, IMAGE_CORRUPT, "a BMP palette of %lld entries (pixels at byte %lu)",
                       (long long)palette, (unsigned long)offset);
    } else {
        const uint32_t end = 14 + hsz + ((hsz == 40 || hsz == 56) && compress == 3 ? 12 : 0);
        if (offset != end)
            return say(r, IMAGE_UNSUPPORTED,
                       "BMP pixels at byte %lu, not right after the header "
                       "at %lu",
                       (unsigned long)offset, (unsigned long)end);
    }
    const uint64_t stride = ((uint64_t)w * bpp + 31) / 32 * 4;
    if ((uint64_t)offset + stride * (uint64_t)h > n)
        return say(r, IMAGE_CORRUPT,
                   "the file ends before its pixels do (%llu bytes, the header "
                   "needs %llu)",
                   (unsigned long long)n, (unsigned long long)(offset + stride * (uint64_t)h));
    /* 3 or 4 channels, then the conversion to one. */
    const uint64_t pixels = (uint64_t)w * (uint64_t)h;
    v = gate_memory(f, n, lim, pixels * 4 + pixels);
    if (v != IMAGE_OK || bpp > 8 || palette >= (1 << bpp)) return v;
    /* stb_image's palette is uninitialised past the file's entries. */
    for (int64_t y = 0; y < h; ++y) {
        const uint8_t *row = d + offset + (uint64_t)y * stride;
        for (int64_t x = 0; x < w; ++x) {
            const uint32_t index = bpp == 8   ? row[x]
                                   : bpp == 4 ? (uint32_t)(row[x / 2] >> (x % 2 ? 0 : 4)) & 15
                                              : (uint32_t)(row[x / 8] >> (7 - x % 8)) & 1;
            if (index >= palette)
                return say(r, IMAGE_CORRUPT,
                           "BMP pixel (%lld, %lld) uses colour %u of a "
                           "%lld-colour palette",
                           (long long)x, (long long)y, (unsigned)index, (long long)palette);
        }
    }
    return IMAGE_OK;
}

