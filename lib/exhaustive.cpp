// The exhaustive reference: every grid point of the box, the last axis
// outermost (for registration: scale outside, so the footprint cache always
// hits). Discrete axes step by grid_stride, continuous ones by scale_step,
// from the lower bound while <= the upper bound. A slice of the outermost
// axis whose first point the problem calls equivalent to the previous
// slice's is skipped whole: for registration, a scale with the same
// footprint as the previous one gives the same errors everywhere.
#include "grid.h"
#include "optimiser.h"

namespace evoreg {

void exhaustive(Run &run, const MethodSettings &settings, Arena &) {
    const Problem &p = run.problem();
    const int outer = p.dim - 1;
    Grid grid(p.dim);
    for (int d = 0; d < p.dim; ++d)
        grid.set_by_step(d, p.lower[d],
                         p.discrete[d] ? real_from_int(settings.grid_stride)
                                       : real_from_api(settings.scale_step),
                         p.upper[d]);
    real x[kMaxDim], start[kMaxDim], previous[kMaxDim];
    bool have_previous = false;
    for (int moved = outer; moved < p.dim;) {
        grid.point(x);
        if (moved >= outer) {  // the first point of a slice
            run.snap(x, start);
            const bool skip = have_previous && p.equivalent != nullptr &&
                              p.equivalent(p.ctx, previous, start);
            for (int d = 0; d < p.dim; ++d) previous[d] = start[d];
            have_previous = true;
            if (skip) {
                moved = grid.advance(outer);
                continue;
            }
        }
        value fx;
        if (!run.evaluate(x, &fx)) return;  // stop: BUDGET or CALLBACK
        moved = grid.advance();
    }
    run.stop = EVOREG_STOP_COMPLETE;
}

}  // namespace evoreg
