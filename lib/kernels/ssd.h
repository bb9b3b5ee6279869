// The objective's inner kernel: the exact sum of squared differences of two
// 8-bit rectangles.
#ifndef EVOREG_SSD_H
#define EVOREG_SSD_H

#include <stddef.h>
#include <stdint.h>

namespace evoreg {

// sum over the w x h rectangle of (a - b)^2: rows summed in 32 bits (one
// row, or on Cortex-M a chunk of rows of at most kMaxSweepArea pixels, half
// that with the DSP extension), those sums in 64. Any w, h >= 0, rows
// anywhere (no alignment needed): the same integer on every build.
uint64_t ssd(const uint8_t *a, size_t a_stride, const uint8_t *b, size_t b_stride,
             int32_t w, int32_t h);

// The SSD of a w x h template t (rows w apart) at `count` consecutive
// positions of a row: acc[k] = sum over the rectangle at a + k. Swept
// position-wise, so that a narrow template still fills the vector unit (on
// Cortex-M five or four positions a pass share each scene load: the
// cheapest SSD there from four positions on); w * h <= kMaxSweepArea keeps
// each sum within 32 bits. Nothing outside the positions' rectangles is read.
constexpr uint64_t kMaxSweepArea = 66051;  // floor(2^32 / 255^2): 66052 * 255^2 > 2^32
void ssd_sweep(const uint8_t *a, size_t a_stride, const uint8_t *t, int32_t w, int32_t h,
               int32_t count, uint32_t *acc);

}  // namespace evoreg

#endif
