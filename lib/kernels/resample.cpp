#include "resample.h"

// Two versions of the row kernels, one integer result (resample.h's rule):
//   Cortex-M4/M7/M33 (the DSP extension): assembly, a destination pixel's
//     four source bytes as two halfword pairs, the two rows blended by
//     SMLAD/SMUAD a column each, then the two columns by one multiply
//     (arm/resample_dsp.inc); four pixels a pass, stored as one word;
//   other Cortex-M cores (M0/M0+/M3, no DSP): a Thumb-1 assembly loop of
//     the direct sum, three MULS a pixel (arm/resample_thumb.inc; the
//     compiler's loop spills on M0);
//   everything else (the host): the direct loop.
// Either way a pixel is the header's sum: with wy0 + wy1 = 256,
//   top*wy0 + bottom*wy1 = (r0[a]*wy0 + r1[a]*wy1)*wa + (r0[b]*wy0 + r1[b]*wy1)*wb
// exactly (the same four products, no rounding in between).
#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M' && defined(__ARM_FEATURE_SIMD32) && \
    defined(__ARM_FEATURE_DSP)
#define EVOREG_RESAMPLE_DSP_ 1
#elif defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'
#define EVOREG_RESAMPLE_THUMB_ 1
#endif

namespace evoreg {

namespace {

constexpr uint32_t kOne = 1u << kFracBits;

#if defined(EVOREG_RESAMPLE_DSP_) || defined(EVOREG_RESAMPLE_THUMB_)

// The assembly kernels take taps of step 1 only, whose columns a, a + 1
// both lie in the row. The last source column's taps (step 0, and f = 0:
// AxisTaps clamps them to (m - 1) * 256) come last in a row and all make
// one value:
uint8_t edge_pixel(const uint8_t *r0, const uint8_t *r1, uint32_t wy1, uint32_t a) {
    // f = 0: (256 * (r0[a] * wy0 + r1[a] * wy1) + 2^15) >> 16.
    return static_cast<uint8_t>((r0[a] * (kOne - wy1) + r1[a] * wy1 + 128u) >> 8);
}

// The taps of n before the last source column's.
int32_t inner_taps(const Tap *taps, int32_t n) {
    while (n > 0 && taps[n - 1].step == 0) --n;
    return n;
}

#endif

#if defined(EVOREG_RESAMPLE_DSP_)
#include "arm/resample_dsp.inc"
#elif defined(EVOREG_RESAMPLE_THUMB_)
#include "arm/resample_thumb.inc"
#else

// One row of a tile (n >= 1 columns): source rows r0, r1 weighted wy0,
// wy1, the columns' taps in `taps`. Not inlined, so that its loop has the
// registers to itself (at -Os the compiler otherwise spills the tile's
// pointers on every pixel: 36 instructions a pixel on Cortex-M4, now 21).
__attribute__((noinline)) void resample_row(const uint8_t *r0, const uint8_t *r1, uint32_t wy0,
                                            uint32_t wy1, const Tap *taps, uint8_t *out,
                                            int32_t n) {
    const Tap *const end = taps + n;
    do {
        const uint32_t a = taps->i0, b = a + taps->step, wb = taps->frac, wa = kOne - wb;
        const uint32_t top = r0[a] * wa + r0[b] * wb;
        const uint32_t bottom = r1[a] * wa + r1[b] * wb;
        *out++ = static_cast<uint8_t>((top * wy0 + bottom * wy1 + (1u << 15)) >> 16);
    } while (++taps != end);
}

#endif

#if defined(EVOREG_RESAMPLE_DSP_) || defined(EVOREG_RESAMPLE_THUMB_)

// One row of n pixels: the target's kernel for the taps before the last
// source column's (inner of them), then that column's one value.
void row_with_edge(const uint8_t *r0, const uint8_t *r1, uint32_t wy1, const Tap *taps,
                   int32_t inner, int32_t n, uint8_t *out) {
#if defined(EVOREG_RESAMPLE_DSP_)
    if (inner > 0) row_taps_dsp(r0, r1, wy1, out, taps, inner);
#else
    if (inner > 0) row_thumb(r0, r1, wy1, out, taps, taps + inner);
#endif
    if (inner < n) {
        const uint8_t edge = edge_pixel(r0, r1, wy1, taps[inner].i0);
        for (int32_t k = inner; k < n; ++k) out[k] = edge;
    }
}

#endif

}  // namespace

#if defined(EVOREG_RESAMPLE_DSP_) || defined(EVOREG_RESAMPLE_THUMB_)

void resample_taps(const uint8_t *r0, const uint8_t *r1, Tap ty, const Tap *taps, int32_t n,
                   uint8_t *out) {
    row_with_edge(r0, ty.step == 0 ? r0 : r1, ty.frac, taps, inner_taps(taps, n), n, out);
}

#endif

#if defined(EVOREG_RESAMPLE_DSP_)

// Columns in tiles of kTile pixels, each tile's table made once for all
// its rows (on the stack: 384 bytes, the direct loop's taps took 256).
void resample(const ImageView &src, uint8_t *dst, int32_t dst_w, int32_t dst_h,
              size_t dst_stride) {
    constexpr int32_t kTile = 48;
    uint32_t table[2 * kTile];
    const uint32_t last_col = uint32_t(src.width - 1), last_row = uint32_t(src.height - 1);
    AxisTaps col_taps(src.width, dst_w);
    for (int32_t x0 = 0; x0 < dst_w; x0 += kTile) {
        const int32_t n = dst_w - x0 < kTile ? dst_w - x0 : kTile;
        int32_t inner = 0;  // the tile's taps before the last source column's
        for (int32_t k = 0; k < n; ++k) {
            const uint32_t u = col_taps.next_position(), f = u & (kOne - 1);
            if ((u >> kFracBits) == last_col) continue;
            uint32_t *slot = table + 8 * (k >> 2) + kTableSlot[k & 3];
            slot[0] = u >> kFracBits;
            slot[1] = (kOne - f) | (f << 16);
            inner = k + 1;
        }
        if ((inner & 3) >= 2) {  // the tail's slots in pixel order: 0, 1, 2 at words 0, 2, 4
            uint32_t *group = table + 8 * (inner >> 2);
            const uint32_t o = group[2], w = group[3];
            group[2] = group[4], group[3] = group[5], group[4] = o, group[5] = w;
        }
        if (inner > 0) {
            TileJob job(src, dst + x0, dst_stride, dst_h, table, inner);
            tile_dsp(&job);
        }
        if (inner == n) continue;
        // The pixels of the last source column: f = 0, one value a row.
        AxisTaps rows(src.height, dst_h);
        uint8_t *out = dst + x0;
        for (int32_t j = 0; j < dst_h; ++j, out += dst_stride) {
            const uint32_t v = rows.next_position(), i0 = v >> kFracBits, wy1 = v & (kOne - 1);
            const uint8_t *r0 = src.row(int32_t(i0));
            const uint8_t e = edge_pixel(r0, i0 < last_row ? r0 + src.stride : r0, wy1, last_col);
            for (int32_t k = inner; k < n; ++k) out[k] = e;
        }
    }
}

#elif defined(EVOREG_RESAMPLE_THUMB_)

// Columns in tiles whose taps live on the stack, made once per tile.
void resample(const ImageView &src, uint8_t *dst, int32_t dst_w, int32_t dst_h,
              size_t dst_stride) {
    constexpr int32_t kTile = 64;
    const uint32_t last_row = uint32_t(src.height - 1);
    Tap cols[kTile];
    AxisTaps col_taps(src.width, dst_w);
    for (int32_t x0 = 0; x0 < dst_w; x0 += kTile) {
        const int32_t n = dst_w - x0 < kTile ? dst_w - x0 : kTile;
        for (int32_t k = 0; k < n; ++k) cols[k] = col_taps.next();
        const int32_t inner = inner_taps(cols, n);
        AxisTaps row_taps(src.height, dst_h);
        uint8_t *out = dst + x0;
        for (int32_t j = 0; j < dst_h; ++j, out += dst_stride) {
            const uint32_t v = row_taps.next_position(), i0 = v >> kFracBits, wy1 = v & (kOne - 1);
            const uint8_t *r0 = src.row(int32_t(i0));
            row_with_edge(r0, i0 < last_row ? r0 + src.stride : r0, wy1, cols, inner, n, out);
        }
    }
}

#else

void resample_taps(const uint8_t *r0, const uint8_t *r1, Tap ty, const Tap *taps, int32_t n,
                   uint8_t *out) {
    if (n > 0) resample_row(r0, ty.step ? r1 : r0, kOne - ty.frac, ty.frac, taps, out, n);
}

// Columns are processed in tiles whose taps live on the stack: the taps are
// computed once per tile instead of once per pixel, and no scratch memory is
// needed, so the same code serves the footprint cache and evoreg_resample().
void resample(const ImageView &src, uint8_t *dst, int32_t dst_w, int32_t dst_h,
              size_t dst_stride) {
    constexpr int32_t kTile = 64;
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

#endif

}  // namespace evoreg
