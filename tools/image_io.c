#include "image_io.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <stb_image.h>
#include <stb_image_write.h>

#include "image_check.h"
#include "out_file.h"

evoreg_image gray_image_view(const gray_image *image) {
    evoreg_image v = {image->pixels, image->width, image->height, (size_t)image->width};
    return v;
}

static uint8_t *alloc_pixels(int32_t width, int32_t height, size_t bytes_per_pixel) {
    if (width < 1 || height < 1) return NULL;
    return malloc((size_t)width * (size_t)height * bytes_per_pixel);
}

int gray_image_alloc(gray_image *image, int32_t width, int32_t height) {
    image->pixels = alloc_pixels(width, height, 1);
    image->width = width;
    image->height = height;
    return image->pixels != NULL ? 0 : -1;
}

int rgb_image_alloc(rgb_image *image, int32_t width, int32_t height) {
    image->pixels = alloc_pixels(width, height, 3);
    image->width = width;
    image->height = height;
    return image->pixels != NULL ? 0 : -1;
}

static const char accepted[] = "the tool accepts PNG, JPEG, BMP and binary PGM/PPM (P5, P6)";

/* The one-line reason for a refused file. */
static void refusal(image_verdict v, const image_facts *f, size_t size, const char *why,
                    const char *name, char *err, size_t err_size) {
    switch (v) {
        case IMAGE_FOREIGN:
            if (why[0] != '\0')
                snprintf(err, err_size, "%s: %s; %s", name, why, accepted);
            else
                snprintf(err, err_size,
                         "%s: not an image stb_image can read (unknown signature); %s", name,
                         accepted);
            break;
        case IMAGE_UNSUPPORTED:
            snprintf(err, err_size, "%s: unsupported image: %s", name, why);
            break;
        case IMAGE_EMPTY:
            snprintf(err, err_size, "%s: image %lldx%lld has no pixels", name, (long long)f->width,
                     (long long)f->height);
            break;
        case IMAGE_TOO_LARGE:
            snprintf(err, err_size,
                     "%s: image %lldx%lld is too large (at most %d pixels a side, %ld in all)",
                     name, (long long)f->width, (long long)f->height, EVOREG_MAX_DIMENSION,
                     TOOL_MAX_PIXELS);
            break;
        case IMAGE_TOO_MUCH_MEMORY:
            if (why[0] != '\0')
                snprintf(err, err_size, "%s: %s while checking the image", name, why);
            else
                snprintf(
                    err, err_size,
                    "%s: this %lldx%lld %s needs about %llu MiB to decode, more than the "
                    "tool's limit of %llu MiB",
                    name, (long long)f->width, (long long)f->height, f->kind,
                    (unsigned long long)(((uint64_t)size + f->decode_bytes + (1u << 20) - 1) >> 20),
                    (unsigned long long)(TOOL_MAX_DECODE_BYTES >> 20));
            break;
        case IMAGE_CORRUPT:
        default: snprintf(err, err_size, "%s: corrupt or truncated image: %s", name, why); break;
    }
}

/* Gray and alpha interleaved (stb_image's two channels) into the gray
 * plane, in place (each pixel moves down; the buffer is not shrunk, so the
 * peak stays the decode's), and an alpha plane; 0, or -1 without memory. */
static int split_alpha(uint8_t *px, int32_t w, int32_t h, gray_image *alpha) {
    const size_t n = (size_t)w * (size_t)h;
    if (gray_image_alloc(alpha, w, h) != 0) return -1;
    for (size_t k = 0; k < n; ++k) alpha->pixels[k] = px[2 * k + 1];
    for (size_t k = 0; k < n; ++k) px[k] = px[2 * k];
    return 0;
}

/* gray_image_load_memory(), with the image's alpha into *alpha if alpha is
 * not NULL (pixels NULL if it has none). */
static int load_memory(const uint8_t *data, size_t size, const char *name, gray_image *image,
                       gray_image *alpha, char *err, size_t err_size) {
    image->pixels = NULL;
    image->width = image->height = 0;
    if (alpha != NULL) *alpha = *image;
    const image_limits limits = {EVOREG_MAX_DIMENSION, TOOL_MAX_PIXELS,
                                 TOOL_MAX_DECODE_BYTES < INT_MAX ? TOOL_MAX_DECODE_BYTES : INT_MAX,
                                 alpha != NULL};
    image_facts facts;
    char why[256];
    const image_verdict v = image_check(data, size, &limits, &facts, why, sizeof why);
    if (v != IMAGE_OK) {
        refusal(v, &facts, size, why, name, err, err_size);
        return -1;
    }
    /* Gray, or gray and alpha: stb_image converts the gray alike either way. */
    const int with_alpha = alpha != NULL && facts.alpha;
    int w = 0, h = 0, channels = 0;
    unsigned char *px =
        stbi_load_from_memory(data, (int)size, &w, &h, &channels, with_alpha ? 2 : 1);
    if (px == NULL) {
        snprintf(err, err_size, "%s: corrupt or truncated image: %s", name, stbi_failure_reason());
        return -1;
    }
    if (w != facts.width || h != facts.height) {
        snprintf(err, err_size, "%s: stb_image decoded %dx%d pixels, the header declares %lldx%lld",
                 name, w, h, (long long)facts.width, (long long)facts.height);
        stbi_image_free(px);
        return -1;
    }
    if (with_alpha && split_alpha(px, w, h, alpha) != 0) {
        snprintf(err, err_size, "%s: out of memory for the image's alpha", name);
        stbi_image_free(px);
        return -1;
    }
    image->pixels = px;
    image->width = w;
    image->height = h;
    return 0;
}

int gray_image_load_memory(const uint8_t *data, size_t size, const char *name, gray_image *image,
                           char *err, size_t err_size) {
    return load_memory(data, size, name, image, NULL, err, err_size);
}

int gray_image_load_memory_alpha(const uint8_t *data, size_t size, const char *name,
                                 gray_image *image, gray_image *alpha, char *err, size_t err_size) {
    return load_memory(data, size, name, image, alpha, err, err_size);
}

/* The whole file, up to the decode limit (which bounds the file too: the
 * decode holds it); first is the expected size, st_size for a regular file. */
static uint8_t *read_file(FILE *f, const char *path, size_t first, size_t *size, char *err,
                          size_t err_size) {
    const size_t most = (size_t)TOOL_MAX_DECODE_BYTES + 1;
    size_t cap = first + 1 < most ? first + 1 : most, n = 0;
    uint8_t *buf = malloc(cap);
    for (;;) {
        if (buf == NULL) {
            snprintf(err, err_size, "%s: out of memory reading the file", path);
            return NULL;
        }
        n += fread(buf + n, 1, cap - n, f);
        if (n < cap) break;
        if (cap == most) {
            snprintf(err, err_size, "%s: the file is larger than the tool's limit of %llu MiB",
                     path, (unsigned long long)(TOOL_MAX_DECODE_BYTES >> 20));
            free(buf);
            return NULL;
        }
        cap = cap < most / 2 ? 2 * cap : most;
        uint8_t *grown = realloc(buf, cap);
        if (grown == NULL) free(buf);
        buf = grown;
    }
    if (ferror(f)) {
        snprintf(err, err_size, "%s: cannot read image: %s", path, strerror(errno));
        free(buf);
        return NULL;
    }
    *size = n;
    return buf;
}

static int load_file(const char *path, gray_image *image, gray_image *alpha, char *err,
                     size_t err_size) {
    image->pixels = NULL;
    image->width = image->height = 0;
    if (alpha != NULL) *alpha = *image;
    struct stat st;
    if (stat(path, &st) != 0) {
        snprintf(err, err_size, "%s: cannot read image: %s", path, strerror(errno));
        return -1;
    }
    if (S_ISDIR(st.st_mode)) {
        snprintf(err, err_size, "%s: cannot read image: is a directory", path);
        return -1;
    }
    if (S_ISREG(st.st_mode) && (uint64_t)st.st_size > TOOL_MAX_DECODE_BYTES) {
        snprintf(err, err_size, "%s: the file is %llu MiB, more than the tool's limit of %llu MiB",
                 path, (unsigned long long)(((uint64_t)st.st_size + (1u << 20) - 1) >> 20),
                 (unsigned long long)(TOOL_MAX_DECODE_BYTES >> 20));
        return -1;
    }
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        snprintf(err, err_size, "%s: cannot read image: %s", path, strerror(errno));
        return -1;
    }
    size_t size = 0;
    uint8_t *data = read_file(f, path, S_ISREG(st.st_mode) ? (size_t)st.st_size : 1 << 16, &size,
                              err, err_size);
    fclose(f);
    if (data == NULL) return -1;
    const int status = load_memory(data, size, path, image, alpha, err, err_size);
    free(data);
    return status;
}

int gray_image_load(const char *path, gray_image *image, char *err, size_t err_size) {
    return load_file(path, image, NULL, err, err_size);
}

int gray_image_load_alpha(const char *path, gray_image *image, gray_image *alpha, char *err,
                          size_t err_size) {
    return load_file(path, image, alpha, err, err_size);
}

static void write_to_stream(void *context, void *data, int size) {
    fwrite(data, 1, (size_t)size, (FILE *)context);
}

static int encode_png(FILE *stream, int32_t w, int32_t h, int channels, const uint8_t *pixels) {
    return stbi_write_png_to_func(write_to_stream, stream, w, h, channels, pixels, w * channels)
               ? 0
               : -1;
}

int rgb_image_write_png_stream(FILE *stream, const rgb_image *image) {
    return encode_png(stream, image->width, image->height, 3, image->pixels);
}

static int write_png(const char *path, int32_t w, int32_t h, int channels, const uint8_t *pixels,
                     char *err, size_t err_size) {
    out_file f;
    if (out_open(&f, path, err, err_size) != 0) return -1;
    if (encode_png(f.stream, w, h, channels, pixels) != 0) {
        snprintf(err, err_size, "%s: PNG encoding failed", path);
        out_abort(&f);
        return -1;
    }
    return out_commit(&f, err, err_size);
}

int gray_image_write_png(const char *path, const gray_image *image, char *err, size_t err_size) {
    return write_png(path, image->width, image->height, 1, image->pixels, err, err_size);
}

int rgb_image_write_png(const char *path, const rgb_image *image, char *err, size_t err_size) {
    return write_png(path, image->width, image->height, 3, image->pixels, err, err_size);
}

void gray_image_free(gray_image *image) {
    free(image->pixels);
    image->pixels = NULL;
}

void rgb_image_free(rgb_image *image) {
    free(image->pixels);
    image->pixels = NULL;
}
