// The verdict's score: how well the scene under a footprint matches the
// resampled template, independent of contrast and brightness.
#ifndef EVOREG_VERDICT_H
#define EVOREG_VERDICT_H

#include <stdint.h>

#include "image_view.h"
#include "numeric.h"
#include "objective.h"

namespace evoreg {

// Zero-mean normalised cross-correlation over the footprint's pixels inside
// the scene, in [-1, 1]; 0 if the footprint misses the scene or either side
// is flat. t gives the template resampled to fw x fh.
real match_score(const ImageView &scene, FootprintRows &t, int32_t fw, int32_t fh, int32_t x,
                 int32_t y);

}  // namespace evoreg

#endif
