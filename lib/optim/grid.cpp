#include "grid.h"

namespace evoreg {

void Grid::set_by_step(int d, real lower, real step, real upper) {
    const uint32_t n = real_grid_count(lower, step, upper);
    lower_[d] = lower;
    step_[d] = step;
    count_[d] = n;
    k_[d] = 0;
}

void Grid::set_by_count(int d, real lower, real upper, uint32_t count) {
    if (count <= 1) {
        lower_[d] = lower + (upper - lower) * real(0.5);
        step_[d] = upper - lower;
        count_[d] = 1;
    } else {
        lower_[d] = lower;
        step_[d] = (upper - lower) / real_from_int(count - 1);
        count_[d] = count;
    }
    k_[d] = 0;
}

void Grid::point(real *x) const {
    for (int d = 0; d < dim_; ++d) x[d] = lower_[d] + real_times_count(step_[d], k_[d]);
}

int Grid::advance(int from) {
    for (int d = 0; d < from; ++d) k_[d] = 0;
    for (int d = from; d < dim_; ++d) {
        if (++k_[d] < count_[d]) return d;
        k_[d] = 0;
    }
    return dim_;
}

}  // namespace evoreg
