// The exhaustive method.
//
// On a registration (problem().images set) it is exact: it walks every
// footprint size between the scale limits (FootprintSizes: no size is
// skipped, each is evaluated at one scale that gives it) and every position
// of the bounds, the scale outermost and ascending, then y, then x, and
// returns the objective's global minimum; among equal errors, the first in
// that order (the Run keeps the first of equal values). With grid_stride > 1
// it walks every grid_stride-th x and y from the lower bounds instead, and
// is exact only over those positions.
//
// A position is evaluated only if a lower bound of its error is below the
// best error so far (successive elimination). The error is
// value_ratio(SSD, n_in) + value_penalty(c, n_out), increasing in the SSD
// for fixed n_in and n_out in both builds, so an integer lower bound L of
// the SSD gives the lower bound value_ratio(L, n_in) + value_penalty(c,
// n_out) of the error in the build's own arithmetic. L comes from
// block_bound.h's block sums. A position whose bound is >= the best is
// skipped: its error could at most equal the best, and an equal error later
// in the walk would not replace it. So:
//   - wholly inside the scene: the least SSD T whose error reaches the best
//     is found once per footprint size and best error (a bisection), and a
//     level prunes when its numerator reaches T * bw * bh; it is read block
//     row by block row and stops as soon as it does;
//   - partly outside: value_penalty(c, n_out) >= best prunes with no read;
//     otherwise the blocks wholly inside give L, and the error bound is
//     computed as above.
// Cost: building the integral image is charged scene_w * scene_h pixels,
// the template's block sums (once per footprint size, when first needed)
// the template pixels they read, and a bound one unit per block it reads,
// charged before each block row; full evaluations cost fw * fh as usual.
// A refused charge (pixel budget spent, or the callback stopped the run)
// ends the method with the run's stop reason. Without enough scratch for
// the integral image (exhaustive_scratch_bytes()) the method evaluates every
// position: the same answer, slower.
//
// On other problems (the analytic tests) it walks a grid, the last axis
// outermost: discrete axes step by grid_stride, continuous ones by
// scale_step, from the lower bound while <= the upper bound. A slice of the
// outermost axis whose first point the problem calls equivalent to the
// previous slice's is skipped whole.
#include "exhaustive.h"

#include "block_bound.h"
#include "footprint_sizes.h"
#include "grid.h"
#include "objective.h"
#include "optimiser.h"

namespace evoreg {

namespace {

int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }
int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }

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
    run.stop = EVOREG_STOP_COMPLETE;
}

// The objective's formula (objective.cpp) for a given SSD.
value error_of(uint64_t ssd, uint64_t n_in, real penalty, uint64_t n_out) {
    return value_ratio(ssd, n_in) + value_penalty(penalty, n_out);
}

// What a bound must show for a position to be skipped: its error >= `ge`
// (when ge_on), or > `gt` (when gt_on). Both tests are monotone in the error.
struct PruneTest {
    bool ge_on = false, gt_on = false;
    value ge = value(0), gt = value(0);
    bool any() const { return ge_on || gt_on; }
    bool prunes(value e) const { return (ge_on && e >= ge) || (gt_on && e > gt); }
};

// The least SSD in [0, 255^2 n] at which a footprint wholly inside (n_in =
// n, n_out = 0) would be skipped; false if even the largest would not be.
// A bisection: error_of is non-decreasing in the SSD.
bool least_pruned_ssd(uint64_t n, real penalty, const PruneTest &test, uint64_t *out) {
    uint64_t lo = 0, hi = 65025 * n;
    if (!test.prunes(error_of(hi, n, penalty, 0))) return false;
    while (lo < hi) {
        const uint64_t mid = lo + (hi - lo) / 2;
        if (test.prunes(error_of(mid, n, penalty, 0)))
            hi = mid;
        else
            lo = mid + 1;
    }
    *out = lo;
    return true;
}

// The seeding pass walks every kSeedStride-th position (of the walk's own
// positions) at every footprint size, with the same bound, evaluating
// privately; measured on the paper case (README) against 2, 4 and 8.
constexpr int32_t kSeedStride = 4;
constexpr uint32_t kSeedSizeStep = 1;

// Levels of at most this many block rows are read whole (one charge).
constexpr int32_t kWholeRows = 4;

class ExactSearch {
public:
    ExactSearch(Run &run, const ImageProblem &images, Arena &scratch)
        : run_(run), im_(images), pruning_(bound_.carve(scratch, images.scene)) {}

    // Seeds (with pruning), then walks; sets run.stop.
    void search(int32_t stride);

private:
    enum Verdict { kEvaluate, kPrune, kStop };

    // One walk over every size and every stride-th position; the seeding
    // pass evaluates privately. False if the run stopped.
    bool walk(int32_t stride, bool seeding);
    Verdict inside();
    Verdict clipped(int32_t x, int32_t y, uint64_t n_in, uint64_t n_out);
    bool prepare_sums();
    void refresh_limits();
    // The prune test as the run's best (or the seed) now stands.
    void update_test(bool seeding) {
        const bool ge_on = seeding ? have_seed_ : run_.used() > 0;
        const value ge = seeding ? seed_ : run_.best_f();
        if (ge_on != test_.ge_on || ge != test_.ge) {
            test_.ge_on = ge_on;
            test_.ge = ge;
            fresh_ = false;
        }
    }

    Run &run_;
    const ImageProblem &im_;
    BlockBound bound_;
    const bool pruning_;
    int32_t fw_ = 0, fh_ = 0;
    int32_t x_ = 0, y_ = 0;
    bool sums_ready_ = false;
    uint64_t sum_cost_ = 0;  // template pixels the block sums read
    PruneTest test_;
    // The seeding pass's best error: an error of a pose the walk visits.
    bool have_seed_ = false;
    value seed_ = value(0);
    // For positions wholly inside, valid while `fresh_`: whether any SSD is
    // pruned (`reachable_`), the least that is, and per level the numerator
    // that proves it (`limit_`, unusable when it overflows).
    bool fresh_ = false;
    bool reachable_ = false;
    uint64_t least_ = 0;
    uint64_t limit_[kBoundLevelCount] = {};
    bool limit_ok_[kBoundLevelCount] = {};
};

bool ExactSearch::prepare_sums() {
    if (sums_ready_) return true;
    if (!run_.charge(sum_cost_)) return false;
    bound_.sum_template(im_.resampled(im_.ctx, fw_, fh_));
    sums_ready_ = true;
    return true;
}

void ExactSearch::refresh_limits() {
    fresh_ = true;
    const uint64_t n = uint64_t(fw_) * uint64_t(fh_);
    reachable_ = least_pruned_ssd(n, im_.penalty, test_, &least_);
    if (!reachable_) return;
    for (int l = 0; l < kBoundLevelCount; ++l)
        limit_ok_[l] = !__builtin_mul_overflow(least_, bound_.grid(l).denominator, &limit_[l]);
}

// The footprint wholly inside the scene at (x_, y_).
ExactSearch::Verdict ExactSearch::inside() {
    if (!fresh_) refresh_limits();
    if (!reachable_) return kEvaluate;
    if (least_ == 0) return kPrune;  // every error is pruned
    if (!prepare_sums()) return kStop;
    for (int l = 0; l < kBoundLevelCount; ++l) {
        const BlockGrid &g = bound_.grid(l);
        if (g.kx == 0 || !limit_ok_[l]) continue;
        const BlockSpan span = {0, g.kx, 0, g.ky};
        // A level of a few block rows is read whole; a taller one row by
        // row, stopping as soon as its partial sum suffices.
        if (g.ky <= kWholeRows) {
            if (!run_.charge(span.count())) return kStop;
            if (bound_.numerator(l, x_, y_, span) >= limit_[l]) return kPrune;
            continue;
        }
        BlockBound::Rows rows;
        bound_.begin(l, x_, y_, span, &rows);
        uint64_t acc = 0;
        for (int32_t q = 0; q < g.ky; ++q) {
            if (!run_.charge(uint64_t(g.kx))) return kStop;
            const uint64_t r = bound_.next_row(&rows);
            acc = acc > UINT64_MAX - r ? UINT64_MAX : acc + r;
            if (acc >= limit_[l]) return kPrune;
        }
    }
    return kEvaluate;
}

// The footprint partly (or wholly) outside the scene at (x, y).
ExactSearch::Verdict ExactSearch::clipped(int32_t x, int32_t y, uint64_t n_in, uint64_t n_out) {
    // The SSD term is >= 0, and adding it cannot lower the sum.
    const value penalty = value_penalty(im_.penalty, n_out);
    if (test_.prunes(penalty)) return kPrune;
    if (n_in == 0) return kEvaluate;
    if (!prepare_sums()) return kStop;
    for (int l = 0; l < kBoundLevelCount; ++l) {
        const BlockGrid &g = bound_.grid(l);
        if (g.kx == 0) continue;
        const BlockSpan span = bound_.inside(l, x, y);
        if (span.p1 == span.p0 || span.q1 == span.q0) continue;
        if (!run_.charge(span.count())) return kStop;
        const uint64_t acc = bound_.numerator(l, x, y, span);
        if (test_.prunes(error_of(acc / g.denominator, n_in, im_.penalty, n_out))) return kPrune;
    }
    return kEvaluate;
}

bool ExactSearch::walk(int32_t stride, bool seeding) {
    const Problem &p = run_.problem();
    const int32_t scene_w = im_.scene.width, scene_h = im_.scene.height;
    const int32_t x_min = real_round(p.lower[0]), x_max = real_round(p.upper[0]);
    const int32_t y_min = real_round(p.lower[1]), y_max = real_round(p.upper[1]);
    // The main walk skips what cannot beat its best so far (ties keep the
    // first) or cannot tie the seed (a pose it visits: the first in walk
    // order among equal minima is never skipped).
    test_ = PruneTest{};
    test_.gt_on = !seeding && have_seed_;
    test_.gt = seed_;
    FootprintSizes sizes(im_.tmpl.width, im_.tmpl.height, p.lower[2], p.upper[2]);
    Footprint f;
    real s;
    uint32_t size_index = 0;
    while (sizes.next(&f, &s)) {
        if (seeding && size_index++ % kSeedSizeStep != 0) continue;
        fw_ = f.w;
        fh_ = f.h;
        // The levels are laid at once (the limits need their denominators);
        // the template is summed when a bound first needs it.
        if (pruning_) sum_cost_ = bound_.lay(fw_, fh_);
        sums_ready_ = false;
        fresh_ = false;
        const uint64_t area = uint64_t(fw_) * uint64_t(fh_);
        for (int32_t y = y_min; y <= y_max; y += stride) {
            const int32_t rows_in = max32(0, min32(fh_, scene_h - y) - max32(0, -y));
            if (pruning_) update_test(seeding);
            if (pruning_ && test_.any() && rows_in < fh_) {
                // The row's fewest pixels outside: as many columns inside as
                // the scene has. Below the scene they only grow with y.
                const uint64_t most_in = uint64_t(min32(fw_, scene_w)) * uint64_t(rows_in);
                if (test_.prunes(value_penalty(im_.penalty, area - most_in))) {
                    if (y > 0) break;
                    continue;
                }
            }
            for (int32_t x = x_min; x <= x_max; x += stride) {
                if (pruning_) update_test(seeding);
                if (pruning_ && test_.any()) {
                    const int32_t cols_in = max32(0, min32(fw_, scene_w - x) - max32(0, -x));
                    Verdict v;
                    if (cols_in == fw_ && rows_in == fh_) {
                        x_ = x;
                        y_ = y;
                        v = inside();
                    } else {
                        const uint64_t n_in = uint64_t(cols_in) * uint64_t(rows_in);
                        // Right of the scene the pixels outside only grow with x.
                        if (x > 0 && x > scene_w - fw_ &&
                            test_.prunes(value_penalty(im_.penalty, area - n_in)))
                            break;
                        v = clipped(x, y, n_in, area - n_in);
                    }
                    if (v == kStop) return false;
                    if (v == kPrune) continue;
                }
                if (seeding) {
                    // The objective's own formula on the template it caches:
                    // the very error the main walk's evaluation will give.
                    if (!run_.charge(area)) return false;
                    run_.count_coarse(1);
                    const value e = footprint_error(im_.scene, im_.resampled(im_.ctx, fw_, fh_),
                                                    fw_, fh_, x, y, im_.penalty)
                                        .error;
                    if (!have_seed_ || e < seed_) {
                        have_seed_ = true;
                        seed_ = e;
                    }
                    continue;
                }
                const real pose[3] = {real_from_int(x), real_from_int(y), s};
                value fx;
                if (!run_.evaluate(pose, &fx)) return false;  // stop: BUDGET or CALLBACK
            }
        }
    }
    return true;
}

void ExactSearch::search(int32_t stride) {
    const ImageView &scene = im_.scene;
    if (pruning_) {
        if (!run_.charge(uint64_t(scene.width) * uint64_t(scene.height))) return;
        if (!walk(stride * kSeedStride, true)) return;
    }
    if (!walk(stride, false)) return;
    run_.stop = EVOREG_STOP_COMPLETE;
}

}  // namespace

size_t exhaustive_scratch_bytes(int32_t scene_w, int32_t scene_h, int32_t, int32_t) {
    return BlockBound::bytes(scene_w, scene_h);
}

void exhaustive(Run &run, const MethodSettings &settings, Arena &scratch) {
    if (run.problem().images == nullptr) {
        grid_walk(run, settings);
        return;
    }
    ExactSearch search(run, *run.problem().images, scratch);
    search.search(settings.grid_stride);
}

}  // namespace evoreg
