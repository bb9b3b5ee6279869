#include "resample.h"

namespace evoreg {

Tap axis_tap(int32_t i, int32_t src_len, int32_t dst_len) {
    const int64_t one = int64_t(1) << kFracBits;
    const int64_t num = (2 * int64_t(i) + 1) * src_len * one;
    const int64_t den = 2 * int64_t(dst_len);
    int64_t uq = (num + den / 2) / den - one / 2;
    const int64_t last = int64_t(src_len - 1) * one;
    if (uq < 0) uq = 0;
    if (uq > last) uq = last;
    Tap t;
    t.i0 = static_cast<uint16_t>(uq >> kFracBits);
    t.step = static_cast<uint8_t>(t.i0 + 1 < src_len ? 1 : 0);
    t.frac = static_cast<uint8_t>(uq & (one - 1));
    return t;
}

// Columns are processed in tiles whose taps live on the stack: the taps are
// computed once per tile instead of once per pixel, and no scratch memory is
// needed, so the same code serves the footprint cache and evoreg_resample().
void resample(const ImageView &src, uint8_t *dst, int32_t dst_w, int32_t dst_h,
              size_t dst_stride) {
    constexpr int32_t kTile = 64;
    constexpr uint32_t kOne = 1u << kFracBits;
    Tap cols[kTile];
    for (int32_t x0 = 0; x0 < dst_w; x0 += kTile) {
        const int32_t n = dst_w - x0 < kTile ? dst_w - x0 : kTile;
        for (int32_t k = 0; k < n; ++k) cols[k] = axis_tap(x0 + k, src.width, dst_w);
        for (int32_t j = 0; j < dst_h; ++j) {
            const Tap ty = axis_tap(j, src.height, dst_h);
            const uint8_t *r0 = src.row(ty.i0);
            const uint8_t *r1 = r0 + (ty.step ? src.stride : 0);
            const uint32_t wy1 = ty.frac, wy0 = kOne - wy1;
            uint8_t *out = dst + static_cast<size_t>(j) * dst_stride + x0;
            for (int32_t k = 0; k < n; ++k) {
                const Tap tx = cols[k];
                const uint32_t wx1 = tx.frac, wx0 = kOne - wx1;
                const uint32_t top = r0[tx.i0] * wx0 + r0[tx.i0 + tx.step] * wx1;
                const uint32_t bottom = r1[tx.i0] * wx0 + r1[tx.i0 + tx.step] * wx1;
                out[k] = static_cast<uint8_t>((top * wy0 + bottom * wy1 + (1u << 15)) >> 16);
            }
        }
    }
}

}  // namespace evoreg
