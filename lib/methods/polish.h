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
// and takes the descent's step only where none of them is better. With
// `coupled`, where the best turned start stays it also tries the angle and
// the size together (a turn of a half, a quarter and the whole of that
// step either way, each with the descent's step at it), walking on where
// one is better: about 700 evaluations each time, so a caller asks it where no
// decision on the starts is still to come (a budgeted run spends them
// there, not before).
// With best_stays (not nullptr): on entry, whether the first start is
// known to stay under the cheap moves and the descent (the last polish
// left it there), so that its walk begins with what follows them; on
// return, whether the first start after the sort stays so.
bool polish_starts(Run &run, real *starts, value *values, uint32_t count, bool coupled = false,
                   bool *best_stays = nullptr);

// The best turned start's fine moves, after its polish (start, its error
// *fx; in place): the angle a sixteenth, an eighth and three sixteenths of
// the turn that moves its rim a pixel either way, each with the descent's
// step at it over the nearest kShiftedSteps sizes either way, the best
// taken while one is better (a few times at most). The polish's turns, a
// quarter and more, step over an exact match's minimum: where the scene
// holds the template itself, an angle off by a twentieth of that turn
// already moves pixels at the footprint's edge in or out of it, each one
// off by the contrast across the edge. Nothing if the run has no angle.
// False if the run stopped.
bool fine_turns(Run &run, real *start, value *fx);

// The first n starts sorted best first (a polished start may have overtaken
// another; equal values keep their order).
void sort_starts(real *starts, value *values, uint32_t n);

}  // namespace evoreg

#endif
