// Reduced-resolution copies for the simplex's pre-processing: the mean of
// each factor x factor block, rounded (halves up). Partial blocks at the
// right and bottom edges are dropped: the result is floor(w / factor) x
// floor(h / factor).
#ifndef EVOREG_BOX_FILTER_H
#define EVOREG_BOX_FILTER_H

#include <stdint.h>

#include "../common/image_view.h"

namespace evoreg {

// dst holds (src.width / factor) * (src.height / factor) bytes, rows
// src.width / factor apart; 1 <= factor <= 16, both sides >= factor.
void box_filter(const ImageView &src, int32_t factor, uint8_t *dst);
// box_filter(src, 2, dst), the pyramid's levels: apart, so that a firmware
// without the simplex's grid links none of the other factors' loops.
void box_halve(const ImageView &src, uint8_t *dst);
// One row of it: out[i] the rounded mean of a[2i], a[2i+1], b[2i], b[2i+1],
// i < w (a streamed pyramid level's rows).
void box_halve_row(const uint8_t *a, const uint8_t *b, uint8_t *out, int32_t w);

}  // namespace evoreg

#endif
