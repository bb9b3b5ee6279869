#include "image_io.h"

#include <stdio.h>
#include <stdlib.h>

#include <stb_image.h>

evoreg_image gray_image_view(const gray_image *image) {
    evoreg_image v = {image->pixels, image->width, image->height, (size_t)image->width};
    return v;
}

int gray_image_alloc(gray_image *image, int32_t width, int32_t height) {
    image->pixels = malloc((size_t)width * (size_t)height);
    image->width = width;
    image->height = height;
    return image->pixels != NULL ? 0 : -1;
}

int gray_image_load(const char *path, gray_image *image, char *err, size_t err_size) {
    int w = 0, h = 0, channels = 0;
    unsigned char *px = stbi_load(path, &w, &h, &channels, 1);
    if (px == NULL) {
        snprintf(err, err_size, "%s: cannot read image: %s", path, stbi_failure_reason());
        return -1;
    }
    if (w > EVOREG_MAX_DIMENSION || h > EVOREG_MAX_DIMENSION) {
        snprintf(err, err_size, "%s: image %dx%d is larger than %d pixels on a side", path, w, h,
                 EVOREG_MAX_DIMENSION);
        stbi_image_free(px);
        return -1;
    }
    image->pixels = px;
    image->width = w;
    image->height = h;
    return 0;
}

void gray_image_free(gray_image *image) {
    free(image->pixels);
    image->pixels = NULL;
}
