#include "image_check.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "image_formats.h"

/* stb_image's fixed-size state (its JPEG decoder's tables, PNG and zlib
 * contexts) and the allocator's headers, on top of the counted buffers:
 * valgrind's heap peaks stay 62-64 KiB under the estimates with it. */
#define DECODE_OVERHEAD ((uint64_t)64 << 10)

image_verdict say(const report *r, image_verdict v, const char *format, ...) {
    va_list ap;
    va_start(ap, format);
    vsnprintf(r->why, r->size, format, ap);
    va_end(ap);
    return v;
}

/* The pixel limits, from the header alone. */
image_verdict gate_size(const image_facts *f, const image_limits *lim) {
    if (f->width > lim->max_side || f->height > lim->max_side ||
        f->width * f->height > lim->max_pixels)
        return IMAGE_TOO_LARGE;
    return IMAGE_OK;
}

/* The memory limit: the file's bytes are held during the whole decode. */
image_verdict gate_memory(image_facts *f, size_t size, const image_limits *lim,
                                 uint64_t decode_bytes) {
    f->decode_bytes = decode_bytes + DECODE_OVERHEAD;
    return (uint64_t)size + f->decode_bytes > lim->max_bytes ? IMAGE_TOO_MUCH_MEMORY : IMAGE_OK;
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
