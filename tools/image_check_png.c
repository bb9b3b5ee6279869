/* The PNG check: chunks, CRCs, and the data inflated to exactly its
 * declared size with its Adler-32. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb_image.h>

#include "image_formats.h"

/* The table is made for each chunk (2048 steps, a few microseconds): a
 * static one filled on first use is a data race once batch loads images
 * on several threads, one thread reading entries another has not written. */
static uint32_t crc32_of(const uint8_t *p, size_t n) {
    uint32_t crc_table[256];
    for (uint32_t k = 0; k < 256; ++k) {
        uint32_t c = k;
        for (int b = 0; b < 8; ++b) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        crc_table[k] = c;
    }
    uint32_t c = 0xFFFFFFFFu;
    for (size_t k = 0; k < n; ++k) c = crc_table[(c ^ p[k]) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

static uint32_t adler32_of(const uint8_t *p, size_t n) {
    uint32_t a = 1, b = 0;
    while (n > 0) {
        const size_t run = n < 5552 ? n : 5552; /* no overflow before the modulo */
        for (size_t k = 0; k < run; ++k) a += p[k], b += a;
        a %= 65521, b %= 65521;
        p += run, n -= run;
    }
    return b << 16 | a;
}

typedef struct png_facts {
    uint32_t depth, color, interlace, channels; /* channels as filtered: a palette index is 1 */
    int palette, trns;
    uint64_t filtered; /* bytes the image data inflates to, filter bytes included */
    uint64_t idat_count, idat_bytes;
    size_t first_idat;              /* offset of the first IDAT's data */
    uint64_t idata_cap, idata_peak; /* stb's IDAT buffer as it grows by doubling */
} png_facts;

/* Filtered bytes of a w x h pass: a filter byte and ceil(w*channels*depth/8) per row. */
static uint64_t png_rows(uint64_t w, uint64_t h, const png_facts *p) {
    if (w == 0 || h == 0) return 0;
    return ((w * p->channels * p->depth + 7) / 8 + 1) * h;
}

static const uint32_t adam7[4][7] = {
    {0, 4, 0, 2, 0, 1, 0}, {0, 0, 4, 0, 2, 0, 1}, {8, 8, 4, 4, 2, 2, 1}, {8, 8, 8, 4, 4, 2, 2}};

static uint64_t pass_w(uint64_t w, int k) {
    return (w - adam7[0][k] + adam7[2][k] - 1) / adam7[2][k];
}
static uint64_t pass_h(uint64_t h, int k) {
    return (h - adam7[1][k] + adam7[3][k] - 1) / adam7[3][k];
}

static image_verdict png_header(const uint8_t *d, size_t n, image_facts *f, png_facts *p,
                                const report *r) {
    if (n < 33) return say(r, IMAGE_CORRUPT, "the file ends inside the PNG header (IHDR)");
    if (memcmp(d + 12, "CgBI", 4) == 0)
        return say(r, IMAGE_UNSUPPORTED, "an Apple CgBI PNG (not a standard PNG)");
    if (memcmp(d + 12, "IHDR", 4) != 0 || be32(d + 8) != 13)
        return say(r, IMAGE_CORRUPT, "the first PNG chunk is not IHDR");
    if (crc32_of(d + 12, 17) != be32(d + 29))
        return say(r, IMAGE_CORRUPT, "the IHDR chunk's CRC does not match");
    const uint32_t w = be32(d + 16), h = be32(d + 20);
    p->depth = d[24], p->color = d[25], p->interlace = d[28];
    if (w > 0x7FFFFFFFu || h > 0x7FFFFFFFu)
        return say(r, IMAGE_CORRUPT, "the PNG size %lux%lu is out of range", (unsigned long)w,
                   (unsigned long)h);
    f->width = w, f->height = h;
    static const char *const colors[7] = {"gray",       NULL, "RGB", "palette",
                                          "gray+alpha", NULL, "RGBA"};
    static const uint32_t channels[7] = {1, 0, 3, 1, 2, 0, 4};
    const uint32_t dp = p->depth, c = p->color;
    const int depth_ok = c == 0   ? (dp == 1 || dp == 2 || dp == 4 || dp == 8 || dp == 16)
                         : c == 3 ? (dp == 1 || dp == 2 || dp == 4 || dp == 8)
                                  : (c == 2 || c == 4 || c == 6) && (dp == 8 || dp == 16);
    if (!depth_ok)
        return say(r, IMAGE_CORRUPT, "PNG bit depth %u with colour type %u", (unsigned)dp,
                   (unsigned)c);
    if (d[26] != 0 || d[27] != 0 || p->interlace > 1)
        return say(r, IMAGE_CORRUPT, "unknown PNG compression, filter or interlace method");
    p->channels = channels[c];
    p->palette = c == 3;
    snprintf(f->kind, sizeof f->kind, "%u-bit %s PNG%s", (unsigned)dp, colors[c],
             p->interlace ? " (interlaced)" : "");
    if (w == 0 || h == 0) return IMAGE_EMPTY;
    if (p->interlace) {
        p->filtered = 0;
        for (int k = 0; k < 7; ++k) p->filtered += png_rows(pass_w(w, k), pass_h(h, k), p);
    } else {
        p->filtered = png_rows(w, h, p);
    }
    return IMAGE_OK;
}

/* The chunks, as far as IEND: each inside the file, critical ones with a
 * matching CRC, IHDR first, PLTE before the data of a palette image, and
 * enough IDAT bytes to inflate to the image (deflate's best ratio is 1032:1). */
static image_verdict png_chunks(const uint8_t *d, size_t n, const image_facts *f, png_facts *p,
                                const report *r) {
    size_t pos = 33; /* past IHDR */
    int plte = 0;
    for (;;) {
        if (n - pos < 12) return say(r, IMAGE_CORRUPT, "the file ends before the PNG's IEND chunk");
        const uint32_t len = be32(d + pos);
        const uint8_t *type = d + pos + 4;
        char name[5] = {0};
        for (int k = 0; k < 4; ++k) {
            const uint8_t ch = type[k];
            if (!((ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z')))
                return say(r, IMAGE_CORRUPT, "a PNG chunk with a bad type at byte %zu", pos);
            name[k] = (char)ch;
        }
        if (len > 0x7FFFFFFFu || len > n - pos - 12)
            return say(r, IMAGE_CORRUPT, "the file ends inside PNG chunk %s", name);
        const int critical = name[0] >= 'A' && name[0] <= 'Z';
        if (critical && crc32_of(type, (size_t)len + 4) != be32(type + 4 + len))
            return say(r, IMAGE_CORRUPT, "PNG chunk %s has a bad CRC", name);
        const size_t data = pos + 8;
        pos = data + len + 4;
        if (strcmp(name, "IHDR") == 0) return say(r, IMAGE_CORRUPT, "a second IHDR chunk");
        if (strcmp(name, "CgBI") == 0)
            return say(r, IMAGE_UNSUPPORTED, "an Apple CgBI PNG (not a standard PNG)");
        if (strcmp(name, "PLTE") == 0) {
            if (len == 0 || len % 3 != 0 || len > 768)
                return say(r, IMAGE_CORRUPT, "a PLTE chunk of %lu bytes", (unsigned long)len);
            plte = 1;
        } else if (strcmp(name, "tRNS") == 0) {
            p->trns = 1;
        } else if (strcmp(name, "IDAT") == 0) {
            if (p->palette && !plte)
                return say(r, IMAGE_CORRUPT, "a palette PNG without a PLTE chunk before its data");
            if (p->idat_count++ == 0) p->first_idat = data;
            /* stb_image's buffer: the first chunk's size (at least 4096), doubled as needed. */
            if (p->idat_bytes + len > p->idata_cap) {
                const uint64_t old = p->idata_cap;
                if (p->idata_cap == 0) p->idata_cap = len > 4096 ? len : 4096;
                while (p->idat_bytes + len > p->idata_cap) p->idata_cap *= 2;
                p->idata_peak = max_u64(p->idata_peak, old + p->idata_cap);
            }
            p->idat_bytes += len;
        } else if (strcmp(name, "IEND") == 0) {
            break;
        } else if (critical) {
            return say(r, IMAGE_UNSUPPORTED, "an unknown critical PNG chunk %s", name);
        }
    }
    if (p->idat_count == 0) return say(r, IMAGE_CORRUPT, "the PNG has no image data (IDAT)");
    if (p->idat_bytes * 1032 < p->filtered)
        return say(r, IMAGE_CORRUPT,
                   "the PNG's %llu bytes of image data cannot hold %lldx%lld "
                   "pixels",
                   (unsigned long long)p->idat_bytes, (long long)f->width, (long long)f->height);
    return IMAGE_OK;
}

/* The most stb_image holds at once decoding to req channels (stbi__do_png;
 * 1, or 2 for gray and alpha): its IDAT buffer, the inflated rows (first
 * sized for a non-interlaced image, doubled if short), the image at the
 * file's depth and channels (plus the de-interlacing pass, the palette
 * expansion), then the conversions to req channels and to 8 bits; with
 * alpha, the caller's planes after (the decoded pixels and the alpha
 * plane, image_io.c). The check's own pass inflates into a buffer of the
 * exact size. */
static uint64_t png_decode_bytes(uint64_t w, uint64_t h, const png_facts *p, uint64_t req) {
    const uint64_t pixels = w * h, bytes = p->depth == 16 ? 2 : 1;
    const uint64_t out_n = p->channels + (p->trns && !p->palette ? 1 : 0);
    const uint64_t out = pixels * out_n * bytes;
    uint64_t zcap = (w * p->depth + 7) / 8 * h * p->channels + h, zpeak = zcap;
    while (zcap < p->filtered) zpeak = zcap + 2 * zcap, zcap *= 2;
    uint64_t image = out;
    if (p->interlace) {
        uint64_t biggest = 0;
        for (int k = 0; k < 7; ++k) biggest = max_u64(biggest, pass_w(w, k) * pass_h(h, k));
        image += biggest * out_n * bytes;
    }
    const uint64_t pal_n = p->trns ? 4 : 3;
    if (p->palette) image = max_u64(image, out + pixels * pal_n);
    const uint64_t final_n = p->palette ? pal_n : out_n;
    /* stb_image converts only to other channels; with alpha the caller
     * then holds the decoded pixels and the alpha plane. */
    uint64_t convert = final_n == req ? 0 : pixels * final_n * bytes + pixels * req * bytes;
    if (bytes == 2) convert = max_u64(convert, pixels * req * 2 + pixels * req);
    if (req == 2) convert = max_u64(convert, pixels * 3);
    uint64_t stb = p->idata_peak;
    stb = max_u64(stb, p->idata_cap + zpeak);
    stb = max_u64(stb, zcap + image);
    stb = max_u64(stb, convert);
    const uint64_t check = (p->idat_count > 1 ? p->idat_bytes : 0) + p->filtered + 1;
    return max_u64(stb, check);
}

/* The image data inflates to exactly the rows the header declares, and its
 * Adler-32 (which stb_image does not check) matches. */
static image_verdict png_inflate(const uint8_t *d, size_t n, const png_facts *p, const report *r) {
    (void)n;
    uint8_t *joined = NULL;
    const uint8_t *z = d + p->first_idat;
    if (p->idat_count > 1) {
        joined = malloc((size_t)p->idat_bytes);
        if (joined == NULL) return say(r, IMAGE_TOO_MUCH_MEMORY, "out of memory");
        size_t pos = 8, at = 0;
        for (;;) {
            const uint32_t len = be32(d + pos);
            if (memcmp(d + pos + 4, "IDAT", 4) == 0)
                memcpy(joined + at, d + pos + 8, len), at += len;
            if (memcmp(d + pos + 4, "IEND", 4) == 0) break;
            pos += (size_t)len + 12;
        }
        z = joined;
    }
    uint8_t *rows = malloc((size_t)p->filtered + 1);
    if (rows == NULL) {
        free(joined);
        return say(r, IMAGE_TOO_MUCH_MEMORY, "out of memory");
    }
    const int got = stbi_zlib_decode_buffer((char *)rows, (int)p->filtered + 1, (const char *)z,
                                            (int)p->idat_bytes);
    image_verdict v = IMAGE_OK;
    if (got < 0 && strcmp(stbi_failure_reason(), "output buffer limit") == 0)
        v = say(r, IMAGE_CORRUPT,
                "the PNG's image data inflates to more than the %llu bytes its "
                "header declares",
                (unsigned long long)p->filtered);
    else if (got < 0)
        v = say(r, IMAGE_CORRUPT, "the PNG's image data does not inflate (%s)",
                stbi_failure_reason());
    else if ((uint64_t)got != p->filtered)
        v = say(r, IMAGE_CORRUPT,
                "the PNG's image data inflates to %d bytes, not the %llu its "
                "header declares",
                got, (unsigned long long)p->filtered);
    else if (p->idat_bytes < 6 ||
             adler32_of(rows, (size_t)p->filtered) != be32(z + p->idat_bytes - 4))
        v = say(r, IMAGE_CORRUPT, "the PNG's image data fails its Adler-32 checksum");
    free(rows);
    free(joined);
    return v;
}

image_verdict png_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                               const report *r) {
    png_facts p;
    memset(&p, 0, sizeof p);
    image_verdict v = png_header(d, n, f, &p, r);
    if (v == IMAGE_OK) v = gate_size(f, lim);
    if (v == IMAGE_OK) v = png_chunks(d, n, f, &p, r);
    if (v == IMAGE_OK && (p.idat_bytes > INT_MAX || p.filtered >= INT_MAX))
        v = IMAGE_TOO_MUCH_MEMORY; /* past stb_image's int sizes */
    /* Colour types 4 and 6 carry alpha; tRNS gives the others one. */
    f->alpha = p.color == 4 || p.color == 6 || p.trns;
    if (v == IMAGE_OK)
        v = gate_memory(f, n, lim,
                        png_decode_bytes((uint64_t)f->width, (uint64_t)f->height, &p,
                                         lim->alpha && f->alpha ? 2 : 1));
    if (v == IMAGE_OK) v = png_inflate(d, n, &p, r);
    return v;
}

