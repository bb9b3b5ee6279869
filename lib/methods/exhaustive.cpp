// The exhaustive method.
//
// On a registration (problem().images set) it is exact: it returns the
// objective's global minimum over every footprint size between the scale
// limits (FootprintSizes: no size is skipped, each is evaluated at one scale
// that gives it; in the fixed build a size that no Q16.16 scale gives does
// not exist for the objective either) and every position of the bounds;
// among equal errors, the first in walk order (the scale outermost and
// ascending, then y, then x). With grid_stride > 1 it takes every
// grid_stride-th x and y from the lower bounds instead, and is exact only
// over those positions.
//
// Two steps:
//   1. An incumbent (coarse_scan.h, at grid_stride 1): the auto method's
//      pyramid search, run in the integral image's bytes before the image
//      is built, its candidates and the descent from the best through the
//      run's budgeted evaluations. Proving the minimum costs far less from
//      a good incumbent: every bound is compared with its error from the
//      first size on (without one, the sizes below the true one, walked
//      first, prune against a poor best).
//   2. The proof (certify.h): every size and position, skipped where a
//      lower bound of the error shows it cannot beat the best (or tie it
//      earlier in walk order), evaluated privately otherwise; each pose
//      that becomes the best is evaluated through the run too (preferred
//      on ties, Run::evaluate_preferred()), so the run's best is the answer
//      whatever order the poses were found in. certify() is the same step
//      from any incumbent (exhaustive.h).
//
// The bounds (block_bound.h), in the build's own arithmetic: the error
// (Error::error(), objective/error.h) is, for an objective whose
// kSsdBoundHolds says so, non-decreasing in the SSD for fixed n_in, n_out
// in both builds, so an integer lower bound L of the SSD gives an error
// bound never above the error evaluate() computes.
// The template's block sums are known as intervals from its own pixels (no
// footprint is resampled for the bounds; the cache resamples those whose
// SSD is needed). The zero-mean objective (without a mask) has its own
// bound (zero_mean_bound.h): an upper bound of the correlation of a
// footprint wholly inside, from the scene's block sums and the resampled
// template's, compared with the correlation below which the error as
// computed passes the best's (ZeroMeanError::correlation_limit()), in
// integers in both builds; its scratch is two integral images (a, a^2:
// EVOREG_EXHAUSTIVE_ZNCC_BYTES). With a mask the proof evaluates every
// pose the penalty does not exclude.
//
// Cost, charged to the run as pre-processing before the work (certify.h):
// the pyramid search's levels and coarse evaluations; the integral image,
// its area; a size's template sums, the pixels and taps they weigh; the row
// test one unit a position, a tile two, a level one per block it reads; a
// private SSD its pixels (counted as a pre-processing evaluation when
// whole). Budgeted: the incumbent's candidates and descent, and each new
// best. A refused charge (pixel budget spent, the evaluation budget or its
// allowance spent, or the callback stopped the run) ends the method with
// the run's stop reason and the run's best so far; the callback is polled
// as the charges accrue.
//
// Without the scratch for the integral image (exhaustive_scratch_bytes())
// there is neither incumbent search nor bound: every position the penalty
// does not exclude is evaluated, the same answer, slower.
//
// With rotation (a registration whose problem has the angle axis) the
// incumbent is auto's turned search and polish, which the registration
// runs first (MethodSpec::pyramid_when_turned), and the walk is
// turned_proof.h's: every size, every angle of its grid, every position.
//
// On other problems (the analytic tests) it walks a grid, the last axis
// outermost: discrete axes step by grid_stride, continuous ones by
// scale_step, from the lower bound while <= the upper bound. A slice of the
// outermost axis whose first point the problem calls equivalent to the
// previous slice's is skipped whole.
#include "exhaustive.h"
#include "../optim/settings.h"

#include "../objective/block_bound.h"
#include "../objective/zero_mean_bound.h"
#include "certify.h"
#include "coarse_scan.h"
#include "turned_proof.h"
#include "../common/footprint_sizes.h"
#include "../optim/grid.h"
#include "../objective/objective.h"
#include "../optim/method_spec.h"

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
static_assert(kBoundScratchRoom == 2720,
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

WalkBox walk_box(const Problem &p) {
    return WalkBox{real_round(p.lower[0]), real_round(p.upper[0]), real_round(p.lower[1]),
                   real_round(p.upper[1]),  p.lower[2],             p.upper[2]};
}

size_t exhaustive_scratch_bytes(int32_t cover_w, int32_t cover_h) {
    return BlockBound::bytes(cover_w, cover_h);
}

namespace {

// The run's best as a pose of the walk (the walk's own scale is looked up
// by the certifier).
ExactPose best_pose(const Run &run, const ImageProblem &im) {
    const real *b = run.best_x();
    const Footprint f = footprint_of(im.tmpl.width, im.tmpl.height, b[2]);
    return ExactPose{real_round(b[0]), real_round(b[1]), f.w, f.h, b[2]};
}

// The integral images' bytes the proof will carve from `scratch` (taken
// from a copy of it: nothing is carved), free for the incumbent's search
// until they are built; nullptr if the proof has no bounds. Not inlined,
// nor the proof below, so that no certifier is on the stack while the
// coarse search runs (a Cortex-M0's 16 KB hold the workspace too).
__attribute__((noinline)) uint8_t *incumbent_room(Run &run, const ImageProblem &im, int32_t stride,
                                                  Arena probe, size_t *room) {
    Certifier c(run, im, stride);
    c.carve(probe);
    return c.spare(room);
}

// The proof from the run's best (if any) over every size and position.
__attribute__((noinline)) bool prove_best(Run &run, const ImageProblem &im, int32_t stride,
                                          Arena &scratch) {
    Certifier c(run, im, stride);
    c.carve(scratch);
    if (run.used() > 0) c.offer_known(best_pose(run, im), run.best_f());
    return c.walk();
}

}  // namespace

namespace {

// A registration that turns its footprint (the angle the problem's last
// axis); a constant false in a build without rotation, which then links no
// turned walk.
bool turned_problem(const Problem &p) {
    return kRotationBuilt && p.images != nullptr && p.dim == kAngle + 1;
}

}  // namespace

static evoreg_status exhaustive(Run &run, const MethodSettings &settings, Arena &scratch) {
    if (run.problem().images == nullptr) {
        grid_walk(run, settings);
        return EVOREG_OK;
    }
    const ImageProblem &im = *run.problem().images;
    // With rotation the incumbent is the turned search's and polish's (run
    // before the method: pyramid_when_turned), the walk turned_proof.h's.
    if (turned_problem(run.problem())) {
        if (prove_turned(run, im, scratch, settings.grid_stride)) run.finish(EVOREG_STOP_COMPLETE);
        return EVOREG_OK;
    }
    // The incumbent: a coarse search in the integral image's bytes, its
    // best polished through the run (on the walk's grid only at stride 1).
    size_t room = 0;
    uint8_t *spare = incumbent_room(run, im, settings.grid_stride, scratch, &room);
    if (settings.grid_stride == 1 && spare != nullptr && !coarse_search(run, im, spare, room))
        return EVOREG_OK;
    if (prove_best(run, im, settings.grid_stride, scratch)) run.finish(EVOREG_STOP_COMPLETE);
    return EVOREG_OK;
}


namespace {

evoreg_status check_exhaustive(const evoreg_config &c, const ImageSizes &) {
    // Its numbers are the table's (EVOREG_CONFIG_LIMITS), but this rule.
    // The analytic problems' scale grid stays within kMaxGridCount points,
    // counted the same way in both builds.
    if (real_grid_count(real_from_api(c.s_min), real_from_api(c.scale_step),
                        real_from_api(c.s_max)) >= kMaxGridCount)
        return EVOREG_ERR_CONFIG;
    return EVOREG_OK;
}

size_t exhaustive_scratch(const evoreg_config &c, const ImageSizes &z) {
    // With rotation: the turned walk's (EVOREG_EXHAUSTIVE_TURNED_BYTES).
    if (turns(c)) return turned_proof_bytes(z.scene_w, z.scene_h, z.fw_max, z.fh_max);
    const Cover k = exhaustive_cover(z.scene_w, z.scene_h, c.x_min, c.x_max, c.y_min, c.y_max,
                                     z.fw_max, z.fh_max);
    // The zero-mean objective's bound without a mask: its own two integral
    // images (EVOREG_EXHAUSTIVE_ZNCC_BYTES).
    if (zero_mean_objective(c) && !z.masked)
        return ZeroMeanBound::bytes(k.w, k.h);
    return exhaustive_scratch_bytes(k.w, k.h);
}

void exhaustive_defaults(evoreg_config *c, const ImageSizes &) {
    c->grid_stride = 1;
    c->scale_step = real_to_api(real(0.01));
}

// Its walk at stride 1, complete, is its own proof.
bool exhaustive_certified(const Run &run, const evoreg_config &c) {
    return run.used() > 0 && run.stop == EVOREG_STOP_COMPLETE && c.grid_stride == 1;
}

// The proof of another method's result (cfg.certify): certify() from the
// run's best. True if it is the exact minimum, or the proof met a better
// pose and finished with it (the run's best now). A stopped proof leaves
// the run's stop reason; a finished one, the method's.
bool exhaustive_prove(Run &run, Arena &scratch) {
    const ImageProblem &images = *run.problem().images;
    const evoreg_stop method_stop = run.stop;
    if (turned_problem(run.problem())) {
        if (!prove_turned(run, images, scratch, 1)) return false;
    } else if (certify(run, images, scratch, best_pose(run, images), run.best_f()).outcome ==
               Certificate::kStopped) {
        return false;
    }
    run.stop = method_stop;
    return true;
}

}  // namespace

// It reads no pre-processing and searches the images whole (no streaming);
// the library's prover.
const MethodSpec kExhaustiveSpec = {
    .run = exhaustive,
    .check = check_exhaustive,
    .scratch_bytes = exhaustive_scratch,
    .defaults = exhaustive_defaults,
    .turns = true,
    .pyramid_when_turned = true,
    .certified = exhaustive_certified,
    .prove = exhaustive_prove,
};

}  // namespace evoreg
