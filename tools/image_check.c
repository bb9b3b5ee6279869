#include "image_check.h"

#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb_image.h>

/* stb_image's fixed-size state (its JPEG decoder's tables, PNG and zlib
 * contexts) and the allocator's headers, on top of the counted buffers:
 * valgrind's heap peaks stay 62-64 KiB under the estimates with it. */
#define DECODE_OVERHEAD ((uint64_t)64 << 10)

/* More scans than any encoder writes: each one is a pass over the image,
 * so this bounds the time a small progressive file can take. */
#define JPEG_MAX_SCANS 128

static uint32_t be16(const uint8_t *p) {
    return (uint32_t)p[0] << 8 | p[1];
}
static uint32_t be32(const uint8_t *p) {
    return be16(p) << 16 | be16(p + 2);
}
static uint32_t le16(const uint8_t *p) {
    return (uint32_t)p[1] << 8 | p[0];
}
static uint32_t le32(const uint8_t *p) {
    return le16(p + 2) << 16 | le16(p);
}
static uint64_t max_u64(uint64_t a, uint64_t b) {
    return a > b ? a : b;
}

typedef struct report {
    char *why;
    size_t size;
} report;

static image_verdict say(const report *r, image_verdict v, const char *format, ...) {
    va_list ap;
    va_start(ap, format);
    vsnprintf(r->why, r->size, format, ap);
    va_end(ap);
    return v;
}

/* The pixel limits, from the header alone. */
static image_verdict gate_size(const image_facts *f, const image_limits *lim) {
    if (f->width > lim->max_side || f->height > lim->max_side ||
        f->width * f->height > lim->max_pixels)
        return IMAGE_TOO_LARGE;
    return IMAGE_OK;
}

/* The memory limit: the file's bytes are held during the whole decode. */
static image_verdict gate_memory(image_facts *f, size_t size, const image_limits *lim,
                                 uint64_t decode_bytes) {
    f->decode_bytes = decode_bytes + DECODE_OVERHEAD;
    return (uint64_t)size + f->decode_bytes > lim->max_bytes ? IMAGE_TOO_MUCH_MEMORY : IMAGE_OK;
}

/* ---- PNG ----------------------------------------------------------------- */

static uint32_t crc_table[256];

static uint32_t crc32_of(const uint8_t *p, size_t n) {
    if (crc_table[1] == 0)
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

/* The most stb_image holds at once decoding to one channel (stbi__do_png):
 * its IDAT buffer, the inflated rows (first sized for a non-interlaced
 * image, doubled if short), the image at the file's depth and channels (plus
 * the de-interlacing pass, the palette expansion), then the conversions to
 * one channel and to 8 bits. The check's own pass inflates into a buffer of
 * the exact size. */
static uint64_t png_decode_bytes(uint64_t w, uint64_t h, const png_facts *p) {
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
    uint64_t convert = pixels * final_n * bytes + pixels * bytes;
    if (bytes == 2) convert = max_u64(convert, pixels * 2 + pixels);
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

static image_verdict png_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                               const report *r) {
    png_facts p;
    memset(&p, 0, sizeof p);
    image_verdict v = png_header(d, n, f, &p, r);
    if (v == IMAGE_OK) v = gate_size(f, lim);
    if (v == IMAGE_OK) v = png_chunks(d, n, f, &p, r);
    if (v == IMAGE_OK && (p.idat_bytes > INT_MAX || p.filtered >= INT_MAX))
        v = IMAGE_TOO_MUCH_MEMORY; /* past stb_image's int sizes */
    if (v == IMAGE_OK)
        v = gate_memory(f, n, lim, png_decode_bytes((uint64_t)f->width, (uint64_t)f->height, &p));
    if (v == IMAGE_OK) v = png_inflate(d, n, &p, r);
    return v;
}

/* ---- BMP ----------------------------------------------------------------- */

static image_verdict bmp_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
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
    if (compress == 1 || compress == 2)
        return say(r, IMAGE_UNSUPPORTED,
                   "an RLE-compressed BMP (stb_image reads uncompressed ones)");
    if (compress != 0 && compress != 3)
        return say(r, IMAGE_UNSUPPORTED,
                   "a BMP with compression %lu (stb_image reads "
                   "uncompressed ones)",
                   (unsigned long)compress);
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

/* ---- PGM/PPM -------------------------------------------------------------- */

static int pnm_space(uint8_t c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

/* Whitespace and # comments, as stb_image skips them; pos is at c's byte. */
static void pnm_skip(const uint8_t *d, size_t n, size_t *pos) {
    for (;;) {
        while (*pos < n && pnm_space(d[*pos])) ++*pos;
        if (*pos >= n || d[*pos] != '#') return;
        while (*pos < n && d[*pos] != '\n' && d[*pos] != '\r') ++*pos;
    }
}

/* A decimal field; -1 when there is none, -2 when it is too long for stb_image's int. */
static int64_t pnm_number(const uint8_t *d, size_t n, size_t *pos) {
    int64_t value = -1;
    int digits = 0;
    while (*pos < n && d[*pos] >= '0' && d[*pos] <= '9') {
        value = (value < 0 ? 0 : value) * 10 + (d[(*pos)++] - '0');
        if (++digits > 9) return -2;
    }
    return value;
}

static image_verdict pnm_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                               const report *r) {
    const int channels = d[1] == '6' ? 3 : 1;
    snprintf(f->kind, sizeof f->kind, "%s", channels == 3 ? "PPM" : "PGM");
    size_t pos = 2;
    int64_t field[3];
    static const char *const names[3] = {"width", "height", "maximum value"};
    for (int k = 0; k < 3; ++k) {
        pnm_skip(d, n, &pos);
        field[k] = pnm_number(d, n, &pos);
        if (field[k] < 0)
            return say(r, IMAGE_CORRUPT, "the %s header's %s is %s", f->kind, names[k],
                       field[k] == -2 ? "too long"
                       : pos >= n     ? "missing"
                                      : "not a number");
    }
    /* One whitespace byte, then the samples. */
    if (pos >= n || !pnm_space(d[pos]))
        return say(r, IMAGE_CORRUPT, "the %s header does not end in whitespace", f->kind);
    ++pos;
    f->width = field[0], f->height = field[1];
    if (field[2] == 0 || field[2] > 65535)
        return say(r, IMAGE_CORRUPT, "the %s's maximum value is %lld", f->kind,
                   (long long)field[2]);
    if (field[2] != 255)
        return say(r, IMAGE_UNSUPPORTED,
                   "a %s with maximum value %lld (only 255 is read: "
                   "stb_image 2.27 misreads 16-bit samples and does not rescale others)",
                   f->kind, (long long)field[2]);
    if (f->width == 0 || f->height == 0) return IMAGE_EMPTY;
    image_verdict v = gate_size(f, lim);
    if (v != IMAGE_OK) return v;
    const uint64_t samples = (uint64_t)f->width * (uint64_t)f->height * (uint64_t)channels;
    if (n - pos < samples)
        return say(r, IMAGE_CORRUPT,
                   "the file ends before its pixels do (%llu of %llu sample "
                   "bytes)",
                   (unsigned long long)(n - pos), (unsigned long long)samples);
    /* The samples, then (PPM) the conversion to one channel. */
    return gate_memory(f, n, lim, samples + (channels == 3 ? samples / 3 : 0));
}

/* ---- JPEG ---------------------------------------------------------------- */

/* A Huffman table as JPEG defines it: codes of each length 1..16 assigned
 * in order; the codes of length L are first[L] .. end[L]-1. */
typedef struct huff {
    int defined;
    uint8_t symbol[256];
    int32_t first[17], end[17], index[17];
    uint16_t fast[1 << 9]; /* by the next 9 bits: length << 8 | symbol, 0 for a longer code */
} huff;

typedef struct jpeg_comp {
    int id, h, v, tq, td, ta;
    int64_t bw, bh; /* blocks stb_image allocates (whole MCUs) */
    int64_t cw, ch; /* blocks with pixels: a one-component scan's extent */
    int scanned, dc_done;
    uint64_t *nonzero; /* progressive: the coefficients (bits 1..63) set so far, per block */
} jpeg_comp;

typedef struct bits {
    const uint8_t *d;
    size_t n, pos;
    uint64_t acc;    /* next bits from the top */
    int count, stop; /* bits in acc; stop: pos is at a marker or the end */
} bits;

typedef enum jpeg_pass { JPEG_HEADER, JPEG_WALK, JPEG_DECODE } jpeg_pass;

typedef struct jpeg {
    const uint8_t *d;
    size_t n, pos;
    const report *r;
    jpeg_pass pass;
    int frame, progressive, nc, hmax, vmax, scans;
    int64_t w, h, mcux, mcuy;
    uint32_t restart;
    int dqt[4];
    huff dc[4], ac[4];
    jpeg_comp comp[4];
    /* the scan being decoded */
    int ns, order[4], ss, se, ah, al;
    int32_t pred[4];
    uint32_t eob_run;
    bits b;
    int failed; /* a scan's data went wrong; why says how */
} jpeg;

static void bits_fill(bits *b) {
    while (b->count <= 56 && !b->stop) {
        if (b->pos >= b->n) {
            b->stop = 1;
            break;
        }
        const uint8_t byte = b->d[b->pos];
        if (byte == 0xFF) {
            /* As stb_image reads: fill bytes, then 0 for a data byte 0xFF or a marker. */
            size_t q = b->pos + 1;
            while (q < b->n && b->d[q] == 0xFF) ++q;
            if (q >= b->n || b->d[q] != 0) {
                b->stop = 1;
                break;
            }
            b->pos = q + 1;
        } else {
            b->pos++;
        }
        b->acc |= (uint64_t)byte << (56 - b->count);
        b->count += 8;
    }
}

/* n bits (1..16) as an unsigned number, or -1 past the scan's data. */
static int32_t get_bits(jpeg *j, int n) {
    bits *b = &j->b;
    if (b->count < n) bits_fill(b);
    if (b->count < n) {
        if (!j->failed)
            say(j->r, IMAGE_CORRUPT, "the JPEG's image data ends early (scan %d)", j->scans);
        j->failed = 1;
        return -1;
    }
    const int32_t v = (int32_t)(b->acc >> (64 - n));
    b->acc <<= n;
    b->count -= n;
    return v;
}

static int32_t extend(int32_t v, int s) {
    return v < (1 << (s - 1)) ? v - (1 << s) + 1 : v;
}

static int decode_symbol(jpeg *j, const huff *t) {
    bits *b = &j->b;
    if (b->count < 16) bits_fill(b);
    const uint32_t peek = (uint32_t)(b->acc >> 48);
    const uint16_t hit = t->fast[peek >> 7];
    if (hit != 0 && hit >> 8 <= b->count) {
        b->acc <<= hit >> 8;
        b->count -= hit >> 8;
        return hit & 0xFF;
    }
    for (int len = 1; len <= 16; ++len) {
        const int32_t code = (int32_t)(peek >> (16 - len));
        if (code < t->end[len]) {
            if (len > b->count) break;
            b->acc <<= len;
            b->count -= len;
            return t->symbol[t->index[len] + code - t->first[len]];
        }
    }
    if (!j->failed)
        say(j->r, IMAGE_CORRUPT, "%s in the JPEG's image data (scan %d)",
            b->count < 16 && b->stop ? "the data ends early" : "a bad Huffman code", j->scans);
    j->failed = 1;
    return -1;
}

static int bad_data(jpeg *j, const char *what) {
    if (!j->failed)
        say(j->r, IMAGE_CORRUPT, "%s in the JPEG's image data (scan %d)", what, j->scans);
    j->failed = 1;
    return -1;
}

/* A DC difference; the running value stays within 16 bits, so that stb_image's
 * products with it stay within int. */
static int dc_step(jpeg *j, int c, const huff *t) {
    const int s = decode_symbol(j, t);
    if (s < 0) return -1;
    if (s > 11) return bad_data(j, "a DC difference of more than 11 bits");
    int32_t diff = 0;
    if (s > 0) {
        const int32_t v = get_bits(j, s);
        if (v < 0) return -1;
        diff = extend(v, s);
    }
    j->pred[c] += diff;
    if (j->pred[c] > 32767 || j->pred[c] < -32767) return bad_data(j, "a DC value out of range");
    return 0;
}

/* The block decoders consume the bits exactly as stb_image 2.27's do, and
 * refuse (where stb_image would run on, read past the data or overflow)
 * runs past the block's end, codes past the scan's data, and coefficients
 * that would not survive its 16-bit store. */
static int baseline_block(jpeg *j, int c) {
    const jpeg_comp *k = &j->comp[c];
    if (dc_step(j, c, &j->dc[k->td]) < 0) return -1;
    for (int i = 1; i < 64;) {
        const int rs = decode_symbol(j, &j->ac[k->ta]);
        if (rs < 0) return -1;
        const int run = rs >> 4, size = rs & 15;
        if (size == 0) {
            if (run == 0) break;
            if (run != 15) return bad_data(j, "a bad AC code");
            i += 16;
            if (i > 64) return bad_data(j, "a zero run past the block's end");
            continue;
        }
        i += run;
        if (i > 63) return bad_data(j, "a coefficient past the block's end");
        if (get_bits(j, size) < 0) return -1;
        ++i;
    }
    return 0;
}

static int dc_block(jpeg *j, int c) {
    if (j->ah == 0) return dc_step(j, c, &j->dc[j->comp[c].td]);
    return get_bits(j, 1) < 0 ? -1 : 0;
}

static int eob_run(jpeg *j, int run) {
    j->eob_run = (1u << run) - 1;
    if (run > 0) {
        const int32_t extra = get_bits(j, run);
        if (extra < 0) return -1;
        j->eob_run += (uint32_t)extra;
    }
    return 0;
}

static int ac_first_block(jpeg *j, int c, uint64_t *nz) {
    if (j->eob_run > 0) {
        --j->eob_run;
        return 0;
    }
    for (int i = j->ss; i <= j->se;) {
        const int rs = decode_symbol(j, &j->ac[j->comp[c].ta]);
        if (rs < 0) return -1;
        const int run = rs >> 4, size = rs & 15;
        if (size == 0) {
            if (run < 15) return eob_run(j, run);
            i += 16;
            if (i > j->se + 1) return bad_data(j, "a zero run past the band's end");
            continue;
        }
        i += run;
        if (i > j->se) return bad_data(j, "a coefficient past the band's end");
        const int32_t v = get_bits(j, size);
        if (v < 0) return -1;
        const int32_t value = extend(v, size);
        if ((value < 0 ? -value : value) > (32767 >> j->al))
            return bad_data(j, "a coefficient out of range");
        *nz |= (uint64_t)1 << i;
        ++i;
    }
    return 0;
}

static int ac_refine_block(jpeg *j, int c, uint64_t *nz) {
    if (j->eob_run > 0) {
        --j->eob_run;
        for (int i = j->ss; i <= j->se; ++i)
            if ((*nz >> i & 1) && get_bits(j, 1) < 0) return -1;
        return 0;
    }
    int i = j->ss;
    do {
        const int rs = decode_symbol(j, &j->ac[j->comp[c].ta]);
        if (rs < 0) return -1;
        int run = rs >> 4;
        const int size = rs & 15;
        int place = 0;
        if (size == 0) {
            if (run < 15) {
                if (eob_run(j, run) < 0) return -1;
                run = 64; /* corrections to the band's end */
            } else {
                place = 1; /* sixteen zeros, the last one "placed" */
            }
        } else {
            if (size != 1) return bad_data(j, "a refinement of more than one bit");
            if (get_bits(j, 1) < 0) return -1;
            place = 2;
        }
        int placed = 0;
        while (i <= j->se) {
            const int at = i++;
            if (*nz >> at & 1) {
                if (get_bits(j, 1) < 0) return -1;
            } else if (run == 0) {
                if (place == 2) *nz |= (uint64_t)1 << at;
                placed = 1;
                break;
            } else {
                --run;
            }
        }
        if (place && !placed) return bad_data(j, "a coefficient past the band's end");
    } while (i <= j->se);
    return 0;
}

static int decode_block(jpeg *j, int c, int64_t bx, int64_t by) {
    if (!j->progressive) return baseline_block(j, c);
    if (j->ss == 0) return dc_block(j, c);
    uint64_t *nz = &j->comp[c].nonzero[by * j->comp[c].bw + bx];
    return j->ah == 0 ? ac_first_block(j, c, nz) : ac_refine_block(j, c, nz);
}

/* Between restart intervals: nothing but the last byte's padding, then RSTn. */
static int restart_marker(jpeg *j) {
    bits *b = &j->b;
    bits_fill(b);
    if (!b->stop || b->count >= 8 || b->pos >= b->n) return bad_data(j, "a missing restart marker");
    size_t q = b->pos;
    while (q < b->n && b->d[q] == 0xFF) ++q;
    if (q >= b->n || b->d[q] < 0xD0 || b->d[q] > 0xD7)
        return bad_data(j, "a missing restart marker");
    b->pos = q + 1;
    b->acc = 0, b->count = 0, b->stop = 0;
    memset(j->pred, 0, sizeof j->pred);
    j->eob_run = 0;
    return 0;
}

/* One scan's data, every MCU of it, as stb_image walks them. */
static int decode_scan(jpeg *j) {
    memset(&j->b, 0, sizeof j->b);
    j->b.d = j->d, j->b.n = j->n, j->b.pos = j->pos;
    memset(j->pred, 0, sizeof j->pred);
    j->eob_run = 0;
    int64_t todo = j->restart ? (int64_t)j->restart : -1;
    if (j->ns == 1) {
        const int c = j->order[0];
        const jpeg_comp *k = &j->comp[c];
        for (int64_t y = 0; y < k->ch; ++y)
            for (int64_t x = 0; x < k->cw; ++x) {
                if (decode_block(j, c, x, y) < 0) return -1;
                if (--todo == 0 && !(y == k->ch - 1 && x == k->cw - 1)) {
                    if (restart_marker(j) < 0) return -1;
                    todo = j->restart;
                }
            }
    } else {
        for (int64_t my = 0; my < j->mcuy; ++my)
            for (int64_t mx = 0; mx < j->mcux; ++mx) {
                for (int s = 0; s < j->ns; ++s) {
                    const int c = j->order[s];
                    const jpeg_comp *k = &j->comp[c];
                    for (int y = 0; y < k->v; ++y)
                        for (int x = 0; x < k->h; ++x)
                            if (decode_block(j, c, mx * k->h + x, my * k->v + y) < 0) return -1;
                }
                if (--todo == 0 && !(my == j->mcuy - 1 && mx == j->mcux - 1)) {
                    if (restart_marker(j) < 0) return -1;
                    todo = j->restart;
                }
            }
    }
    j->pos = j->b.pos;
    return 0;
}

/* Past a scan's data: the next marker that is not a restart (nor a stuffed 0). */
static size_t next_marker(const uint8_t *d, size_t n, size_t pos) {
    while (pos + 1 < n) {
        const uint8_t *ff = memchr(d + pos, 0xFF, n - pos - 1);
        if (ff == NULL) break;
        pos = (size_t)(ff - d);
        const uint8_t m = d[pos + 1];
        if (m != 0 && m != 0xFF && (m < 0xD0 || m > 0xD7)) return pos;
        ++pos;
    }
    return n;
}

static image_verdict jpeg_sof(jpeg *j, image_facts *f, const uint8_t *s, uint32_t len, int m) {
    const report *r = j->r;
    if (j->frame) return say(r, IMAGE_CORRUPT, "a second JPEG frame header (SOF)");
    j->frame = 1;
    j->progressive = m == 0xC2;
    snprintf(f->kind, sizeof f->kind, "%s JPEG", j->progressive ? "progressive" : "baseline");
    if (len < 6) return say(r, IMAGE_CORRUPT, "a short JPEG frame header");
    j->h = be16(s + 1), j->w = be16(s + 3), j->nc = s[5];
    f->width = j->w, f->height = j->h;
    if (s[0] != 8)
        return say(r, IMAGE_UNSUPPORTED, "a JPEG of %d-bit samples (stb_image reads 8-bit)", s[0]);
    if (j->nc != 1 && j->nc != 3 && j->nc != 4)
        return say(r, IMAGE_UNSUPPORTED, "a JPEG of %d components (stb_image reads 1, 3 or 4)",
                   j->nc);
    if (len != 6 + 3 * (uint32_t)j->nc)
        return say(r, IMAGE_CORRUPT, "a bad JPEG frame header length");
    j->hmax = 1, j->vmax = 1;
    for (int c = 0; c < j->nc; ++c) {
        jpeg_comp *k = &j->comp[c];
        k->id = s[6 + 3 * c], k->h = s[7 + 3 * c] >> 4, k->v = s[7 + 3 * c] & 15,
        k->tq = s[8 + 3 * c];
        if (k->h < 1 || k->h > 4 || k->v < 1 || k->v > 4 || k->tq > 3)
            return say(r, IMAGE_CORRUPT, "a bad JPEG component (sampling or table)");
        for (int e = 0; e < c; ++e)
            if (j->comp[e].id == k->id)
                return say(r, IMAGE_CORRUPT, "two JPEG components with one id");
        if (k->h > j->hmax) j->hmax = k->h;
        if (k->v > j->vmax) j->vmax = k->v;
    }
    if (j->w == 0) return IMAGE_EMPTY;
    if (j->h == 0)
        return say(r, IMAGE_UNSUPPORTED,
                   "a JPEG whose height is set later (DNL), which stb_image "
                   "does not read");
    for (int c = 0; c < j->nc; ++c)
        if (j->hmax % j->comp[c].h != 0 || j->vmax % j->comp[c].v != 0)
            return say(r, IMAGE_UNSUPPORTED, "JPEG subsampling that is not a whole ratio");
    j->mcux = (j->w + 8 * j->hmax - 1) / (8 * j->hmax);
    j->mcuy = (j->h + 8 * j->vmax - 1) / (8 * j->vmax);
    for (int c = 0; c < j->nc; ++c) {
        jpeg_comp *k = &j->comp[c];
        k->bw = j->mcux * k->h, k->bh = j->mcuy * k->v;
        k->cw = ((j->w * k->h + j->hmax - 1) / j->hmax + 7) / 8;
        k->ch = ((j->h * k->v + j->vmax - 1) / j->vmax + 7) / 8;
    }
    return IMAGE_OK;
}

/* stb_image's own checks (stbi__process_marker), and the sum of counts that
 * it does not make: more than 256 codes overrun its tables. */
static image_verdict jpeg_dht(jpeg *j, const uint8_t *s, uint32_t len) {
    const report *r = j->r;
    while (len > 0) {
        if (len < 17) return say(r, IMAGE_CORRUPT, "a JPEG Huffman table (DHT) cut short");
        const int tc = s[0] >> 4, th = s[0] & 15;
        if (tc > 1 || th > 3)
            return say(r, IMAGE_CORRUPT, "a JPEG Huffman table of class %d, id %d", tc, th);
        huff *t = tc == 0 ? &j->dc[th] : &j->ac[th];
        uint32_t total = 0;
        for (int l = 1; l <= 16; ++l) total += s[l];
        if (total > 256)
            return say(r, IMAGE_CORRUPT,
                       "a JPEG Huffman table (DHT) whose counts sum to %u, more "
                       "than 256",
                       (unsigned)total);
        int32_t code = 0, index = 0;
        for (int l = 1; l <= 16; ++l) {
            t->first[l] = code, t->index[l] = index;
            code += s[l], index += s[l];
            t->end[l] = code;
            if (code > (1 << l))
                return say(r, IMAGE_CORRUPT, "a JPEG Huffman table with too many short codes");
            code <<= 1;
        }
        if (len - 17 < total) return say(r, IMAGE_CORRUPT, "a JPEG Huffman table (DHT) cut short");
        memset(t->symbol, 0, sizeof t->symbol);
        memcpy(t->symbol, s + 17, total);
        memset(t->fast, 0, sizeof t->fast);
        for (int l = 1; l <= 9; ++l)
            for (int32_t c = t->first[l]; c < t->end[l]; ++c)
                for (int32_t low = 0; low < 1 << (9 - l); ++low)
                    t->fast[c << (9 - l) | low] =
                        (uint16_t)(l << 8 | t->symbol[t->index[l] + c - t->first[l]]);
        t->defined = 1;
        s += 17 + total, len -= 17 + total;
    }
    return IMAGE_OK;
}

static image_verdict jpeg_dqt(jpeg *j, const uint8_t *s, uint32_t len) {
    while (len > 0) {
        const int p = s[0] >> 4, t = s[0] & 15;
        if (p > 1 || t > 3)
            return say(j->r, IMAGE_CORRUPT, "a JPEG quantisation table of precision %d, id %d", p,
                       t);
        const uint32_t size = 1 + 64 * (p + 1u);
        if (len < size)
            return say(j->r, IMAGE_CORRUPT, "a JPEG quantisation table (DQT) cut short");
        j->dqt[t] = 1;
        s += size, len -= size;
    }
    return IMAGE_OK;
}

static image_verdict jpeg_sos(jpeg *j, const uint8_t *s, uint32_t len) {
    const report *r = j->r;
    if (!j->frame) return say(r, IMAGE_CORRUPT, "JPEG image data (SOS) before the frame header");
    if (++j->scans > JPEG_MAX_SCANS)
        return say(r, IMAGE_UNSUPPORTED, "a JPEG of more than %d scans", JPEG_MAX_SCANS);
    j->ns = len > 0 ? s[0] : 0;
    if (j->ns < 1 || j->ns > j->nc || len != 4 + 2 * (uint32_t)j->ns)
        return say(r, IMAGE_CORRUPT, "a bad JPEG scan header");
    for (int i = 0; i < j->ns; ++i) {
        int c = 0;
        while (c < j->nc && j->comp[c].id != s[1 + 2 * i]) ++c;
        if (c == j->nc) return say(r, IMAGE_CORRUPT, "a JPEG scan of an unknown component");
        for (int e = 0; e < i; ++e)
            if (j->order[e] == c)
                return say(r, IMAGE_CORRUPT, "a JPEG scan names a component twice");
        j->order[i] = c;
        j->comp[c].td = s[2 + 2 * i] >> 4, j->comp[c].ta = s[2 + 2 * i] & 15;
        if (j->comp[c].td > 3 || j->comp[c].ta > 3)
            return say(r, IMAGE_CORRUPT, "a bad JPEG scan table");
    }
    const uint8_t *t = s + 1 + 2 * j->ns;
    j->ss = t[0], j->se = t[1], j->ah = t[2] >> 4, j->al = t[2] & 15;
    if (!j->progressive) {
        if (j->ss != 0 || j->ah != 0 || j->al != 0)
            return say(r, IMAGE_CORRUPT, "a bad baseline JPEG scan");
        j->se = 63;
    } else if (j->ss > j->se || j->se > 63 || j->ah > 13 || j->al > 13 ||
               (j->ss == 0 && j->se != 0) || (j->ss > 0 && j->ns != 1)) {
        return say(r, IMAGE_CORRUPT, "a bad progressive JPEG scan");
    }
    for (int i = 0; i < j->ns; ++i) {
        jpeg_comp *k = &j->comp[j->order[i]];
        if (!j->dqt[k->tq])
            return say(r, IMAGE_CORRUPT, "a JPEG scan before its quantisation table");
        const int dc = !j->progressive || (j->ss == 0 && j->ah == 0),
                  ac = !j->progressive || j->ss > 0;
        if ((dc && !j->dc[k->td].defined) || (ac && !j->ac[k->ta].defined))
            return say(r, IMAGE_CORRUPT, "a JPEG scan before its Huffman table");
        /* stb_image keeps coefficients in memory that only a first DC scan clears. */
        if (j->progressive && j->ss == 0 && j->ah == 0) {
            if (k->dc_done)
                return say(r, IMAGE_CORRUPT, "a second first DC scan of a JPEG component");
            k->dc_done = 1;
        } else if (j->progressive && !k->dc_done) {
            return say(r, IMAGE_CORRUPT, "a progressive JPEG scan before its component's DC scan");
        }
        k->scanned = 1;
    }
    return IMAGE_OK;
}

/* Blocks in the scan and the fewest bits they take: a baseline block at
 * least a DC and an end-of-block code, a DC block one bit; AC scans may
 * cover thousands of blocks with one end-of-band run. */
static uint64_t scan_min_bits(const jpeg *j) {
    if (j->progressive && j->ss > 0) return 0;
    uint64_t blocks = 0;
    if (j->ns == 1) {
        blocks = (uint64_t)(j->comp[j->order[0]].cw * j->comp[j->order[0]].ch);
    } else {
        for (int i = 0; i < j->ns; ++i)
            blocks += (uint64_t)(j->comp[j->order[i]].h * j->comp[j->order[i]].v);
        blocks *= (uint64_t)(j->mcux * j->mcuy);
    }
    return j->progressive ? blocks : 2 * blocks;
}

/* The marker segments from SOI to EOI. JPEG_HEADER stops after the frame
 * header; JPEG_WALK skips each scan's data by its markers; JPEG_DECODE
 * decodes it. */
static image_verdict jpeg_walk(jpeg *j, image_facts *f) {
    const report *r = j->r;
    const uint8_t *d = j->d;
    const size_t n = j->n;
    j->pos = 2;
    for (;;) {
        if (j->pos >= n || d[j->pos] != 0xFF)
            return say(r, IMAGE_CORRUPT,
                       j->pos >= n ? "the file ends before the JPEG's end (EOI)"
                                   : "no JPEG marker where one should be");
        while (j->pos < n && d[j->pos] == 0xFF) ++j->pos;
        if (j->pos >= n) return say(r, IMAGE_CORRUPT, "the file ends before the JPEG's end (EOI)");
        const int m = d[j->pos++];
        if (m == 0xD9) break;
        if (m == 0xD8 || m == 0x01 || (m >= 0xD0 && m <= 0xD7) || m == 0)
            return say(r, IMAGE_CORRUPT, "a JPEG marker 0x%02X out of place", m);
        if (n - j->pos < 2 || be16(d + j->pos) < 2 || be16(d + j->pos) > n - j->pos)
            return say(r, IMAGE_CORRUPT, "the file ends inside a JPEG segment (marker 0x%02X)", m);
        const uint32_t len = be16(d + j->pos) - 2;
        const uint8_t *s = d + j->pos + 2;
        j->pos += 2 + len;
        image_verdict v = IMAGE_OK;
        if (m == 0xC0 || m == 0xC1 || m == 0xC2) {
            v = jpeg_sof(j, f, s, len, m);
            if (v == IMAGE_OK && j->pass == JPEG_HEADER) return IMAGE_OK;
            if (v == IMAGE_OK && j->pass == JPEG_DECODE && j->progressive)
                for (int c = 0; c < j->nc; ++c) {
                    jpeg_comp *k = &j->comp[c];
                    k->nonzero = calloc((size_t)(k->bw * k->bh), sizeof *k->nonzero);
                    if (k->nonzero == NULL) return say(r, IMAGE_TOO_MUCH_MEMORY, "out of memory");
                }
        } else if (m >= 0xC3 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
            return say(r, IMAGE_UNSUPPORTED,
                       "a %s JPEG (stb_image reads baseline and progressive "
                       "Huffman-coded ones)",
                       m & 8       ? "arithmetic-coded"
                       : m == 0xC3 ? "lossless"
                                   : "hierarchical");
        } else if (m == 0xCC) {
            return say(r, IMAGE_UNSUPPORTED,
                       "an arithmetic-coded JPEG (stb_image reads Huffman-coded ones)");
        } else if (m == 0xC4) {
            v = jpeg_dht(j, s, len);
        } else if (m == 0xDB) {
            v = jpeg_dqt(j, s, len);
        } else if (m == 0xDD) {
            if (len != 2) return say(r, IMAGE_CORRUPT, "a bad JPEG restart interval (DRI)");
            j->restart = be16(s);
        } else if (m == 0xDA) {
            v = jpeg_sos(j, s, len);
            if (v != IMAGE_OK) return v;
            if (j->pass == JPEG_DECODE) {
                if (decode_scan(j) < 0) return IMAGE_CORRUPT;
            } else {
                const size_t end = next_marker(d, n, j->pos);
                if ((uint64_t)(end - j->pos) * 8 < scan_min_bits(j))
                    return say(r, IMAGE_CORRUPT,
                               end >= n
                                   ? "the file ends inside the JPEG's image data"
                                   : "the JPEG's scan %d is too short for its %lldx%lld pixels",
                               j->scans, (long long)j->w, (long long)j->h);
            }
            j->pos = next_marker(d, n, j->pos);
            if (j->pos >= n)
                return say(r, IMAGE_CORRUPT, "the file ends inside the JPEG's image data");
        } else if (m == 0xDC) {
            if (!j->frame || len != 2 || be16(s) != j->h)
                return say(r, IMAGE_CORRUPT, "a bad JPEG DNL marker");
        } else if (!((m >= 0xE0 && m <= 0xEF) || m == 0xFE)) {
            return say(r, IMAGE_UNSUPPORTED, "an unknown JPEG marker 0x%02X", m);
        }
        if (v != IMAGE_OK) return v;
    }
    if (!j->frame) return say(r, IMAGE_CORRUPT, "a JPEG without a frame header (SOF)");
    if (j->scans == 0) return say(r, IMAGE_CORRUPT, "a JPEG without image data (SOS)");
    for (int c = 0; c < j->nc; ++c)
        if (!j->comp[c].scanned || (j->progressive && !j->comp[c].dc_done))
            return say(r, IMAGE_CORRUPT, "a JPEG whose component %d has no image data", c + 1);
    return IMAGE_OK;
}

/* stb_image's buffers (stbi__process_frame_header, load_jpeg_image): each
 * component's samples in whole MCUs (and, progressive, its 16-bit
 * coefficients), a line buffer each and the one-channel output; the check
 * holds a 64-bit mask per block of a progressive image. */
static uint64_t jpeg_decode_bytes(const jpeg *j) {
    uint64_t stb = (uint64_t)(j->w * j->h) + 1, check = 0;
    for (int c = 0; c < j->nc; ++c) {
        const uint64_t samples = (uint64_t)(j->comp[c].bw * j->comp[c].bh) * 64;
        stb += samples + 15 + (uint64_t)j->w + 3;
        if (j->progressive) stb += 2 * samples + 15, check += samples / 8;
    }
    return max_u64(stb, check);
}

static void jpeg_free(jpeg *j) {
    for (int c = 0; c < 4; ++c) free(j->comp[c].nonzero);
}

static image_verdict jpeg_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                                const report *r) {
    jpeg *j = calloc(1, sizeof *j);
    if (j == NULL) return say(r, IMAGE_TOO_MUCH_MEMORY, "out of memory");
    image_verdict v = IMAGE_OK;
    for (int pass = JPEG_HEADER; pass <= JPEG_DECODE && v == IMAGE_OK; ++pass) {
        jpeg_free(j);
        memset(j, 0, sizeof *j);
        j->d = d, j->n = n, j->r = r, j->pass = (jpeg_pass)pass;
        v = jpeg_walk(j, f);
        if (v == IMAGE_OK && pass == JPEG_HEADER) v = gate_size(f, lim);
        if (v == IMAGE_OK && pass == JPEG_WALK) v = gate_memory(f, n, lim, jpeg_decode_bytes(j));
    }
    jpeg_free(j);
    free(j);
    return v;
}

/* ---- signatures ---------------------------------------------------------- */

static int starts(const uint8_t *d, size_t n, const char *magic, size_t len) {
    return n >= len && memcmp(d, magic, len) == 0;
}

/* Formats stb_image (or others) read that the tool refuses, named by their
 * first bytes so that the message can say what the file is. */
static const char *foreign_name(const uint8_t *d, size_t n) {
    static const struct {
        const char *magic;
        size_t len;
        const char *name;
    } known[] = {
        {"GIF87a", 6, "a GIF image"},
        {"GIF89a", 6, "a GIF image"},
        {"8BPS", 4, "a Photoshop (PSD) image"},
        {"#?RADIANCE", 10, "a Radiance HDR image"},
        {"#?RGBE", 6, "a Radiance HDR image"},
        {"\x53\x80\xF6\x34", 4, "a Softimage PIC image"},
        {"II*\0", 4, "a TIFF image"},
        {"MM\0*", 4, "a TIFF image"},
        {"qoif", 4, "a QOI image"},
        {"P1", 2, "an ASCII PBM image"},
        {"P2", 2, "an ASCII PGM image"},
        {"P3", 2, "an ASCII PPM image"},
        {"P4", 2, "a PBM (1-bit) image"},
        {"P7", 2, "a PAM image"},
        {"PF", 2, "a PFM image"},
        {"Pf", 2, "a PFM image"},
        {"\0\0\0\x0CjP  ", 8, "a JPEG 2000 image"},
        {"\xFF\x4F\xFF\x51", 4, "a JPEG 2000 image"},
    };
    for (size_t k = 0; k < sizeof known / sizeof known[0]; ++k)
        if (starts(d, n, known[k].magic, known[k].len)) return known[k].name;
    if (n >= 12 && memcmp(d, "RIFF", 4) == 0 && memcmp(d + 8, "WEBP", 4) == 0)
        return "a WebP image";
    if (n >= 26 && memcmp(d + n - 18, "TRUEVISION-XFILE.", 18) == 0) return "a TGA image";
    if (starts(d, n, "P5", 2) || starts(d, n, "P6", 2))
        return "a PGM/PPM without whitespace after its magic number";
    return "";
}

image_verdict image_check(const uint8_t *data, size_t size, const image_limits *limits,
                          image_facts *facts, char *why, size_t why_size) {
    memset(facts, 0, sizeof *facts);
    const report r = {why, why_size};
    if (why_size > 0) why[0] = '\0';
    if (starts(data, size, "\x89PNG\r\n\x1A\n", 8)) {
        facts->format = IMAGE_PNG;
        return png_check(data, size, limits, facts, &r);
    }
    if (starts(data, size, "\xFF\xD8\xFF", 3)) {
        facts->format = IMAGE_JPEG;
        return jpeg_check(data, size, limits, facts, &r);
    }
    if (starts(data, size, "BM", 2)) {
        facts->format = IMAGE_BMP;
        return bmp_check(data, size, limits, facts, &r);
    }
    if (size >= 3 && data[0] == 'P' && (data[1] == '5' || data[1] == '6') && pnm_space(data[2])) {
        facts->format = IMAGE_PNM;
        return pnm_check(data, size, limits, facts, &r);
    }
    return say(&r, IMAGE_FOREIGN, "%s", foreign_name(data, size));
}
