// A regular grid over a box, visited like an odometer (axis 0 fastest):
// the exhaustive method and the simplex's pre-processing both walk one.
#ifndef EVOREG_GRID_H
#define EVOREG_GRID_H

#include <stdint.h>

#include "optimiser.h"

namespace evoreg {

class Grid {
public:
    explicit Grid(int dim) : dim_(dim) {}

    // Axis d: every `step` from lower while <= upper (step > 0).
    void set_by_step(int d, real lower, real step, real upper);
    // Axis d: `count` points evenly from lower to upper (1: the middle).
    void set_by_count(int d, real lower, real upper, uint32_t count);

    void point(real *x) const;
    real step(int d) const { return step_[d]; }
    uint32_t count(int d) const { return count_[d]; }

    // Steps axis `from` (resetting the axes below it), carrying upwards.
    // Returns the highest axis that moved, or dim when the grid is done.
    int advance(int from = 0);

private:
    int dim_;
    real lower_[kMaxDim] = {};
    real step_[kMaxDim] = {};
    uint32_t count_[kMaxDim] = {};
    uint32_t k_[kMaxDim] = {};
};

}  // namespace evoreg

#endif
