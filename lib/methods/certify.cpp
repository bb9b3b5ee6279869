#include "certify.h"

#include "../common/footprint_sizes.h"
#include "../common/invariant.h"
#include "../objective/objective.h"
#include "../kernels/sums.h"
#include "../objective/error.h"

namespace evoreg {

namespace {

int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }
int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }

// The first position of the grid x0, x0 + stride, ... at or after v.
int32_t grid_at_or_after(int32_t x0, int32_t stride, int32_t v) {
    if (v <= x0) return x0;
    const int64_t k = (int64_t(v) - x0 + stride - 1) / stride;
    return int32_t(x0 + k * stride);
}

// Positions the whole-footprint test takes at once (its keep flags live on
// the stack).
constexpr int32_t kFilterChunk = 256;
// Rows of positions taken together, and a tile's columns.
constexpr int32_t kBand = 8;
constexpr int32_t kTile = 8;

// A finer level is tried on a size's first kLevelTrial positions that reach
// it, and kept if it skips at least one in kLevelRate of them (where the
// coarser ones fail, as on flat stretches, the finer ones mostly fail too,
// and the SSD sweep is cheaper); nor is one of more than a block in
// kBlockPixels footprint pixels used at all. Callgrind, the user group's
// flat case 177: 3.01 G instructions without either, 1.83 G with; the
// others within 0.1%.
constexpr uint32_t kLevelTrial = 256;
constexpr uint32_t kLevelRate = 2;
constexpr uint64_t kBlockPixels = 8;

// Neighbours whose SSDs are swept together: at most kSweep, at least
// kSweepLeast (fewer go one by one).
constexpr int32_t kSweep = 32;
constexpr int32_t kSweepLeast = 4;

// Rows of an SSD between the checks of its partial sum: about 256 pixels.
int32_t ssd_rows(int32_t w) { return w >= 256 ? 1 : 256 / w; }

}  // namespace

Certifier::Certifier(Run &run, const ImageProblem &images, int32_t stride)
    : run_(run), im_(images), stride_(stride < 1 ? 1 : stride), meter_(run) {
    const WalkBox b = walk_box(run.problem());
    x_min_ = b.x_min, x_max_ = b.x_max, y_min_ = b.y_min, y_max_ = b.y_max;
    s_min_ = b.s_min, s_max_ = b.s_max;
    const Footprint f = footprint_of(images.tmpl.width, images.tmpl.height, s_max_);
    cover_ = exhaustive_cover(images.scene.width, images.scene.height, x_min_, x_max_, y_min_,
                              y_max_, f.w, f.h);
}

bool Certifier::carve(Arena &arena) {
    // The bounds are of the SSD (block_bound.h): only an objective they
    // hold for prunes by them.
    pruning_ = Error::ssd_bound_holds(*im_.terms) && bound_.carve(arena, cover_.x0, cover_.y0, cover_.w, cover_.h);
    // (kZeroMeanBuilt first: a firmware without the objective drops the
    // bound's code.)
    zero_mean_ = kZeroMeanBuilt && Error::zero_mean_bound_holds(*im_.terms) &&
                 zero_bound_.carve(arena, cover_.x0, cover_.y0, cover_.w, cover_.h);
    return pruning_ || zero_mean_;
}

uint8_t *Certifier::spare(size_t *bytes) const {
    if (built_ || !(pruning_ || zero_mean_)) {
        *bytes = 0;
        return nullptr;
    }
    return kZeroMeanBuilt && zero_mean_ ? zero_bound_.spare(bytes) : bound_.spare(bytes);
}

bool Certifier::build() {
    if (built_) return true;
    if (kZeroMeanBuilt && zero_mean_) {
        for (int32_t j = 0; j < zero_bound_.height(); ++j) {
            if (!spend(2 * uint64_t(zero_bound_.width()))) return false;
            zero_bound_.build_row(im_.scene, j);
        }
        built_ = true;
        return true;
    }
    if (!pruning_) return true;
    for (int32_t j = 0; j < bound_.height(); ++j) {
        if (!spend(uint64_t(bound_.width()))) return false;
        bound_.build_row(im_.scene, j);
    }
    built_ = true;
    return true;
}

// The objective's error (error.h) from the SSD and the counts: the SSD
// objective's alone (the bounds and the SSD paths run for it only).
value Certifier::error_of(uint64_t ssd, uint64_t n_in, uint64_t n_out) const {
    return SsdError::of_counts(ssd, n_in, n_out, im_.terms->penalty);
}

bool Certifier::scale_of(int32_t fw, int32_t fh, real *s) const {
    FootprintSizes sizes(im_.tmpl.width, im_.tmpl.height, s_min_, s_max_);
    Footprint f;
    real t;
    while (sizes.next(&f, &t)) {
        if (f.w == fw && f.h == fh) {
            *s = t;
            return true;
        }
        if (f.w > fw && f.h > fh) break;
    }
    return false;
}

bool Certifier::index_of(const ExactPose &pose, WalkIndex *index) const {
    if (pose.x < x_min_ || pose.x > x_max_ || pose.y < y_min_ || pose.y > y_max_ ||
        (pose.x - x_min_) % stride_ != 0 || (pose.y - y_min_) % stride_ != 0)
        return false;
    FootprintSizes sizes(im_.tmpl.width, im_.tmpl.height, s_min_, s_max_);
    Footprint f;
    real t;
    for (uint32_t k = 0; sizes.next(&f, &t); ++k) {
        if (f.w == pose.fw && f.h == pose.fh) {
            *index = WalkIndex{k, pose.y, pose.x};
            return true;
        }
        if (f.w > pose.fw && f.h > pose.fh) break;
    }
    return false;
}

void Certifier::offer_known(const ExactPose &pose, value error) {
    WalkIndex idx;
    if (!index_of(pose, &idx)) return;
    if (have_best_ && !(error < best_e_ || (error == best_e_ && walk_before(idx, best_idx_))))
        return;
    have_best_ = true;
    best_e_ = error;
    best_idx_ = idx;
    best_pose_ = pose;
    real s;
    if (scale_of(pose.fw, pose.fh, &s)) best_pose_.s = s;
    invalidate();
}

// The least SSD a test skips for a footprint wholly inside: by bisection,
// error_of being non-decreasing in the SSD.
void Certifier::refresh(bool after, Limits *out) {
    Limits &l = *out;
    l = Limits{};
    l.valid = true;
    // The least skipped SSD, and the tests from it, need the error to be
    // non-decreasing in the SSD (error.h).
    if (!have_best_ || !Error::ssd_bound_holds(*im_.terms)) return;
    const uint64_t n = uint64_t(fw_) * uint64_t(fh_);
    uint64_t lo = 0, hi = 65025 * n;
    if (!prunes(error_of(hi, n, 0), after)) return;
    while (lo < hi) {
        const uint64_t mid = lo + (hi - lo) / 2;
        if (prunes(error_of(mid, n, 0), after))
            hi = mid;
        else
            lo = mid + 1;
    }
    l.reachable = true;
    l.least = lo;
    if (!pruning_) return;
    // The row test (the whole footprint, or its halves): skipped where the
    // distance reaches r, the least integer with r^2 >= least * weight
    // (below 2^62: weight <= 2n <= 2^22 when whole_ok()).
    if (bound_.whole_ok() && lo > 0) {
        const uint64_t target = lo * bound_.filter_weight();
        uint64_t r = isqrt64(target);
        if (r * r < target) ++r;
        if (r <= (uint64_t(1) << 30)) {
            l.whole_ok = true;
            l.r = uint32_t(r);
        }
    }
    for (int k = 0; k < kBoundLevelCount; ++k) {
        const BlockGrid &g = bound_.grid(k);
        l.limit_ok[k] = g.kx != 0 && !__builtin_mul_overflow(lo, g.denominator, &l.limit[k]);
    }
    return;
}

bool Certifier::ensure_template() {
    if (tmpl_ == nullptr) tmpl_ = im_.resampled(im_.ctx, fw_, fh_);
    return tmpl_ != nullptr;
}

bool Certifier::ensure_sums() {
    if (sums_ready_) return true;
    if (!spend(bound_.template_work(im_.tmpl))) return false;
    bound_.sum_template(im_.tmpl);
    sums_ready_ = true;
    return true;
}

// A new best (error e at (x, y) of the current size): kept, and evaluated
// through the run. False if the run refused (it stopped).
bool Certifier::offer(int32_t x, int32_t y, value e) {
    const WalkIndex idx{k_, y, x};
    if (rival_on_) {
        const ExactPose &o = rival_of_;
        const bool near = x - o.x <= 1 && o.x - x <= 1 && y - o.y <= 1 && o.y - y <= 1 &&
                          fw_ - o.fw <= 1 && o.fw - fw_ <= 1 && fh_ - o.fh <= 1 && o.fh - fh_ <= 1;
        if (!near && (!have_rival_ || e < rival_e_)) {
            have_rival_ = true;
            rival_e_ = e;
            rival_pose_ = ExactPose{x, y, fw_, fh_, s_};
            invalidate();
        }
    }
    if (have_best_ && !(e < best_e_ || (e == best_e_ && walk_before(idx, best_idx_))))
        return true;
    have_best_ = true;
    best_e_ = e;
    best_idx_ = idx;
    best_pose_ = ExactPose{x, y, fw_, fh_, s_};
    // Rivals are an incumbent's: beaten, it has none to report.
    rival_on_ = false;
    invalidate();
    const real pose[3] = {real_from_int(x), real_from_int(y), s_};
    value fx;
    // The run may resample other sizes: this one's template is asked again.
    tmpl_ = nullptr;
    if (!run_.evaluate_preferred(pose, &fx)) return false;
    EVOREG_ASSERT(fx == e);
    return true;
}

// A pose whose template the registration's cache cannot hold (a workspace
// limit streams it): its error from the run's own evaluation, which
// replaces the run's best only if lower (the run's best is never above the
// walk's).
bool Certifier::by_run(int32_t x, int32_t y) {
    const real pose[3] = {real_from_int(x), real_from_int(y), s_};
    value e;
    if (!run_.evaluate(pose, &e)) return false;
    return offer(x, y, e);
}

bool Certifier::walk() {
    if (!build()) return false;
    FootprintSizes sizes(im_.tmpl.width, im_.tmpl.height, s_min_, s_max_);
    Footprint f;
    real s;
    for (uint32_t k = 0; sizes.next(&f, &s); ++k)
        if (!size_walk(k, f.w, f.h, s)) return false;
    return true;
}

bool Certifier::size_walk(uint32_t index, int32_t fw, int32_t fh, real s) {
    k_ = index;
    fw_ = fw;
    fh_ = fh;
    s_ = s;
    tmpl_ = nullptr;
    sums_ready_ = false;
    invalidate();
    for (int k = 0; k < kBoundLevelCount; ++k) level_on_[k] = true, tried_[k] = skipped_[k] = 0;
    zero_sized_ = zero_template_ = false;
    if (kZeroMeanBuilt && zero_mean_) {
        zero_sized_ = zero_bound_.lay(fw, fh);
        // As the SSD's levels: a finer one of more than a block in
        // kBlockPixels pixels is off.
        for (int k = 0; k < kZeroMeanLevels; ++k)
            level_on_[k] = zero_bound_.blocks(k) != 0 &&
                           (k == 0 || uint64_t(zero_bound_.blocks(k)) * kBlockPixels <= uint64_t(fw) * uint64_t(fh));
    }
    if (pruning_) {
        bound_.lay(fw, fh);
        // A finer level of more than one block in kBlockPixels pixels costs
        // about what the SSD it could save does.
        for (int k = 1; k < kBoundLevelCount; ++k) {
            const BlockGrid &g = bound_.grid(k);
            level_on_[k] = uint64_t(g.kx) * uint64_t(g.ky) * kBlockPixels <= uint64_t(fw) * uint64_t(fh);
        }
    }
    const int32_t scene_w = im_.scene.width, scene_h = im_.scene.height;
    const uint64_t area = uint64_t(fw) * uint64_t(fh);
    const int32_t inside_hi = scene_w - fw;  // wholly inside: x in [0, inside_hi]
    // Rows whose footprints lie wholly inside the scene vertically, taken
    // kBand at a time (tiles of positions); the others one by one.
    const int32_t yi0 = grid_at_or_after(y_min_, stride_, 0), yi1 = min32(y_max_, scene_h - fh);
    const int32_t xa = grid_at_or_after(x_min_, stride_, 0), xb = min32(x_max_, inside_hi);
    for (int32_t y = y_min_; y <= y_max_;) {
        if (y >= yi0 && y <= yi1 && inside_hi >= 0) {
            // The band's last row on the grid.
            const int32_t ye = y + (min32(yi1, y + (kBand - 1) * stride_) - y) / stride_ * stride_;
            for (int32_t r = y; r <= ye; r += stride_)
                if (!row_outside(r, fh, true)) return false;
            if (xa <= xb && !band_inside(y, ye, xa, xb)) return false;
            for (int32_t r = y; r <= ye; r += stride_)
                if (!row_outside(r, fh, false)) return false;
            y = ye + stride_;
            continue;
        }
        const int32_t rows_in = max32(0, min32(fh, scene_h - y) - max32(0, -y));
        if (rows_in < fh) {
            // The row's fewest pixels outside: as many columns inside as
            // the scene has. Below the scene they only grow with y.
            const uint64_t most_in = uint64_t(min32(fw, scene_w)) * uint64_t(rows_in);
            if (prunes(Error::least_error(area - most_in, *im_.terms), false)) {
                if (y > 0) break;
                y += stride_;
                continue;
            }
        }
        if (!row_outside(y, rows_in, true) || !row_outside(y, rows_in, false)) return false;
        y += stride_;
    }
    return true;
}

// The positions of row y whose footprints are not wholly inside the scene:
// left of the wholly inside ones (`left`), or the rest (all of the row if
// none is inside).
bool Certifier::row_outside(int32_t y, int32_t rows_in, bool left) {
    const int32_t scene_w = im_.scene.width;
    const int32_t inside_hi = scene_w - fw_;
    const uint64_t area = uint64_t(fw_) * uint64_t(fh_);
    const bool some_inside = rows_in == fh_ && inside_hi >= 0 &&
                             grid_at_or_after(x_min_, stride_, 0) <= min32(x_max_, inside_hi);
    if (left) {
        if (!some_inside) return true;
        for (int32_t x = x_min_; x < 0 && x <= x_max_; x += stride_)
            if (!clipped(x, y)) return false;
        return true;
    }
    int32_t x = some_inside ? grid_at_or_after(x_min_, stride_, inside_hi + 1) : x_min_;
    for (; x <= x_max_; x += stride_) {
        // Right of the scene the pixels outside only grow with x.
        if (x > 0 && x > inside_hi) {
            const int32_t cols_in = max32(0, min32(fw_, scene_w - x));
            const uint64_t n_in = uint64_t(cols_in) * uint64_t(rows_in);
            if (prunes(Error::least_error(area - n_in, *im_.terms), false)) break;
        }
        if (!clipped(x, y)) return false;
    }
    return true;
}

// Rows ya..yb (every stride-th), positions xa..xb wholly inside: at stride
// 1 with a best to beat, tiles of kTile positions a side are tried whole
// first, then each row's positions through the whole-footprint test.
bool Certifier::band_inside(int32_t ya, int32_t yb, int32_t xa, int32_t xb) {
    if (!pruning_ || !have_best_ || stride_ != 1) {
        for (int32_t y = ya; y <= yb; y += stride_)
            if (!row_inside(y, xa, xb)) return false;
        return true;
    }
    for (int32_t x0 = xa; x0 <= xb; x0 += kFilterChunk) {
        const int32_t count = min32(kFilterChunk, xb - x0 + 1);
        // The weaker test unless the band's first position follows the best.
        const Limits &l = limits(after_best(x0, ya));
        if (l.reachable && l.least == 0) continue;  // every error is skipped
        if (!l.reachable || !l.whole_ok) {
            for (int32_t y = ya; y <= yb; ++y)
                if (!row_inside(y, x0, x0 + count - 1)) return false;
            continue;
        }
        if (!ensure_sums()) return false;
        const uint32_t r = l.r;
        // The tiles, then the runs of tiles not skipped, row by row.
        constexpr int32_t kTiles = kFilterChunk / kTile;
        bool skipped[kTiles];
        const int32_t tiles = (count + kTile - 1) / kTile;
        const bool tiled = bound_.tile_ok(kTile - 1, yb - ya);
        if (tiled && !spend(2 * uint64_t(tiles))) return false;
        for (int32_t t = 0; t < tiles; ++t)
            skipped[t] = tiled && bound_.tile_skipped(x0 + t * kTile,
                                                      min32(x0 + (t + 1) * kTile, x0 + count) - 1,
                                                      ya, yb, r);
        for (int32_t y = ya; y <= yb; ++y)
            for (int32_t t = 0; t < tiles;) {
                if (skipped[t]) {
                    ++t;
                    continue;
                }
                int32_t e = t + 1;
                while (e < tiles && !skipped[e]) ++e;
                const int32_t run0 = x0 + t * kTile, run1 = min32(x0 + e * kTile, x0 + count);
                if (!filtered_run(y, run0, run1 - run0, r)) return false;
                t = e;
            }
    }
    return true;
}

// Positions x0 .. x0 + count - 1 of row y (count <= kFilterChunk, stride
// 1) through the whole-footprint test with r (no tighter than the present
// limits'), the ones it keeps through the levels and the SSD.
bool Certifier::filtered_run(int32_t y, int32_t x0, int32_t count, uint32_t r) {
    if (!spend(uint64_t(count))) return false;
    uint8_t keep[kFilterChunk + 8];
    bound_.row_filter(x0, y, count, r, keep);
    for (int32_t k = count; k < count + 8; ++k) keep[k] = 0;
    // The levels with the limits of the run's first position: the weaker if
    // the best lies within the run (a new best found later only tightens
    // them: looser ones stay sound). What they leave is marked 2.
    const Limits &l = limits(after_best(x0, y));
    bool any = false;
    for (int32_t k8 = 0; k8 < count; k8 += 8) {
        uint64_t word;
        __builtin_memcpy(&word, keep + k8, 8);
        if (word == 0) continue;
        for (int32_t k = k8; k < k8 + 8 && k < count; ++k) {
            if (!keep[k]) continue;
            if (l.reachable) {
                const Verdict v = cascade(x0 + k, y, l);
                if (v == Verdict::kStop) return false;
                if (v == Verdict::kSkip) {
                    keep[k] = 0;
                    continue;
                }
            }
            keep[k] = 2;
            any = true;
        }
    }
    if (!any) return true;
    // Then the SSDs, runs of neighbours swept together.
    for (int32_t k = 0; k < count;) {
        if (keep[k] != 2) {
            ++k;
            continue;
        }
        int32_t e = k + 1;
        while (e < count && e - k < kSweep && keep[e] == 2) ++e;
        if (e - k >= kSweepLeast) {
            if (!sweep_inside(x0 + k, e - k, y)) return false;
        } else {
            for (int32_t i = k; i < e; ++i)
                if (!ssd_inside(x0 + i, y)) return false;
        }
        k = e;
    }
    return true;
}

// The SSDs of count <= kSweep neighbours of row y (footprints wholly
// inside), row chunk by row chunk for all at once (ssd_sweep()), each
// dropped once its partial sum reaches the least skipped SSD of the run's
// first position (the weaker limit if the best lies within it).
bool Certifier::sweep_inside(int32_t x0, int32_t count, int32_t y) {
    if (!ensure_template()) {
        for (int32_t k = 0; k < count; ++k)
            if (!by_run(x0 + k, y)) return false;
        return true;
    }
    const Limits &l = limits(after_best(x0, y));
    const bool bounded = have_best_ && l.reachable;
    const uint64_t least = l.least;
    if (bounded && least == 0) return true;
    const uint64_t n = uint64_t(fw_) * uint64_t(fh_);
    uint64_t partial[kSweep] = {};
    uint32_t acc[kSweep];
    uint32_t alive = count >= 32 ? 0xFFFFFFFFu : (1u << count) - 1u;
    static_assert(kSweep <= 32, "one bit a position");
    // About 256 pixels a position between the checks, within the sweep's
    // 32-bit sums.
    int32_t chunk = fw_ >= 256 ? 1 : 256 / fw_;
    if (uint64_t(chunk) * uint64_t(fw_) > kMaxSweepArea) chunk = int32_t(kMaxSweepArea / uint64_t(fw_));
    const uint8_t *t = tmpl_;
    for (int32_t j = 0; j < fh_ && alive != 0; j += chunk) {
        const int32_t rows = min32(chunk, fh_ - j);
        const int32_t a = __builtin_ctz(alive), b = 31 - __builtin_clz(alive);
        if (!spend(uint64_t(rows) * uint64_t(fw_) * uint64_t(b - a + 1))) return false;
        ssd_sweep(im_.scene.row(y + j) + x0 + a, im_.scene.stride, t + size_t(j) * size_t(fw_), fw_,
                  rows, b - a + 1, acc);
        for (int32_t k = a; k <= b; ++k) {
            if (!(alive >> k & 1u)) continue;
            partial[k] += acc[k - a];
            if (bounded && partial[k] >= least) alive &= ~(1u << k);
        }
    }
    for (int32_t k = 0; k < count; ++k) {
        if (!(alive >> k & 1u)) continue;
        run_.count_coarse(1);
        if (!offer(x0 + k, y, error_of(partial[k], n, 0))) return false;
    }
    return true;
}

// Positions xa, xa + stride, ..., up to xb of row y, each footprint wholly
// inside the scene.
bool Certifier::row_inside(int32_t y, int32_t xa, int32_t xb) {
    if (!pruning_ || !have_best_) {
        for (int32_t x = xa; x <= xb; x += stride_)
            if (!position_inside(x, y)) return false;
        return true;
    }
    for (int32_t x0 = xa; x0 <= xb;) {
        const int32_t count = min32(kFilterChunk, xb - x0 + 1);
        // Before the best in walk order the weaker test (ties may win).
        const Limits &l = limits(after_best(x0, y));
        if (l.reachable && l.least == 0) {  // every error is skipped
            x0 = grid_at_or_after(xa, stride_, x0 + count);
            continue;
        }
        if (l.reachable && l.whole_ok && stride_ == 1) {
            if (!ensure_sums()) return false;
            if (!filtered_run(y, x0, count, l.r)) return false;
        } else if (l.reachable && l.whole_ok) {
            if (!ensure_sums()) return false;
            if (!spend(uint64_t(count))) return false;
            uint8_t keep[kFilterChunk];
            bound_.row_filter(x0, y, count, l.r, keep);
            for (int32_t k = 0; k < count; k += stride_)
                if (keep[k] && !position_inside(x0 + k, y)) return false;
        } else {
            for (int32_t k = 0; k < count; k += stride_)
                if (!position_inside(x0 + k, y)) return false;
        }
        x0 = grid_at_or_after(xa, stride_, x0 + count);
    }
    return true;
}

// One position wholly inside, through the levels and the SSD (or the
// zero-mean objective's levels and its error).
bool Certifier::position_inside(int32_t x, int32_t y) {
    if (kZeroMeanBuilt && have_best_ && zero_sized_) {
        const Verdict v = zero_mean_cascade(x, y);
        if (v == Verdict::kStop) return false;
        if (v == Verdict::kSkip) return true;
    }
    if (have_best_ && pruning_) {
        const Limits &l = limits(after_best(x, y));
        if (l.reachable) {
            if (l.least == 0) return true;
            if (!ensure_sums()) return false;
            const Verdict v = cascade(x, y, l);
            if (v == Verdict::kStop) return false;
            if (v == Verdict::kSkip) return true;
        }
    }
    return ssd_inside(x, y);
}

// The levels, each until it proves the position skipped.
Certifier::Verdict Certifier::cascade(int32_t x, int32_t y, const Limits &l) {
    for (int k = 0; k < kBoundLevelCount; ++k) {
        if (!l.limit_ok[k] || !level_on_[k]) continue;
        const BlockGrid &g = bound_.grid(k);
        // A finer level that seldom skips what the coarser ones left costs
        // more than the SSDs it saves: off for the rest of the size.
        if (k > 0 && ++tried_[k] == kLevelTrial) {
            if (skipped_[k] * kLevelRate < kLevelTrial) {
                level_on_[k] = false;
                continue;
            }
        }
        uint64_t whole;
        if (k == 0 && bound_.small_numerator(k, x, y, &whole)) {
            if (!spend(uint64_t(g.kx) * uint64_t(g.ky))) return Verdict::kStop;
            if (whole >= l.limit[k]) return Verdict::kSkip;
            continue;
        }
        BlockBound::Rows rows;
        bound_.begin(k, x, y, BlockSpan{0, g.kx, 0, g.ky}, &rows);
        uint64_t acc = 0;
        for (int32_t q = 0; q < g.ky; ++q) {
            if (!spend(uint64_t(g.kx))) return Verdict::kStop;
            acc = block_bound_detail::saturating_add(acc, bound_.next_row(&rows));
            if (acc >= l.limit[k]) {
                ++skipped_[k];
                return Verdict::kSkip;
            }
        }
    }
    return Verdict::kKeep;
}

static_assert(kZeroMeanLevels <= kBoundLevelCount, "the levels' switches and counts are shared");

// The zero-mean bound's levels at a footprint wholly inside (its size
// laid), each until one proves the position skipped.
Certifier::Verdict Certifier::zero_mean_cascade(int32_t x, int32_t y) {
    if (!zero_template_) {
        if (!ensure_template()) return Verdict::kKeep;
        if (!spend(zero_bound_.template_work())) return Verdict::kStop;
        zero_bound_.set_template(tmpl_);
        zero_template_ = true;
    }
    // A flat side has the error `scale` exactly (error.h).
    const value flat = im_.terms->scale;
    if (zero_bound_.tt() == 0) return prunes(flat, after_best(x, y)) ? Verdict::kSkip : Verdict::kKeep;
    if (!theta_valid_) {
        theta_ = ZeroMeanError::correlation_limit(prune_threshold(), *im_.terms);
        theta_valid_ = true;
    }
    if (!spend(8)) return Verdict::kStop;
    const uint64_t aa = zero_bound_.centred_scene(x, y);
    if (aa == 0) return prunes(flat, after_best(x, y)) ? Verdict::kSkip : Verdict::kKeep;
    if (theta_ == 0) return Verdict::kKeep;
    for (int k = 0; k < kZeroMeanLevels; ++k) {
        if (!level_on_[k]) continue;
        // As the SSD's: a finer level that seldom skips what the coarser
        // one left is off for the rest of the size.
        if (k > 0 && ++tried_[k] == kLevelTrial && skipped_[k] * kLevelRate < kLevelTrial) {
            level_on_[k] = false;
            continue;
        }
        if (!spend(uint64_t(zero_bound_.blocks(k)))) return Verdict::kStop;
        if (zero_bound_.below(k, x, y, aa, theta_)) {
            ++skipped_[k];
            return Verdict::kSkip;
        }
    }
    return Verdict::kKeep;
}

// The SSD of a footprint wholly inside, row chunk by row chunk, stopping
// once its partial sum reaches the least skipped SSD.
bool Certifier::ssd_inside(int32_t x, int32_t y) {
    // The zero-mean objective's sums, and a mask's: the general path's
    // kernel.
    if (Error::moments(*im_.terms) || im_.terms->masked()) return clipped(x, y);
    const uint64_t n = uint64_t(fw_) * uint64_t(fh_);
    bool bounded = false;
    uint64_t least = 0;
    if (have_best_) {
        const Limits &l = limits(after_best(x, y));
        bounded = l.reachable;
        least = l.least;
        if (bounded && least == 0) return true;
    }
    if (!ensure_template()) return by_run(x, y);
    const int32_t chunk = ssd_rows(fw_);
    uint64_t sum = 0;
    for (int32_t j = 0; j < fh_; j += chunk) {
        const int32_t rows = min32(chunk, fh_ - j);
        if (!spend(uint64_t(rows) * uint64_t(fw_))) return false;
        sum += ssd(im_.scene.row(y + j) + x, im_.scene.stride, tmpl_ + size_t(j) * size_t(fw_),
                   size_t(fw_), fw_, rows);
        if (bounded && sum >= least) return true;
    }
    run_.count_coarse(1);
    return offer(x, y, error_of(sum, n, 0));
}

// A footprint partly (or wholly) outside the scene at (x, y).
bool Certifier::clipped(int32_t x, int32_t y) {
    const Clip c = clip(im_.scene.width, im_.scene.height, fw_, fh_, x, y);
    const bool after = after_best(x, y);
    // No sums inside lower the error below the counts' least (error.h).
    if (prunes(Error::least_error(c.n_out, *im_.terms), after)) return true;
    if (c.n_in != 0 && have_best_ && pruning_) {
        if (!ensure_sums()) return false;
        for (int k = 0; k < kBoundLevelCount; ++k) {
            const BlockGrid &g = bound_.grid(k);
            if (g.kx == 0) continue;
            const BlockSpan span = bound_.inside(k, x, y);
            if (span.p1 == span.p0 || span.q1 == span.q0) continue;
            if (!spend(span.count())) return false;
            const uint64_t acc = bound_.numerator(k, x, y, span);
            if (prunes(error_of(acc / g.denominator, c.n_in, c.n_out), after)) return true;
        }
    }
    if (im_.terms->masked()) {
        // Its counts are the mask's (so no count-based prune above:
        // least_error() is 0).
        if (!ensure_template()) return by_run(x, y);
        if (!spend(uint64_t(fw_) * uint64_t(fh_))) return false;
        run_.count_coarse(1);
        return offer(x, y, Error::error(footprint_sums(im_.scene, tmpl_, fw_, fh_, x, y, Error::moments(*im_.terms), true),
                                        *im_.terms));
    }
    FootprintSums s = sums_of(c);
    if (c.n_in != 0) {
        if (!ensure_template()) return by_run(x, y);
        if (!spend(c.n_in)) return false;
        add_sums(s, im_.scene.row(y + c.j0) + (x + c.i0), im_.scene.stride,
                 tmpl_ + size_t(c.j0) * size_t(fw_) + size_t(c.i0), size_t(fw_), c.i1 - c.i0,
                 c.j1 - c.j0, Error::moments(*im_.terms));
    }
    run_.count_coarse(1);
    return offer(x, y, Error::error(s, *im_.terms));
}

CertifyResult certify(Run &run, const ImageProblem &images, Arena &scratch,
                      const ExactPose &incumbent, value error, const CertifyOptions &options) {
    Certifier c(run, images, options.stride);
    c.carve(scratch);
    c.set_unit_limit(options.unit_limit);
    c.offer_known(incumbent, error);
    WalkIndex start{0, 0, 0};
    const bool known = c.index_of(incumbent, &start);
    if (known && options.rival_floor > error) c.track_rival(incumbent, options.rival_floor);
    const bool done = c.walk();
    CertifyResult r = {};
    r.best = c.have_best() ? c.best() : incumbent;
    r.error = c.have_best() ? c.best_error() : error;
    r.units = c.units();
    r.rival_error = options.rival_floor;
    r.rival = incumbent;
    if (!done) {
        r.outcome = Certificate::kStopped;
        return r;
    }
    const WalkIndex b = c.best_index();
    const bool same = known && b.size == start.size && b.x == start.x && b.y == start.y;
    r.outcome = same ? Certificate::kCertified : Certificate::kImproved;
    if (same && c.rival_tracked()) {
        r.rival_checked = true;
        r.rival_below_floor = c.have_rival();
        if (r.rival_below_floor) {
            r.rival_error = c.rival_error();
            r.rival = c.rival();
        }
    }
    return r;
}

}  // namespace evoreg
