/* Image files in and out: the tool's only user of stb_image and
 * stb_image_write. */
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

/* Load any format stb_image reads (PNG, JPEG, BMP, PGM/PPM, TGA, GIF's first
 * frame, PSD, HDR, PIC), converted to 8-bit gray by stb_image:
 * (77 R + 150 G + 29 B) >> 8, alpha dropped. On failure returns -1 and
 * writes a one-line reason, naming the file, to err. */
int gray_image_load(const char *path, gray_image *image, char *err, size_t err_size);

/* Write a PNG through a temporary file renamed into place (out_file.h):
 * either the whole file appears or nothing does. 0, or -1 with a reason. */
int gray_image_write_png(const char *path, const gray_image *image, char *err, size_t err_size);
int rgb_image_write_png(const char *path, const rgb_image *image, char *err, size_t err_size);

/* Encode a PNG into an open stream (an out_file's, say); 0 or -1. */
int rgb_image_write_png_stream(FILE *stream, const rgb_image *image);

void gray_image_free(gray_image *image);
void rgb_image_free(rgb_image *image);

#endif
