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
    run.finish(EVOREG_STOP_COMPLETE);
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

// The seeding pass's share of the walk: every 4th position (of the walk's
// own) in x and y at every 2nd size; then every position and size within
// one sparse step of its best. Paper case (block_bound.h), astronaut:
//   no seed                     186,545 full evaluations   0.68 s
//   every 4th, every 2nd size        29                     0.155 s
//   every 4th, every size            52                     0.195 s
//   every 2nd, every 2nd size        29                     0.32 s
//   every 8th, every 2nd size       157                     0.166 s
constexpr int32_t kSeedStride = 4;
constexpr uint32_t kSeedSizeStep = 2;

// One walk: every `stride`-th x in [x0, x1] and y in [y0, y1] (from x0, y0)
// at every `size_step`-th footprint size with index in [s0, s1].
struct Pass {
    int32_t x0, x1, y0, y1, stride;
    uint32_t s0, s1, size_step;
    bool seeding;  // evaluate privately, pruning against the seed
};

class ExactSearch {
public:
    ExactSearch(Run &run, const ImageProblem &images, Arena &scratch)
        : run_(run), im_(images), cover_(cover_of(run.problem(), images)),
          pruning_(bound_.carve(scratch, cover_.x0, cover_.y0, cover_.w, cover_.h)) {}

    // Seeds (with pruning), then walks; sets run.stop.
    void search(int32_t stride);

private:
    enum Verdict { kEvaluate, kPrune, kStop };

    // False if the run stopped.
    bool walk(const Pass &pass);
    Verdict inside(bool prepaid);
    bool prepay(int32_t positions, bool *prepaid);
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

    static Cover cover_of(const Problem &p, const ImageProblem &im) {
        const Footprint f = footprint_of(im.tmpl.width, im.tmpl.height, p.upper[2]);
        return exhaustive_cover(im.scene.width, im.scene.height, real_round(p.lower[0]),
                                real_round(p.upper[0]), real_round(p.lower[1]),
                                real_round(p.upper[1]), f.w, f.h);
    }

    Run &run_;
    const ImageProblem &im_;
    const Cover cover_;
    BlockBound bound_;
    const bool pruning_;
    int32_t fw_ = 0, fh_ = 0;
    int32_t x_ = 0, y_ = 0;
    bool sums_ready_ = false;
    int first_level_ = -1;   // the first level used at this size, -1: none
    uint64_t sum_cost_ = 0;  // template pixels the block sums read
    PruneTest test_;
    // The seeding passes' best error, an error of a pose the main walk
    // visits, and that pose (x, y, size index).
    bool have_seed_ = false;
    value seed_ = value(0);
    int32_t seed_x_ = 0, seed_y_ = 0;
    uint32_t seed_size_ = 0;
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

// The footprint wholly inside the scene at (x_, y_). `prepaid`: the first
// block row of the first level was charged with the row of positions.
ExactSearch::Verdict ExactSearch::inside(bool prepaid) {
    if (!fresh_) refresh_limits();
    if (!prepaid) {
        if (!reachable_) return kEvaluate;
        if (least_ == 0) return kPrune;  // every error is pruned
        if (!prepare_sums()) return kStop;
    }
    for (int l = 0; l < kBoundLevelCount; ++l) {
        const BlockGrid &g = bound_.grid(l);
        if (g.kx == 0 || !limit_ok_[l]) continue;
        BlockBound::Rows rows;
        bound_.begin(l, x_, y_, BlockSpan{0, g.kx, 0, g.ky}, &rows);
        uint64_t acc = 0;
        for (int32_t q = 0; q < g.ky; ++q) {
            if (!(prepaid && l == first_level_ && q == 0) && !run_.charge(uint64_t(g.kx)))
                return kStop;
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

// Charges, for a row of `positions` positions wholly inside, the first block
// row of the first level at each: one call instead of one per position.
// The limits only tighten along the row, so each will read that block row.
bool ExactSearch::prepay(int32_t positions, bool *prepaid) {
    *prepaid = false;
    if (positions <= 0 || first_level_ < 0 || !test_.any()) return true;
    if (!fresh_) refresh_limits();
    if (!reachable_ || least_ == 0 || !limit_ok_[first_level_]) return true;
    if (!prepare_sums()) return false;
    const uint64_t blocks = uint64_t(bound_.grid(first_level_).kx);
    if (!run_.charge(uint64_t(positions) * blocks)) return false;
    *prepaid = true;
    return true;
}

bool ExactSearch::walk(const Pass &pass) {
    const int32_t scene_w = im_.scene.width, scene_h = im_.scene.height;
    const int32_t x_min = pass.x0, x_max = pass.x1, y_min = pass.y0, y_max = pass.y1;
    const int32_t stride = pass.stride;
    const bool seeding = pass.seeding;
    // The main walk skips what cannot beat its best so far (ties keep the
    // first) or cannot tie the seed (a pose it visits: the first in walk
    // order among equal minima is never skipped). The test changes only
    // when something is evaluated.
    test_ = PruneTest{};
    test_.gt_on = !seeding && have_seed_;
    test_.gt = seed_;
    update_test(seeding);
    const Problem &p = run_.problem();
    FootprintSizes sizes(im_.tmpl.width, im_.tmpl.height, p.lower[2], p.upper[2]);
    Footprint f;
    real s;
    for (uint32_t size = 0; sizes.next(&f, &s) && size <= pass.s1; ++size) {
        if (size < pass.s0 || (size - pass.s0) % pass.size_step != 0) continue;
        fw_ = f.w;
        fh_ = f.h;
        // The levels are laid at once (the limits need their denominators);
        // the template is summed when a bound first needs it.
        first_level_ = -1;
        if (pruning_) {
            sum_cost_ = bound_.lay(fw_, fh_);
            for (int l = kBoundLevelCount - 1; l >= 0; --l)
                if (bound_.grid(l).kx != 0) first_level_ = l;
        }
        sums_ready_ = false;
        fresh_ = false;
        const uint64_t area = uint64_t(fw_) * uint64_t(fh_);
        // Wholly inside: x in [0, scene_w - fw] and y in [0, scene_h - fh].
        const int32_t inside_hi = scene_w - fw_;
        for (int32_t y = y_min; y <= y_max; y += stride) {
            const int32_t rows_in = max32(0, min32(fh_, scene_h - y) - max32(0, -y));
            const bool pruning = pruning_ && test_.any();
            if (pruning && rows_in < fh_) {
                // The row's fewest pixels outside: as many columns inside as
                // the scene has. Below the scene they only grow with y.
                const uint64_t most_in = uint64_t(min32(fw_, scene_w)) * uint64_t(rows_in);
                if (test_.prunes(value_penalty(im_.penalty, area - most_in))) {
                    if (y > 0) break;
                    continue;
                }
            }
            bool prepaid = false;
            if (pruning && rows_in == fh_) {
                const int32_t lo = max32(x_min, 0), hi = min32(x_max, inside_hi);
                const int32_t first = x_min + (lo - x_min + stride - 1) / stride * stride;
                if (!prepay(hi < first ? 0 : (hi - first) / stride + 1, &prepaid)) return false;
            }
            for (int32_t x = x_min; x <= x_max; x += stride) {
                if (pruning_ && test_.any()) {
                    Verdict v;
                    if (rows_in == fh_ && x >= 0 && x <= inside_hi) {
                        x_ = x;
                        y_ = y;
                        v = inside(prepaid);
                    } else {
                        const int32_t cols_in = max32(0, min32(fw_, scene_w - x) - max32(0, -x));
                        const uint64_t n_in = uint64_t(cols_in) * uint64_t(rows_in);
                        // Right of the scene the pixels outside only grow with x.
                        if (x > 0 && x > inside_hi &&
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
                        seed_x_ = x, seed_y_ = y, seed_size_ = size;
                    }
                } else {
                    const real pose[3] = {real_from_int(x), real_from_int(y), s};
                    value fx;
                    if (!run_.evaluate(pose, &fx)) return false;  // the run has set stop
                }
                update_test(seeding);
            }
        }
    }
    return true;
}

void ExactSearch::search(int32_t stride) {
    const Problem &p = run_.problem();
    const int32_t x_min = real_round(p.lower[0]), x_max = real_round(p.upper[0]);
    const int32_t y_min = real_round(p.lower[1]), y_max = real_round(p.upper[1]);
    if (pruning_) {
        // The integral image row by row, each charged before it is built.
        for (int32_t j = 0; j < bound_.height(); ++j) {
            if (!run_.charge(uint64_t(bound_.width()))) return;
            bound_.build_row(im_.scene, j);
        }
        // The seed: a sparse walk, then every position and size between the
        // sparse walk's neighbours of its best.
        const int32_t sparse = stride * kSeedStride;
        if (!walk(Pass{x_min, x_max, y_min, y_max, sparse, 0, UINT32_MAX, kSeedSizeStep, true}))
            return;
        if (have_seed_) {
            const int32_t r = sparse - stride;
            const uint32_t k = seed_size_;
            const Pass near = {max32(x_min, seed_x_ - r), min32(x_max, seed_x_ + r),
                               max32(y_min, seed_y_ - r), min32(y_max, seed_y_ + r), stride,
                               k < kSeedSizeStep ? 0 : k - kSeedSizeStep, k + kSeedSizeStep, 1,
                               true};
            if (!walk(near)) return;
        }
    }
    if (!walk(Pass{x_min, x_max, y_min, y_max, stride, 0, UINT32_MAX, 1, false})) return;
    run_.finish(EVOREG_STOP_COMPLETE);
}

}  // namespace

// The constant of exhaustive.h's formula (and of EVOREG_EXHAUSTIVE_BYTES).
static_assert(round_up(kBoundTemplateSums * sizeof(uint32_t)) == 1040,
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
    ExactSearch search(run, *run.problem().images, scratch);
    search.search(settings.grid_stride);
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
