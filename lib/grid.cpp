#include "grid.h"

namespace evoreg {

void Grid::set_by_step(int d, real lower, real step, real upper) {
    // Count the k with lower + k * step <= upper, exactly as point() will
    // compute them (the first estimate may be off by one either way).
    const real span = (upper - lower) / step;
    uint32_t n = span < real(4e9) ? static_cast<uint32_t>(span) + 1u : 4000000000u;
    while (n > 1 && lower + real_from_int(n - 1) * step > upper) --n;
    while (n < 4000000000u && lower + real_from_int(n) * step <= upper) ++n;
    lower_[d] = lower;
    step_[d] = step;
    count_[d] = n;
    k_[d] = 0;
}

void Grid::set_by_count(int d, real lower, real upper, uint32_t count) {
    if (count <= 1) {
        lower_[d] = (lower + upper) * real(0.5);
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
    for (int d = 0; d < dim_; ++d) x[d] = lower_[d] + real_from_int(k_[d]) * step_[d];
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
