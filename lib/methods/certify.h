// The engine of the exact exhaustive and of certify() (exhaustive.h): a
// walk over every footprint size and position that proves, with the lower
// bounds of block_bound.h, which poses cannot beat the best known one, and
// evaluates the others exactly.
//
// Order and ties. The walk order is the exhaustive's: footprint size
// ascending (FootprintSizes), then y, then x, every stride-th position from
// the bounds' lower ends. The best is the least (error, walk index): a pose
// replaces it if its error is lower, or equal and it comes earlier in the
// walk. A pose is skipped when a lower bound L of its error shows it cannot:
// L > the best error, or L >= it and the pose comes after the best. While a
// rival is tracked (track_rival()) the threshold is the rival's instead,
// when higher: every pose below it is evaluated.
//
// Bounds (the build's own arithmetic, never above the error evaluate()
// computes): the error is value_ratio(SSD, n_in) + value_penalty(c, n_out),
// non-decreasing in the SSD for fixed n_in, n_out, so for a footprint
// wholly inside the scene the least SSD T that a test skips is found once
// per size and best by bisection, and every integer bound of the SSD is
// compared with T. For positions wholly inside, kBand rows at a time: large
// footprints first by tiles of kTile x kBand positions (their sums' core
// and union), then each row's positions at once by the footprint's two
// halves (block_bound.h's row test), then each level block row by block row
// (the first in straight-line code), stopping as soon as one suffices, then
// the SSD itself row by row (partial sums are lower bounds too). Partly
// outside: the penalty alone (whole rows at once, and the rest of a row once
// the footprint leaves the scene's right side), then the blocks wholly
// inside, then the SSD. Limits taken for a row's first position are kept
// along it while positions are only skipped: a new best only lowers them.
// The zero-mean objective (no mask): for a footprint wholly inside, the
// scene's centred sum aa from two integral images, then zero_mean_bound.h's
// levels (2x2, 4x4, 8x8 blocks), each until one shows the correlation below
// the limit under which the error as computed passes the threshold
// (ZeroMeanError::correlation_limit(), once per threshold; a strict margin,
// so that no tie is skipped); then the error. Partly outside: the penalty
// alone, then the error. Charged: aa 8 units, a level one per block, the
// template's block terms the pixels they read.
//
// Evaluations are private (the objective's formula on the template the
// registration caches: bit for bit what evaluate() gives) and charged to
// the run as pre-processing work; each pose that becomes the best is also
// evaluated through the run (Run::evaluate_preferred()), so that the run's
// best follows the walk's. A footprint the cache cannot hold (a workspace
// limit) is evaluated through the run instead.
//
// Cost, charged before the work through a meter that buys kMeterChunk units
// at a time (so a run is charged at most kMeterChunk - 1 units for work it
// did not do): the integral image, its area; a size's template sums, the
// template pixels and taps they weigh, when first needed (counted first);
// the row test one unit a position,
// a tile two; a level one unit per block it reads; an SSD its pixels. A
// refused charge (pixel budget, the evaluation budget's allowance, or the
// callback) ends the walk with the run's stop reason.
#ifndef EVOREG_CERTIFY_H
#define EVOREG_CERTIFY_H

#include <stdint.h>

#include "../objective/block_bound.h"
#include "../objective/zero_mean_bound.h"
#include "charge_meter.h"
#include "exhaustive.h"
#include "../common/numeric.h"
#include "../optim/optimiser.h"
#include "../common/workspace.h"

namespace evoreg {

// A pose's place in the walk: footprint size index, then y, then x.
struct WalkIndex {
    uint32_t size;
    int32_t y, x;
};
inline bool walk_before(const WalkIndex &a, const WalkIndex &b) {
    if (a.size != b.size) return a.size < b.size;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
}

class Certifier {
public:
    // The run's box (x, y bounds, scale limits), every stride-th position.
    Certifier(Run &run, const ImageProblem &images, int32_t stride);

    // Takes the integral image and sums from the arena (exhaustive_scratch_bytes()
    // of the cover); without them the walk still proves its answer, by
    // evaluating every position the penalty does not exclude.
    bool carve(Arena &arena);
    bool has_bounds() const { return pruning_ || zero_mean_; }
    // The integral image's bytes, free for other work until build().
    uint8_t *spare(size_t *bytes) const;
    // The integral image, charged row by row; false if the run stopped.
    bool build();

    // The walk index of a pose of the walk: false if (fw, fh) is no size
    // between the scale limits or (x, y) is not one of its positions.
    bool index_of(const ExactPose &pose, WalkIndex *index) const;
    // The walk's scale for footprint (fw, fh): false if none.
    bool scale_of(int32_t fw, int32_t fh, real *s) const;

    // A known pose of the walk and its exact error, as the best so far
    // (not evaluated again); ignored unless it beats the best.
    void offer_known(const ExactPose &pose, value error);

    // Walks every size and position; false if the run stopped (or the
    // meter's limit was reached).
    bool walk();

    // Tracks the best rival of `incumbent` (a pose of the walk): the least
    // error of the poses more than 1 px or 1 footprint px from it, exactly
    // if below `floor`; while the best stays the incumbent, every pose with
    // an error below min(floor, the best rival so far) is evaluated. Once
    // something beats the incumbent, rivals are no longer tracked.
    void track_rival(const ExactPose &incumbent, value floor) {
        rival_on_ = true;
        rival_floor_ = floor;
        rival_of_ = incumbent;
        invalidate();
    }
    bool rival_tracked() const { return rival_on_; }
    bool have_rival() const { return have_rival_ && rival_e_ < rival_floor_; }
    value rival_error() const { return rival_e_; }
    const ExactPose &rival() const { return rival_pose_; }

    // Stops the walk once its meter has bought `units` (0: no limit).
    void set_unit_limit(uint64_t units) { meter_.set_limit(units); }
    bool limit_reached() const { return meter_.limit_reached(); }

    bool have_best() const { return have_best_; }
    const ExactPose &best() const { return best_pose_; }
    value best_error() const { return best_e_; }
    WalkIndex best_index() const { return best_idx_; }

    // Bought units so far.
    uint64_t units() const { return meter_.bought(); }

private:
    struct Limits {
        bool valid = false;
        bool reachable = false;  // some SSD is skipped
        uint64_t least = 0;      // the least SSD skipped
        bool whole_ok = false;   // the whole-footprint test applies, with r
        uint32_t r = 0;
        uint64_t limit[kBoundLevelCount] = {};
        bool limit_ok[kBoundLevelCount] = {};
    };

    // Charges units of work before it is done: false if refused.
    bool spend(uint64_t units) { return meter_.spend(units); }
    bool prunes(value bound, bool after) const {
        if (!have_best_) return false;
        // Tracking rivals, everything below their threshold is evaluated.
        const value t = prune_threshold();
        if (t > best_e_) return bound >= t;
        return bound > best_e_ || (after && bound >= best_e_);
    }
    value error_of(uint64_t ssd, uint64_t n_in, uint64_t n_out) const;
    const Limits &limits(bool after) {
        Limits &l = after ? ge_ : gt_;
        if (!l.valid) refresh(after, &l);
        return l;
    }
    void refresh(bool after, Limits *l);
    enum class Verdict { kSkip, kKeep, kStop };
    bool ensure_template();
    bool ensure_sums();
    bool size_walk(uint32_t index, int32_t fw, int32_t fh, real s);
    bool row_inside(int32_t y, int32_t xa, int32_t xb);
    bool band_inside(int32_t ya, int32_t yb, int32_t xa, int32_t xb);
    bool filtered_run(int32_t y, int32_t x0, int32_t count, uint32_t r);
    bool sweep_inside(int32_t x0, int32_t count, int32_t y);
    bool row_outside(int32_t y, int32_t rows_in, bool left);
    bool position_inside(int32_t x, int32_t y);
    Verdict cascade(int32_t x, int32_t y, const Limits &l);
    Verdict zero_mean_cascade(int32_t x, int32_t y);
    // The error above which prunes() skips whatever the walk order: the
    // best's, or a tracked rival's threshold when higher.
    value prune_threshold() const {
        if (rival_on_) {
            const value r = have_rival_ && rival_e_ < rival_floor_ ? rival_e_ : rival_floor_;
            if (r > best_e_) return r;
        }
        return best_e_;
    }
    bool ssd_inside(int32_t x, int32_t y);
    bool clipped(int32_t x, int32_t y);
    bool offer(int32_t x, int32_t y, value e);
    bool by_run(int32_t x, int32_t y);
    bool after_best(int32_t x, int32_t y) const {
        return have_best_ && walk_before(best_idx_, WalkIndex{k_, y, x});
    }
    void invalidate() {
        gt_.valid = ge_.valid = false;
        theta_valid_ = false;
    }

    Run &run_;
    const ImageProblem &im_;
    const int32_t stride_;
    int32_t x_min_, x_max_, y_min_, y_max_;
    real s_min_, s_max_;
    Cover cover_;
    BlockBound bound_;
    bool pruning_ = false;
    // The zero-mean objective's bound (zero_mean_bound.h) instead: carved,
    // laid over the size being walked, its template terms set, and the
    // correlation limit of the present threshold.
    ZeroMeanBound zero_bound_;
    bool zero_mean_ = false, zero_sized_ = false, zero_template_ = false;
    bool theta_valid_ = false;
    uint64_t theta_ = 0;
    bool built_ = false;

    ChargeMeter meter_;

    bool rival_on_ = false, have_rival_ = false;
    value rival_floor_ = value(0), rival_e_ = value(0);
    ExactPose rival_of_ = {0, 0, 0, 0, real(0)}, rival_pose_ = {0, 0, 0, 0, real(0)};

    bool have_best_ = false;
    value best_e_ = value(0);
    WalkIndex best_idx_ = {0, 0, 0};
    ExactPose best_pose_ = {0, 0, 0, 0, real(0)};

    // The size being walked.
    uint32_t k_ = 0;
    int32_t fw_ = 0, fh_ = 0;
    real s_ = real(0);
    const uint8_t *tmpl_ = nullptr;
    bool sums_ready_ = false;
    bool level_on_[kBoundLevelCount] = {};
    uint32_t tried_[kBoundLevelCount] = {}, skipped_[kBoundLevelCount] = {};
    Limits gt_, ge_;
};

}  // namespace evoreg

#endif
