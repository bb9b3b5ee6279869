// The zero-mean objective's kernels: besides the SSD, the sums of each
// side and of its squares, from which the correlation follows
// (objective/error.h).
#ifndef EVOREG_MOMENTS_H
#define EVOREG_MOMENTS_H

#include <stddef.h>
#include <stdint.h>

namespace evoreg {

// Over a w x h rectangle of a (rows a_stride apart) against t (t_stride
// apart): sum a, sum a^2, sum t, sum t^2 and sum (a - t)^2, added to
// out[0..4]. Rows summed in 32 bits (a row of at most EVOREG_MAX_DIMENSION
// pixels keeps each below 2^31), rows in 64: exact on every build.
struct PatchMoments {
    uint64_t sa, saa, st, stt, ssd;
};
void add_moments(const uint8_t *a, size_t a_stride, const uint8_t *t, size_t t_stride, int32_t w,
                 int32_t h, PatchMoments *out);

// The sums of a and a^2 over the w x h windows at `count` consecutive
// positions of a row (window k starts at a + k), w * h <= kMaxSweepArea
// (ssd.h) so that each fits 32 bits: a running sum along each row.
void window_sums(const uint8_t *a, size_t a_stride, int32_t w, int32_t h, int32_t count,
                 uint32_t *sa, uint32_t *saa);

}  // namespace evoreg

#endif
