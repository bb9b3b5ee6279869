/* Image files in and out: the tool's only user of stb_image and
 * stb_image_write. Every file is checked (image_check.h) before stb_image
 * decodes it. */
#ifndef EVOREG_TOOL_IMAGE_IO_H
#define EVOREG_TOOL_IMAGE_IO_H

#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

#include "../include/evoreg.h"

/* The largest image the tool reads: at most EVOREG_MAX_DIMENSION (32767)
 * pixels on a side and at most this many pixels in all (8192 x 8192), so
 * that a scene, its template and the tool's copies fit in memory. The limit
 * is checked from the file's header, before any pixel is decoded. */
#define TOOL_MAX_PIXELS (1L << 26)

/* The most memory one image may take to read: the file's bytes plus every
 * buffer the checks and stb_image hold at once, estimated from the header
 * and structure before anything is inflated or decoded (image_check.h; the
 * estimate matches valgrind's heap peak to within its 64 KiB allowance).
 * At 8192 x 8192 an 8-bit gray PNG takes 129 MiB, RGB 386 MiB, RGBA 512 MiB
 * (plus the file), a baseline JPEG 179 MiB, a progressive 4:4:4 one 662 MiB,
 * a 32-bit BMP 576 MiB: all within 768 MiB. Refused at that size: 16-bit RGB
 * (772 MiB) and RGBA (1029 MiB) PNGs, an 8-bit RGBA PNG that does not
 * compress (1024 MiB) and progressive CMYK JPEGs. The limit bounds the
 * file's size too. */
#define TOOL_MAX_DECODE_BYTES ((uint64_t)768 << 20)

/* An image the tool owns: free with gray_image_free(). */
typedef struct gray_image {
    uint8_t *pixels;
    int32_t width, height;
} gray_image;

/* An 8-bit RGB image (3 bytes per pixel, rows packed), for plots and overlays. */
typedef struct rgb_image {
    uint8_t *pixels;
    int32_t width, height;
} rgb_image;

/* The view the library takes (stride = width). */
evoreg_image gray_image_view(const gray_image *image);

/* Allocate width x height pixels; 0 on success, -1 without memory. */
int gray_image_alloc(gray_image *image, int32_t width, int32_t height);
int rgb_image_alloc(rgb_image *image, int32_t width, int32_t height);

/* Load an image as 8-bit gray, converted by stb_image: (77 R + 150 G +
 * 29 B) >> 8, alpha dropped (gray_image_load_alpha() keeps it). Accepted:
 * PNG (any bit depth, colour type and interlacing), JPEG (baseline and
 * progressive Huffman-coded, 8-bit, 1, 3 or 4 components), BMP
 * (uncompressed or bit fields, 1 to 32 bits per pixel) and binary PGM/PPM
 * (P5, P6) of maximum value 255. Anything else is refused by its first
 * bytes, before stb_image sees it; so is a file whose header is unsound,
 * whose data is cut short or malformed (PNG chunk lengths and CRCs,
 * inflated size and Adler-32; every JPEG segment, table and scan's
 * entropy-coded data; BMP and PNM sizes), that has no pixels, that is too
 * large (TOOL_MAX_PIXELS) or whose decode would need more than
 * TOOL_MAX_DECODE_BYTES. On failure returns -1, leaves image empty and
 * writes a one-line reason, naming the file, to err. */
int gray_image_load(const char *path, gray_image *image, char *err, size_t err_size);

/* The same from size bytes in memory (the file loader reads the file and
 * calls this); name stands for the file in messages. */
int gray_image_load_memory(const uint8_t *data, size_t size, const char *name, gray_image *image,
                           char *err, size_t err_size);

/* gray_image_load() and gray_image_load_memory() that also keep the
 * image's alpha, when it has one (a PNG with an alpha channel, colour type
 * 4 or 6, or with transparency, tRNS), in *alpha, an image of its size
 * (free it too); alpha->pixels NULL when it has none. The gray pixels are
 * the same bytes as without alpha (stb_image's conversion to gray and alpha
 * computes the gray alike), and the decode limit counts the alpha. */
int gray_image_load_alpha(const char *path, gray_image *image, gray_image *alpha, char *err,
                          size_t err_size);
int gray_image_load_memory_alpha(const uint8_t *data, size_t size, const char *name,
                                 gray_image *image, gray_image *alpha, char *err, size_t err_size);

/* Write a PNG through a temporary file renamed into place (out_file.h):
 * either the whole file appears or nothing does. 0, or -1 with a reason. */
int gray_image_write_png(const char *path, const gray_image *image, char *err, size_t err_size);
int rgb_image_write_png(const char *path, const rgb_image *image, char *err, size_t err_size);

/* Encode a PNG into an open stream (an out_file's, say); 0 or -1. */
int rgb_image_write_png_stream(FILE *stream, const rgb_image *image);

void gray_image_free(gray_image *image);
void rgb_image_free(rgb_image *image);

#endif
