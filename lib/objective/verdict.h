// The verdict's score: how well the scene under a footprint matches the
// resampled template, independent of contrast and brightness.
#ifndef EVOREG_VERDICT_H
#define EVOREG_VERDICT_H

#include <stdint.h>

#include "../common/image_view.h"
#include "../common/numeric.h"
#include "objective.h"

namespace evoreg {

// Zero-mean normalised cross-correlation over the footprint's pixels inside
// the scene, in [-1, 1]; 0 if the footprint misses the scene or either side
// is flat. t gives the template resampled to fw x fh.
real match_score(const ImageView &scene, FootprintRows &t, int32_t fw, int32_t fh, int32_t x,
                 int32_t y);

// Where a match's rivals may lie: the best kRivals local minima of the SSD
// between the scene and t on a sparse grid of at most kRivalSamples of the
// footprint's pixels (every c-th, c from an eighth of the short side up),
// over the corners of `region` {x0, y0, x1, y1} `step` px apart whose
// footprint lies inside the scene, leaving out those within `exclude` px of
// (cx, cy) on both axes; best first. The sampled SSD only ranks them (a
// scene's border or a minimum between the grid's corners shifts it): each
// is to be settled by a descent. A row's local minima are checked against
// the rows above and below as they would enter the list; rival_scan_cost()
// bounds the pixel comparisons.
constexpr int32_t kRivals = 3;
constexpr int32_t kRivalSamples = 256;
struct RivalScan {
    int32_t region[4];
    int32_t step;
    int32_t cx, cy, exclude;
    // Whether a corner lies in the box left out around (cx, cy).
    __attribute__((always_inline)) bool excludes(int32_t x, int32_t y) const {
        return x - cx >= -exclude && x - cx <= exclude && y - cy >= -exclude && y - cy <= exclude;
    }
};
struct SampledMinima {
    int32_t x[kRivals], y[kRivals];
    int32_t count;
};
uint64_t rival_scan_cost(int32_t fw, int32_t fh, const RivalScan &scan);
// A scan's step for t: the longest power-of-two shift up to `most` px at
// which t still correlates at least 1/2 with itself along rows (each shift
// measured, one pass over t): a match's valley is then wider than the
// step, and a minimum between the grid's corners shows at the nearest.
int32_t rival_scan_step(FootprintRows &t, int32_t fw, int32_t fh, int32_t most);
void sampled_minima(const ImageView &scene, FootprintRows &t, int32_t fw, int32_t fh,
                    const RivalScan &scan, SampledMinima *out);

}  // namespace evoreg

#endif
