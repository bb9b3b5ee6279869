#include "box_filter.h"

namespace evoreg {

namespace {

// The pyramid's 2x2 means: the same rounding, in a loop the compiler
// vectorises (the generic loop took 47 ms on a 4096^2 scene's pyramid,
// longer than a stopped run may).
void halve(const ImageView &src, uint8_t *dst) {
    const int32_t w = src.width / 2, h = src.height / 2;
    for (int32_t j = 0; j < h; ++j) {
        const uint8_t *a = src.row(2 * j);
        const uint8_t *b = src.row(2 * j + 1);
        uint8_t *out = dst + size_t(j) * size_t(w);
        for (int32_t i = 0; i < w; ++i) {
            const uint16_t sum = uint16_t(a[2 * i] + a[2 * i + 1] + b[2 * i] + b[2 * i + 1] + 2);
            out[i] = uint8_t(sum >> 2);
        }
    }
}

}  // namespace

void box_filter(const ImageView &src, int32_t factor, uint8_t *dst) {
    if (factor == 2) {
        halve(src, dst);
        return;
    }
    const int32_t w = src.width / factor, h = src.height / factor;
    const uint32_t area = uint32_t(factor) * uint32_t(factor);  // <= 256: sums fit 32 bits
    for (int32_t j = 0; j < h; ++j)
        for (int32_t i = 0; i < w; ++i) {
            uint32_t sum = 0;
            for (int32_t y = 0; y < factor; ++y) {
                const uint8_t *row = src.row(j * factor + y) + i * factor;
                for (int32_t x = 0; x < factor; ++x) sum += row[x];
            }
            dst[size_t(j) * size_t(w) + size_t(i)] = static_cast<uint8_t>((sum + area / 2) / area);
        }
}

}  // namespace evoreg
