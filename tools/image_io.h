/* Image files in and out: the tool's only user of stb_image. */
#ifndef EVOREG_TOOL_IMAGE_IO_H
#define EVOREG_TOOL_IMAGE_IO_H

#include <stddef.h>
#include <stdint.h>

#include "../include/evoreg.h"

/* An image the tool owns: free with gray_image_free(). */
typedef struct gray_image {
    uint8_t *pixels;
    int32_t width, height;
} gray_image;

/* The view the library takes (stride = width). */
evoreg_image gray_image_view(const gray_image *image);

/* Allocate width x height pixels; 0 on success, -1 without memory. */
int gray_image_alloc(gray_image *image, int32_t width, int32_t height);

/* Load any format stb_image reads, converted to 8-bit gray by stb_image
 * (Rec. 601 luma: (77 R + 150 G + 29 B) >> 8). On failure returns -1 and
 * writes a one-line reason, naming the file, to err. */
int gray_image_load(const char *path, gray_image *image, char *err, size_t err_size);

void gray_image_free(gray_image *image);

#endif
