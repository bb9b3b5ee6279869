#include "image_io.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <stb_image.h>
#include <stb_image_write.h>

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

/* stb_image reads a binary PNM (P5, P6) that ends early without an error,
 * filling the rest with zeros: compare the file's size with its header's.
 * 1 if f is such a file and too short; the header is parsed as stb does
 * (whitespace and # comments between the fields). */
static int pnm_truncated(FILE *f, long file_size) {
    char magic[2];
    rewind(f);
    int truncated = 0;
    if (fread(magic, 1, 2, f) == 2 && magic[0] == 'P' && (magic[1] == '5' || magic[1] == '6')) {
        long field[3] = {0, 0, 0};
        int c = fgetc(f);
        for (int i = 0; i < 3; ++i) {
            while (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v' || c == '#') {
                if (c == '#')
                    while (c != EOF && c != '\n' && c != '\r') c = fgetc(f);
                c = fgetc(f);
            }
            while (c >= '0' && c <= '9' && field[i] < 100000000L) {
                field[i] = field[i] * 10 + (c - '0');
                c = fgetc(f);
            }
        }
        /* One whitespace character, then the samples. */
        const long data = ftell(f);
        const long samples = field[0] * field[1] * (magic[1] == '6' ? 3 : 1);
        truncated = data > 0 && file_size - data < samples * (field[2] > 255 ? 2 : 1);
    }
    rewind(f);
    return truncated;
}

int gray_image_load(const char *path, gray_image *image, char *err, size_t err_size) {
    struct stat st;
    if (stat(path, &st) != 0) {
        snprintf(err, err_size, "%s: cannot read image: %s", path, strerror(errno));
        return -1;
    }
    if (S_ISDIR(st.st_mode)) {
        snprintf(err, err_size, "%s: cannot read image: is a directory", path);
        return -1;
    }
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        snprintf(err, err_size, "%s: cannot read image: %s", path, strerror(errno));
        return -1;
    }
    int w = 0, h = 0, channels = 0;
    /* The header first: refuse a huge image before decoding a pixel of it. */
    if (!stbi_info_from_file(f, &w, &h, &channels)) {
        snprintf(err, err_size, "%s: not an image stb_image can read: %s", path,
                 stbi_failure_reason());
        fclose(f);
        return -1;
    }
    if (w > EVOREG_MAX_DIMENSION || h > EVOREG_MAX_DIMENSION ||
        (long)w * (long)h > TOOL_MAX_PIXELS) {
        snprintf(err, err_size,
                 "%s: image %dx%d is too large (at most %d pixels a side, %ld in all)", path, w,
                 h, EVOREG_MAX_DIMENSION, TOOL_MAX_PIXELS);
        fclose(f);
        return -1;
    }
    if (pnm_truncated(f, (long)st.st_size)) {
        snprintf(err, err_size, "%s: corrupt or truncated image: the file ends before its pixels do",
                 path);
        fclose(f);
        return -1;
    }
    unsigned char *px = stbi_load_from_file(f, &w, &h, &channels, 1);
    fclose(f);
    if (px == NULL) {
        snprintf(err, err_size, "%s: corrupt or truncated image: %s", path, stbi_failure_reason());
        return -1;
    }
    image->pixels = px;
    image->width = w;
    image->height = h;
    return 0;
}

static void write_to_stream(void *context, void *data, int size) {
    fwrite(data, 1, (size_t)size, (FILE *)context);
}

static int encode_png(FILE *stream, int32_t w, int32_t h, int channels, const uint8_t *pixels) {
    return stbi_write_png_to_func(write_to_stream, stream, w, h, channels, pixels, w * channels) ? 0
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
