// The exact exhaustive's first step: a good incumbent, so that its proof
// prunes hard from the first size on. It is the auto method's search
// (pyramid_search.h, with the default min_side and candidates) run in
// memory the caller lends it (the integral image's bytes, before the image
// is built), its coarse templates in a footprint cache of its own there;
// then each final candidate is evaluated through the run and the best
// polished by the discrete descent of descent.h (every pose a budgeted
// evaluation): the run's best is the incumbent. When the room is too small
// for the search (a scene far larger than the cover) nothing is done.
//
// Cost: the pyramid search's, charged by it as pre-processing work; the
// candidates and the polish as budgeted evaluations.
#ifndef EVOREG_COARSE_SCAN_H
#define EVOREG_COARSE_SCAN_H

#include <stddef.h>
#include <stdint.h>

#include "../optim/optimiser.h"

namespace evoreg {

constexpr uint32_t kCoarseCandidates = 4;
constexpr uint32_t kCoarseMinSide = 6;
constexpr int32_t kPolishSteps = 24;

// False if the run stopped.
bool coarse_search(Run &run, const ImageProblem &images, uint8_t *room, size_t room_bytes);

}  // namespace evoreg

#endif
