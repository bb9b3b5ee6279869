// The exhaustive reference: every grid point of the box, the last axis
// outermost (for registration: scale outside, so the footprint cache always
// hits). Discrete axes step by grid_stride, continuous ones by scale_step,
// from the lower bound while <= the upper bound. A slice of the outermost
// axis whose first point the problem calls equivalent to the previous
// slice's is skipped whole: for registration, a scale with the same
// footprint as the previous one gives the same errors everywhere.
#include "optimiser.h"

namespace evoreg {

namespace {

real grid_value(const Problem &p, const MethodSettings &s, int d, uint32_t k) {
    const real step = p.discrete[d] ? real_from_int(s.grid_stride) : s.scale_step;
    return p.lower[d] + real_from_int(k) * step;
}

}  // namespace

void exhaustive(Run &run, const MethodSettings &settings, Arena &) {
    const Problem &p = run.problem();
    const int outer = p.dim - 1;
    uint32_t k[kMaxDim] = {};
    real x[kMaxDim], slice_start[kMaxDim], previous_start[kMaxDim];
    bool have_previous = false;
    for (int d = 0; d < p.dim; ++d) x[d] = p.lower[d];

    for (;;) {
        // Odometer over k: x[d] = lower + k[d] * step, innermost axis 0.
        bool starts_slice = true;
        for (int d = 0; d < outer; ++d) starts_slice = starts_slice && k[d] == 0;
        bool skip_slice = false;
        if (starts_slice) {
            run.snap(x, slice_start);
            skip_slice = have_previous && p.equivalent != nullptr &&
                         p.equivalent(p.ctx, previous_start, slice_start);
            for (int d = 0; d < p.dim; ++d) previous_start[d] = slice_start[d];
            have_previous = true;
        }
        if (!skip_slice) {
            real fx;
            if (!run.evaluate(x, &fx)) return;  // stop = BUDGET
        }
        int d = skip_slice ? outer : 0;
        // A skipped slice starts with every inner k at 0: step the outer axis.
        for (; d < p.dim; ++d) {
            ++k[d];
            x[d] = grid_value(p, settings, d, k[d]);
            if (x[d] <= p.upper[d]) break;
            k[d] = 0;
            x[d] = p.lower[d];
        }
        if (d == p.dim) break;
    }
    run.stop = EVOREG_STOP_COMPLETE;
}

}  // namespace evoreg
