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

// Where a repeated pattern's nearest copies may lie, nearer than a rival
// well separated from the match at (x, y) (evoreg.h): the offsets, more
// than 2 px and at most half the footprint's short side away, of the best
// kCopies local minima of the SSD between the scene and t on a sparse grid
// of at most kCopySamples of the footprint's pixels (every c-th, c from an
// eighth of the short side up), over offsets `step` px apart (at most
// kCopyColumns a side), at positions in bounds {x_min, y_min, x_max, y_max}
// whose footprint lies inside the scene; best first (the grid's SSD only
// ranks them: a scene's border or a copy between the grid's offsets shifts
// it). copy_cost() bounds its pixel comparisons.
constexpr int32_t kCopies = 3;
constexpr int32_t kCopySamples = 256;
constexpr int32_t kCopyColumns = 33;
struct CopyOffsets {
    int32_t u[kCopies], v[kCopies];
    int32_t count;
    int32_t step;
};
uint64_t copy_cost(int32_t fw, int32_t fh);
void nearest_copies(const ImageView &scene, FootprintRows &t, int32_t fw, int32_t fh, int32_t x,
                    int32_t y, const int32_t bounds[4], CopyOffsets *out);

}  // namespace evoreg

#endif
