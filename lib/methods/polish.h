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
// with its scales (else it does nothing). False if the run stopped. For a
// problem with the angle (its fourth coordinate, degrees), each step first
// tries the nearest poses an axis at a time and the angle a step either way
// (the turn that moves the footprint's rim a pixel, half of it, a quarter),
// and takes the descent's step only where none of them is better.
bool polish_starts(Run &run, real *starts, value *values, uint32_t count);

// The first n starts sorted best first (a polished start may have overtaken
// another; equal values keep their order).
void sort_starts(real *starts, value *values, uint32_t n);

}  // namespace evoreg

#endif
