#include "ssd.h"

namespace evoreg {

uint64_t ssd(const uint8_t *a, size_t a_stride, const uint8_t *b, size_t b_stride,
             int32_t w, int32_t h) {
    uint64_t total = 0;
    for (int32_t j = 0; j < h; ++j) {
        // A 32-bit row sum keeps the loop narrow enough to vectorise.
        uint32_t row = 0;
        for (int32_t i = 0; i < w; ++i) {
            const int32_t d = int32_t(a[i]) - int32_t(b[i]);
            row += static_cast<uint32_t>(d * d);
        }
        total += row;
        a += a_stride;
        b += b_stride;
    }
    return total;
}

}  // namespace evoreg
