// A template mask's kernels (evoreg_config's mask): which footprint pixels
// count, its coarser levels, and a footprint's sums over the pixels that
// count. A mask here holds 1 where a pixel counts and 0 where it does not
// (the caller's nonzero bytes made 1 by the first resample).
#ifndef EVOREG_MASK_H
#define EVOREG_MASK_H

#include <stddef.h>
#include <stdint.h>

#include "../common/image_view.h"
#include "resample.h"
#include "sums.h"

namespace evoreg {

// The mask of a template resampled to dst_w x dst_h (resample.h's rule):
// dst pixel (i, j) is 1 when every source pixel its bilinear sample weighs
// (a neighbour's weight is 0 when its fraction is 0, or at the last pixel)
// is nonzero in mask, else 0; rows dst_stride apart.
void resample_mask(const ImageView &mask, uint8_t *dst, int32_t dst_w, int32_t dst_h,
                   size_t dst_stride);
// That rule for one sample, its taps given.
inline bool sample_counts(const ImageView &mask, Tap tx, Tap ty) {
    const uint8_t *m0 = mask.row(ty.i0), *m1 = ty.frac != 0 && ty.step != 0 ? m0 + mask.stride : m0;
    const int32_t c0 = tx.i0, c1 = tx.i0 + (tx.frac != 0 && tx.step != 0 ? 1 : 0);
    return m0[c0] != 0 && m0[c1] != 0 && m1[c0] != 0 && m1[c1] != 0;
}

// The next pyramid level of a masked template (floor of each side, rows
// w / 2 apart): a pixel counts (dst 1) where at least two of the four below
// count, and its value (in pixels, which holds box_halve()'s means) is
// then the rounded mean of those that count, so that no pixel that does
// not count enters it; else dst 0 and the box mean stays.
void masked_halve(const ImageView &tmpl, const ImageView &mask, uint8_t *pixels, uint8_t *dst);

// The simplex grid's coarse mask (box_filter()'s blocks): 1 where every
// pixel of the factor x factor block counts.
void mask_shrink(const ImageView &mask, int32_t factor, uint8_t *dst);

// The nonzero bytes of a w x h rectangle (rows stride apart).
uint64_t mask_count(const uint8_t *m, size_t stride, int32_t w, int32_t h);

// The sums of a w x h rectangle of the scene at a against the template at
// t over the pixels whose mask m (t's rows and stride) counts: each adds 1
// to s.n_in and its term to the SSD, and to the moments if asked
// (add_sums()'s).
void add_masked_sums(FootprintSums &s, const uint8_t *a, size_t a_stride, const uint8_t *t,
                     const uint8_t *m, size_t t_stride, int32_t w, int32_t h, bool moments);

}  // namespace evoreg

#endif
