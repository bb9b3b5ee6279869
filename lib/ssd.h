// The objective's inner kernel: the exact sum of squared differences of two
// 8-bit rectangles.
#ifndef EVOREG_SSD_H
#define EVOREG_SSD_H

#include <stddef.h>
#include <stdint.h>

namespace evoreg {

// sum over the w x h rectangle of (a - b)^2; w <= EVOREG_MAX_DIMENSION so a
// row's sum fits 32 bits and the whole sum 64 bits.
uint64_t ssd(const uint8_t *a, size_t a_stride, const uint8_t *b, size_t b_stride,
             int32_t w, int32_t h);

}  // namespace evoreg

#endif
