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
    // The bytes its pixels span, stride * (height - 1) + width (an image
    // that passed check_image(), so this fits).
    size_t span() const { return stride * static_cast<size_t>(height - 1) + static_cast<size_t>(width); }
};

// Whether [a, a + a_size) and [b, b + b_size) share a byte: a workspace or
// an output written over an input the call reads is refused.
inline bool bytes_overlap(const void *a, size_t a_size, const void *b, size_t b_size) {
    const uintptr_t p = reinterpret_cast<uintptr_t>(a), q = reinterpret_cast<uintptr_t>(b);
    return p < q + b_size && q < p + a_size;
}

}  // namespace evoreg

#endif
