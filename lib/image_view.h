// The library's internal view of a caller's 8-bit image.
#ifndef EVOREG_IMAGE_VIEW_H
#define EVOREG_IMAGE_VIEW_H

#include <stddef.h>
#include <stdint.h>

namespace evoreg {

struct ImageView {
    const uint8_t *pixels;
    int32_t width;
    int32_t height;
    size_t stride;

    const uint8_t *row(int32_t y) const { return pixels + static_cast<size_t>(y) * stride; }
};

}  // namespace evoreg

#endif
