// The polish: the pyramid search's starts descended into local minima at
// full resolution (auto's work after the search, and the verdict's).
#ifndef EVOREG_POLISH_H
#define EVOREG_POLISH_H

#include <stdint.h>

#include "../common/numeric.h"
#include "../optim/optimiser.h"

namespace evoreg {

// Polishes the first few of `count` starts (already evaluated, values[i]
// their errors, best first) into local minima over positions and footprint
// sizes, in place, and sorts them best first again; needs problem().images
// with its scales (else it does nothing). False if the run stopped.
bool polish_starts(Run &run, real *starts, value *values, uint32_t count);

}  // namespace evoreg

#endif
