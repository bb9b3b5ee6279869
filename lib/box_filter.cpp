#include "box_filter.h"

namespace evoreg {

void box_filter(const ImageView &src, int32_t factor, uint8_t *dst) {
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
