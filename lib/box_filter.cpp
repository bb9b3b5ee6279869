#include "box_filter.h"

namespace evoreg {

namespace {

// The means for a factor known at compile time: the same rounding, in
// loops the compiler unrolls and vectorises (the generic loop took 47 ms on
// a 4096^2 scene's pyramid, longer than a stopped run may): 3 and 4, the
// simplex grid's usual factors.
template <int32_t F>
void box_fixed(const ImageView &src, uint8_t *dst) {
    constexpr uint32_t kArea = uint32_t(F) * uint32_t(F);
    const int32_t w = src.width / F, h = src.height / F;
    for (int32_t j = 0; j < h; ++j) {
        uint8_t *out = dst + size_t(j) * size_t(w);
        for (int32_t i = 0; i < w; ++i) {
            uint32_t sum = kArea / 2;
            for (int32_t y = 0; y < F; ++y) {
                const uint8_t *row = src.row(j * F + y) + i * F;
                for (int32_t x = 0; x < F; ++x) sum += row[x];
            }
            out[i] = uint8_t(sum / kArea);
        }
    }
}

// The pyramid's 2x2 means, the hot case: the two rows summed into a
// 16-bit chunk, then its pairs, each loop contiguous, so the compiler
// vectorises both (5 instructions a source pixel as box_fixed<2>, 1 here).
void halve(const ImageView &src, uint8_t *dst) {
    constexpr int32_t kChunk = 64;  // output pixels per chunk (256 bytes of stack)
    const int32_t w = src.width / 2, h = src.height / 2;
    uint16_t sums[2 * kChunk];
    for (int32_t j = 0; j < h; ++j) {
        const uint8_t *a = src.row(2 * j);
        const uint8_t *b = src.row(2 * j + 1);
        uint8_t *out = dst + size_t(j) * size_t(w);
        for (int32_t i0 = 0; i0 < w; i0 += kChunk) {
            const int32_t n = w - i0 < kChunk ? w - i0 : kChunk;
            for (int32_t k = 0; k < 2 * n; ++k) sums[k] = uint16_t(a[2 * i0 + k] + b[2 * i0 + k]);
            for (int32_t i = 0; i < n; ++i)
                out[i0 + i] = uint8_t((sums[2 * i] + sums[2 * i + 1] + 2) >> 2);
        }
    }
}

}  // namespace

void box_halve(const ImageView &src, uint8_t *dst) { halve(src, dst); }

void box_filter(const ImageView &src, int32_t factor, uint8_t *dst) {
    switch (factor) {
    case 2: return box_halve(src, dst);
    case 3: return box_fixed<3>(src, dst);
    case 4: return box_fixed<4>(src, dst);
    default: break;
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
