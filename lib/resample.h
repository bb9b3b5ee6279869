// Bilinear pixel-centre resampling in integer arithmetic, the rule of the
// objective: footprint pixel (i, j) takes the template's bilinear sample at
// u = (i + 0.5) W / fw - 0.5, v = (j + 0.5) H / fh - 0.5, clamped to it.
//
// Destination pixel i of an axis of length n, from a source axis of length
// m, samples at u = (i + 0.5) * m / n - 0.5. In integers, with
// kFracBits = 8 fractional bits:
//
//     uq = round((2i + 1) * m * 2^8 / (2n)) - 2^7      (64-bit, halves up)
//     uq = clamp(uq, 0, (m - 1) * 2^8)
//     i0 = uq >> 8,  i1 = min(i0 + 1, m - 1),  f = uq & 255
//
// and a pixel is  (p00*(256-fx)*(256-fy) + p01*fx*(256-fy)
//                  + p10*(256-fx)*fy + p11*fx*fy + 2^15) >> 16,
// which stays below 2^24. The same integers in every build, so the resampled
// template is bit-identical in the float and the fixed-point library.
#ifndef EVOREG_RESAMPLE_H
#define EVOREG_RESAMPLE_H

#include <stddef.h>
#include <stdint.h>

#include "image_view.h"

namespace evoreg {

constexpr int kFracBits = 8;

// One axis sample: the source index, the step to its neighbour (0 at the
// last source pixel) and the neighbour's weight in 1/256.
struct Tap {
    uint16_t i0;
    uint8_t step;
    uint8_t frac;
};

// The tap of destination index i (0 <= i < dst_len) on an axis of src_len.
Tap axis_tap(int32_t i, int32_t src_len, int32_t dst_len);

// Resample all of src into dst (dst_w x dst_h, rows dst_stride apart).
// Sizes are 1..EVOREG_MAX_DIMENSION; the caller has checked them.
void resample(const ImageView &src, uint8_t *dst, int32_t dst_w, int32_t dst_h,
              size_t dst_stride);

}  // namespace evoreg

#endif
