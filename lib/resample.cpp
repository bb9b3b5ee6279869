#include "resample.h"

namespace evoreg {

namespace {

// One row of a tile (n >= 1 columns): source rows r0, r1 weighted wy0,
// wy1, the columns' taps in `taps`. Not inlined, so that its loop has the
// registers to itself (at -Os the compiler otherwise spills the tile's
// pointers on every pixel: 36 instructions a pixel on Cortex-M4, now 21).
__attribute__((noinline)) void resample_row(const uint8_t *r0, const uint8_t *r1, uint32_t wy0,
                                            uint32_t wy1, const Tap *taps, uint8_t *out,
                                            int32_t n) {
    constexpr uint32_t kOne = 1u << kFracBits;
    const Tap *const end = taps + n;
    do {
        const uint32_t a = taps->i0, b = a + taps->step, wb = taps->frac, wa = kOne - wb;
        const uint32_t top = r0[a] * wa + r0[b] * wb;
        const uint32_t bottom = r1[a] * wa + r1[b] * wb;
        *out++ = static_cast<uint8_t>((top * wy0 + bottom * wy1 + (1u << 15)) >> 16);
    } while (++taps != end);
}

}  // namespace

void resample_taps(const uint8_t *r0, const uint8_t *r1, Tap ty, const Tap *taps, int32_t n,
                   uint8_t *out) {
    constexpr uint32_t kOne = 1u << kFracBits;
    if (n > 0) resample_row(r0, ty.step ? r1 : r0, kOne - ty.frac, ty.frac, taps, out, n);
}

// Columns are processed in tiles whose taps live on the stack: the taps are
// computed once per tile instead of once per pixel, and no scratch memory is
// needed, so the same code serves the footprint cache and evoreg_resample().
void resample(const ImageView &src, uint8_t *dst, int32_t dst_w, int32_t dst_h,
              size_t dst_stride) {
    constexpr int32_t kTile = 64;
    constexpr uint32_t kOne = 1u << kFracBits;
    Tap cols[kTile];
    AxisTaps col_taps(src.width, dst_w);
    for (int32_t x0 = 0; x0 < dst_w; x0 += kTile) {
        const int32_t n = dst_w - x0 < kTile ? dst_w - x0 : kTile;
        for (int32_t k = 0; k < n; ++k) cols[k] = col_taps.next();
        AxisTaps row_taps(src.height, dst_h);
        for (int32_t j = 0; j < dst_h; ++j) {
            const Tap ty = row_taps.next();
            const uint8_t *r0 = src.row(ty.i0);
            resample_row(r0, r0 + (ty.step ? src.stride : 0), kOne - ty.frac, ty.frac, cols,
                         dst + static_cast<size_t>(j) * dst_stride + x0, n);
        }
    }
}

}  // namespace evoreg
