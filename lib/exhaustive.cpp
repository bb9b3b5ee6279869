// The exhaustive method.
//
// On a registration (problem().images set) it is exact: it walks every
// footprint size between the scale limits (FootprintSizes: no size is
// skipped, each is evaluated at one scale that gives it; in the fixed build
// a size that no Q16.16 scale gives does not exist for the objective
// either) and every position of the bounds, the scale outermost and
// ascending, then y, then x, and returns the objective's global minimum;
// among equal errors, the first in that order. With grid_stride > 1 it walks
// every grid_stride-th x and y from the lower bounds instead, and is exact
// only over those positions.
//
// Successive elimination: a position is evaluated only if a lower bound of
// its error could still beat the best. The error is value_ratio(SSD, n_in)
// + value_penalty(c, n_out), non-decreasing in the SSD for fixed n_in, n_out
// in both builds, so an integer lower bound L of the SSD (block_bound.h)
// gives the error bound value_ratio(L, n_in) + value_penalty(c, n_out) in
// the build's own arithmetic: never above the error evaluate() computes.
//
// First a seed: a sparse walk (every kSeedStride-th position of every
// kSeedSizeStep-th size) pruning against its own best, then every position
// and size within one sparse step of that best, each evaluated privately
// (footprint_error(), the objective's formula on the cached template: bit
// for bit what evaluate() returns). The seed is thus the error of a pose the
// main walk visits. The main walk then skips a position whose bound is >=
// the run's best so far (an equal error later in the walk would not replace
// it: the Run keeps the first of equal values) or > the seed (the seed's own
// pose, and any pose that ties it, still gets evaluated, so ties keep going
// to the first in walk order). Without the seed the walk spends most of its
// time at the sizes below the true one, pruning against a poor best
// (figures at kSeedStride). The bound, in every pass:
//   - Wholly inside the scene: the least SSD T that the test skips is found
//     by bisection once per footprint size and best, and a level prunes when
//     its numerator reaches T * M, read block row by block row and stopping
//     as soon as it does.
//   - Partly outside: the penalty alone is tried first (whole rows at once,
//     and the rest of a row once the footprint leaves the scene's right
//     side), then the blocks wholly inside give L.
//
// Cost, charged to the run before the work: the integral image
// scene_w * scene_h pixels; a size's template block sums, when first needed
// in a pass, fw * fh per level; a bound one unit per block it reads (the
// first block row of the first level for a whole row of positions wholly
// inside at once, the rest row by row); a seeding evaluation fw * fh
// (counted as a pre-processing evaluation). Full evaluations cost fw * fh
// through evaluate(). A refused charge (pixel budget spent, the evaluation
// budget spent, or the callback stopped the run) ends the method with the
// run's stop reason; the callback is polled as the charges accrue.
//
// Without the scratch for the integral image (exhaustive_scratch_bytes())
// the method evaluates every position: the same answer, slower.
//
// On other problems (the analytic tests) it walks a grid, the last axis
// outermost: discrete axes step by grid_stride, continuous ones by
// scale_step, from the lower bound while <= the upper bound. A slice of the
// outermost axis whose first point the problem calls equivalent to the
// previous slice's is skipped whole.
#include "exhaustive.h"
#include "validate.h"

#include "block_bound.h"
#include "certify.h"
#include "coarse_scan.h"
#include "footprint_sizes.h"
#include "grid.h"
#include "objective.h"
#include "optimiser.h"

namespace evoreg {

namespace {

void grid_walk(Run &run, const MethodSettings &settings) {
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
    run.finish(EVOREG_STOP_COMPLETE);
}

}  // namespace

// The constant of exhaustive.h's formula (and of EVOREG_EXHAUSTIVE_BYTES).
static_assert(round_up(kBoundSumsRoom * sizeof(uint32_t)) == 1040,
              "the template block sums changed: update exhaustive.h and evoreg.h");

namespace {

int32_t clamp_to(int64_t v, int32_t n) { return v < 0 ? 0 : (v > n ? n : int32_t(v)); }

}  // namespace

Cover exhaustive_cover(int32_t scene_w, int32_t scene_h, int32_t x_min, int32_t x_max,
                       int32_t y_min, int32_t y_max, int32_t fw_max, int32_t fh_max) {
    Cover c;
    c.x0 = clamp_to(x_min, scene_w);
    c.y0 = clamp_to(y_min, scene_h);
    c.w = clamp_to(int64_t(x_max) + fw_max, scene_w) - c.x0;
    c.h = clamp_to(int64_t(y_max) + fh_max, scene_h) - c.y0;
    return c;
}

size_t exhaustive_scratch_bytes(int32_t cover_w, int32_t cover_h) {
    return BlockBound::bytes(cover_w, cover_h);
}

evoreg_status exhaustive(Run &run, const MethodSettings &settings, Arena &scratch) {
    if (run.problem().images == nullptr) {
        grid_walk(run, settings);
        return EVOREG_OK;
    }
    const ImageProblem &im = *run.problem().images;
    Certifier c(run, im, settings.grid_stride);
    c.carve(scratch);
    // The incumbent: a coarse search in the integral image's bytes, its
    // best polished through the run (on the walk's grid only at stride 1).
    size_t room = 0;
    uint8_t *spare = c.spare(&room);
    if (settings.grid_stride == 1 && spare != nullptr && !coarse_search(run, im, spare, room))
        return EVOREG_OK;
    if (run.used() > 0) {
        const real *b = run.best_x();
        const Footprint f = footprint_of(im.tmpl.width, im.tmpl.height, b[2]);
        c.offer_known(ExactPose{real_round(b[0]), real_round(b[1]), f.w, f.h, b[2]}, run.best_f());
    }
    if (c.walk()) run.finish(EVOREG_STOP_COMPLETE);
    return EVOREG_OK;
}


namespace {

evoreg_status check_exhaustive(const evoreg_config &c, const ImageSizes &) {
    if (c.grid_stride < 1 || c.grid_stride > EVOREG_MAX_DIMENSION ||
        !api_positive_to(c.scale_step, real(30000)))
        return EVOREG_ERR_CONFIG;
    // The analytic problems' scale grid stays within kMaxGridCount points,
    // counted the same way in both builds.
    if (real_grid_count(real_from_api(c.s_min), real_from_api(c.scale_step),
                        real_from_api(c.s_max)) >= kMaxGridCount)
        return EVOREG_ERR_CONFIG;
    return EVOREG_OK;
}

size_t exhaustive_scratch(const evoreg_config &c, const ImageSizes &z) {
    const Cover k = exhaustive_cover(z.scene_w, z.scene_h, c.x_min, c.x_max, c.y_min, c.y_max,
                                     z.fw_max, z.fh_max);
    return exhaustive_scratch_bytes(k.w, k.h);
}

void exhaustive_defaults(evoreg_config *c, const ImageSizes &) {
    c->grid_stride = 1;
    c->scale_step = real_to_api(real(0.01));
}

}  // namespace

const MethodSpec kExhaustiveSpec = {exhaustive, check_exhaustive, exhaustive_scratch,
                                    exhaustive_defaults};

}  // namespace evoreg
