#include "turned_proof.h"

#include "../common/footprint_sizes.h"
#include "charge_meter.h"
#include "exhaustive.h"
#include "../common/invariant.h"
#include "../objective/error.h"
#include "../objective/turned_objective.h"

namespace evoreg {

namespace {

// 180 / pi * 65536, rounded down: the turn (Q16.16 degrees) over which a
// point a pixel from the centre moves a pixel, so over the diagonal it
// moves the rim, half the diagonal out, half a pixel.
constexpr int64_t kRadianQ16 = 3754936;
constexpr int kLevels = 3;

// One block of a level: its corner in the box (dx, dy), that corner's
// offset in the integral image from the box's corner, the template's sum
// over it (kUnread until a bound reads it: a block's sum is at most 255
// times 4096^2, the largest block's pixels, below it).
constexpr uint32_t kUnread = UINT32_MAX;
struct Block {
    int32_t dx, dy;
    uint32_t offset;
    uint32_t tsum;
};

// The blocks the levels can hold over the largest box of a turned
// footprint up to fw x fh (EVOREG_TURNED_BOX_, EVOREG_TURNED_BYTES' plane):
// fewer than a third of its pixels (sides at least 2, each level's blocks a
// quarter of the one before's at most).
constexpr size_t block_capacity(int32_t fw, int32_t fh) { return EVOREG_TURNED_BOX_(fw, fh) / 3 + kLevels; }

int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }
uint64_t max64(uint64_t a, uint64_t b) { return a > b ? a : b; }

// Whether any of the n bytes at p is not 0, eight at a time.
bool any_byte(const uint8_t *p, int32_t n) {
    uint64_t any = 0;
    int32_t k = 0;
    for (; k + 8 <= n; k += 8) {
        uint64_t word;
        __builtin_memcpy(&word, p + k, 8);
        any |= word;
    }
    for (; k < n; ++k) any |= p[k];
    return any != 0;
}
int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }

// A pose's place in the walk.
struct TurnedIndex {
    uint32_t size, angle;
    int32_t y, x;
};
bool walk_before(const TurnedIndex &a, const TurnedIndex &b) {
    if (a.size != b.size) return a.size < b.size;
    if (a.angle != b.angle) return a.angle < b.angle;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
}

class TurnedWalk {
public:
    TurnedWalk(Run &run, const ImageProblem &im, int32_t stride);
    bool carve(Arena &arena);
    void offer_incumbent();
    bool walk();
    TurnedProofCount count = {0, 0, 0, 0};

private:
    bool spend(uint64_t units) { return meter_.spend(units); }
    value error_of(uint64_t ssd, uint64_t n_in, uint64_t n_out) const {
        return SsdError::of_counts(ssd, n_in, n_out, im_.terms->penalty);
    }
    bool after_best(const TurnedIndex &i) const { return best_indexed_ && walk_before(best_idx_, i); }
    bool prunes(value bound, bool after) const {
        return have_best_ && (bound > best_e_ || (after && bound >= best_e_));
    }
    bool build_integral();
    bool angle_walk(int32_t angle);
    bool lay_counts(const TurnedBox &box);
    uint64_t slack(uint64_t most) const;
    // *lines: the lines it read.
    bool past_the_scene(const TurnedBox &box, Turn t, uint32_t *lines) const;
    uint64_t rows_in(int32_t by) const;
    uint64_t columns_in(int32_t bx) const;
    bool make();
    int32_t level_side() const;
    void band_span(int32_t j, int32_t c, int32_t *i0, int32_t *i1) const;
    bool lay_blocks();
    int next_level();
    bool block_sum(uint32_t k, uint32_t *sum);
    // The least SSD of a box wholly inside that prunes (false: none does).
    bool least_pruned(bool after, uint64_t *least);
    bool least_for(uint64_t n, bool after, uint64_t *least) const;
    bool map_group(uint32_t first, uint32_t end);
    // The least multiple of stride_ at or above d.
    int32_t ceil_steps(int32_t d) const { return d <= 0 ? 0 : (d + stride_ - 1) / stride_ * stride_; }
    static constexpr uint32_t kGroup = 16;
    bool open_gates(bool *gated);
    void centre_square();
    // keep[k]: pose k of the run from box corner (bx, by), stride_ apart,
    // passes both gates; returns how many do.
    static constexpr int32_t kRun = 64;
    // A block side whose sums and their differences fit 31 bits (255 b^2).
    static constexpr size_t kNarrowSide = 2048;
    static constexpr int64_t kGatedPerSample = 8;
    // The gates' and the map's squares at most 4096 a side: their sums,
    // at most 255 times 4096^2, below 2^32 (their uint32 sums and the
    // integral image's differences exact).
    static constexpr int32_t kMaxGateSide = 4096;
    uint32_t gates_keep(int32_t bx, int32_t by, int32_t run, uint8_t *__restrict keep) const;
    // One pose through both gates.
    bool gates_pass(int32_t bx, int32_t by) const;
    bool pose(int32_t x, int32_t y, uint64_t least_in);
    enum class Verdict { kSkip, kKeep, kStop };
    Verdict inside_verdict(int32_t bx, int32_t by, bool after);
    Verdict clipped_verdict(int32_t bx, int32_t by, bool after);
    bool offer(int32_t x, int32_t y, value e);

    Run &run_;
    const ImageProblem &im_;
    const int32_t stride_;
    int32_t x_min_, x_max_, y_min_, y_max_, lo_, hi_;
    real s_min_, s_max_;
    ChargeMeter meter_;

    TurnedRoom room_;
    uint32_t *integral_ = nullptr;  // (scene_w + 1) per row, scene_h + 1 rows
    size_t istride_ = 0;
    Block *blocks_ = nullptr;
    size_t block_room_ = 0;
    // The turned footprint's geometry before it is made: its spans, and
    // its pixels in the box's rows and columns before each (prefix sums,
    // box.h + 1 and box.w + 1 of them; side_room_ entries each).
    TurnedSpan *spans_ = nullptr;
    uint32_t *row_prefix_ = nullptr, *column_prefix_ = nullptr;
    size_t side_room_ = 0;
    // The positions a group of angles may keep (map_group()): one byte a
    // position of the grid whose box lies inside the scene at every angle
    // of the group, rows map_w_ apart from (map_x_, map_y_); mapped_ false:
    // no map for the present group.
    uint8_t *map_ = nullptr;
    bool mapped_ = false;
    int32_t map_x_ = 0, map_y_ = 0, map_x1_ = -1, map_y1_ = -1, map_w_ = 0;
    // Q's side and template sum at each angle of the mapped group: the
    // first gate there (its samples read once).
    uint32_t group_first_ = 0;
    int32_t group_side_ = 0;
    uint32_t group_sums_[kGroup] = {};
    bool in_map_[kGroup] = {};  // the map holds at this angle of the group
    TurnedBox box_ = {0, 0, 0, 0};
    uint64_t n_ = 0;
    bool bounded_ = false;

    bool have_best_ = false, best_indexed_ = false;
    value best_e_ = value(0);
    TurnedIndex best_idx_ = {0, 0, 0, 0};

    // The size and angle being walked, its footprint and levels.
    uint32_t size_k_ = 0, angle_k_ = 0;
    Footprint f_ = {0, 0};
    real s_ = real(0);
    int32_t angle_ = 0;
    AngleGrid grid_ = {0, 0, 1, 0};
    const TurnedFootprint *made_ = nullptr;  // nullptr: not made yet at this angle
    // The gates' blocks (open_gates()): the centred square, the first
    // level's first block; their sums read when a row first needs them.
    struct Gate {
        int32_t dx, dy, side;
        uint32_t offset, tsum, reach;
    };
    Gate gates_[2] = {};
    int level_count_ = 0;      // the levels laid at this angle
    bool last_level_ = false;  // no more to lay
    int32_t side_[kLevels] = {};
    uint32_t first_[kLevels + 1] = {};
    // The least SSD a box wholly inside prunes at, before and after the
    // best in walk order (valid until the best or the angle changes).
    bool limits_valid_ = false;
    bool limit_ok_[2] = {};
    uint64_t limit_[2] = {};
};

TurnedWalk::TurnedWalk(Run &run, const ImageProblem &im, int32_t stride)
    : run_(run), im_(im), stride_(stride < 1 ? 1 : stride), meter_(run) {
    const WalkBox b = walk_box(run.problem());
    x_min_ = b.x_min, x_max_ = b.x_max, y_min_ = b.y_min, y_max_ = b.y_max;
    s_min_ = b.s_min, s_max_ = b.s_max;
    angle_range_q16(run.problem().lower[kAngle], run.problem().upper[kAngle], &lo_, &hi_);
}

bool TurnedWalk::carve(Arena &arena) {
    const Footprint f = footprint_of(im_.tmpl.width, im_.tmpl.height, s_max_);
    TurnedRoom::Slot *slot = arena.take_array<TurnedRoom::Slot>(1);
    const size_t bytes = turned_room_bytes(f.w, f.h) - kTurnedRecordBytes;
    uint8_t *pixels = arena.take_array<uint8_t>(bytes);
    if (slot == nullptr || pixels == nullptr) return false;
    room_.set(slot, pixels, bytes, 0, 1);
    // The bound's parts: without them every pose is evaluated.
    if (!Error::ssd_bound_holds(*im_.terms) || im_.mask != nullptr) return true;
    istride_ = size_t(im_.scene.width) + 1;
    integral_ = arena.take_array<uint32_t>(istride_ * (size_t(im_.scene.height) + 1));
    block_room_ = block_capacity(f.w, f.h);
    blocks_ = arena.take_array<Block>(block_room_);
    side_room_ = size_t(f.w) + size_t(f.h) + 5;
    spans_ = arena.take_array<TurnedSpan>(side_room_);
    row_prefix_ = arena.take_array<uint32_t>(side_room_);
    column_prefix_ = arena.take_array<uint32_t>(side_room_);
    bounded_ = integral_ != nullptr && blocks_ != nullptr && spans_ != nullptr && row_prefix_ != nullptr &&
               column_prefix_ != nullptr;
    // Last, and only a speed: without it (a workspace of an older
    // EVOREG_EXHAUSTIVE_TURNED_BYTES) the same poses, each group unmapped.
    map_ = arena.take_array<uint8_t>(size_t(im_.scene.width) * size_t(im_.scene.height));
    return true;
}

bool TurnedWalk::build_integral() {
    if (!bounded_) return true;
    const ImageView &a = im_.scene;
    for (size_t i = 0; i < istride_; ++i) integral_[i] = 0;
    for (int32_t j = 0; j < a.height; ++j) {
        if (!spend(uint64_t(a.width))) return false;
        const uint8_t *row = a.pixels + size_t(j) * a.stride;
        uint32_t *above = integral_ + size_t(j) * istride_, *here = above + istride_;
        uint32_t run = 0;
        here[0] = 0;
        for (int32_t i = 0; i < a.width; ++i) {
            run += row[i];
            here[i + 1] = above[i + 1] + run;
        }
    }
    return true;
}

// The run's best as the incumbent: its error the threshold, and, when it is
// a pose of the grid, its walk index for ties.
void TurnedWalk::offer_incumbent() {
    if (run_.used() == 0) return;
    const real *b = run_.best_x();
    have_best_ = true;
    best_e_ = run_.best_f();
    const int32_t x = real_round(b[0]), y = real_round(b[1]), a = angle_q16(b[kAngle]);
    if ((x - x_min_) % stride_ != 0 || (y - y_min_) % stride_ != 0) return;
    const Footprint want = footprint_of(im_.tmpl.width, im_.tmpl.height, b[2]);
    FootprintSizes sizes(im_.tmpl.width, im_.tmpl.height, s_min_, s_max_);
    Footprint f;
    real s;
    for (uint32_t k = 0; sizes.next(&f, &s); ++k) {
        if (!(f == want)) continue;
        const AngleGrid g = angle_grid(lo_, hi_, f);
        for (uint32_t i = 0; i < g.count; ++i)
            if (g.at(i) == a) {
                best_indexed_ = true;
                best_idx_ = TurnedIndex{k, i, y, x};
                return;
            }
        return;
    }
}

bool TurnedWalk::walk() {
    if (!build_integral()) return false;
    FootprintSizes sizes(im_.tmpl.width, im_.tmpl.height, s_min_, s_max_);
    for (size_k_ = 0; sizes.next(&f_, &s_); ++size_k_) {
        grid_ = angle_grid(lo_, hi_, f_);
        for (uint32_t first = 0; first < grid_.count; first += kGroup) {
            const uint32_t end = grid_.count - first < kGroup ? grid_.count : first + kGroup;
            if (!map_group(first, end)) return false;
            for (angle_k_ = first; angle_k_ < end; ++angle_k_)
                if (!angle_walk(grid_.at(angle_k_))) return false;
        }
    }
    return true;
}

// Each pose whose penalty alone may stay within the best's is walked:
// its box's rows inside the scene, then its columns, must each hold all
// but slack() of the footprint's pixels; every other pose is skipped
// without its bound (when none is left, the footprint is not even made:
// most angles of the sizes larger than the scene).
bool TurnedWalk::angle_walk(int32_t angle) {
    angle_ = angle;
    const Turn t = turn_of(angle);
    const TurnedBox box = turned_box(f_.w, f_.h, t);
    const uint64_t row_poses = uint64_t((x_max_ - x_min_) / stride_) + 1;
    const uint64_t rows = uint64_t((y_max_ - y_min_) / stride_) + 1;
    // The walked rows' first and last, the walked columns' (every one
    // without a bound).
    // (The last on the grid: a bound need not be min + k stride.)
    int32_t y0 = y_min_, y1 = y_min_ + (y_max_ - y_min_) / stride_ * stride_, x0 = x_min_,
            x1 = x_min_ + (x_max_ - x_min_) / stride_ * stride_;
    uint64_t least_in = 0;
    uint32_t lines = 0;
    const bool past = bounded_ && have_best_ && past_the_scene(box, t, &lines);
    if (!spend(lines)) return false;
    if (past) {
        count.poses += rows * row_poses, count.pruned += rows * row_poses;
        ++count.unmade;
        return true;
    }
    if (bounded_ && !lay_counts(box)) return false;
    if (bounded_ && have_best_) {
        const uint64_t s = slack(n_);
        least_in = s >= n_ ? 0 : n_ - s;
        while (y0 <= y1 && rows_in(y0 + box.oy) < least_in) y0 += stride_;
        while (y1 >= y0 && rows_in(y1 + box.oy) < least_in) y1 -= stride_;
        while (x0 <= x1 && columns_in(x0 + box.ox) < least_in) x0 += stride_;
        while (x1 >= x0 && columns_in(x1 + box.ox) < least_in) x1 -= stride_;
        if (y0 > y1 || x0 > x1) {
            count.poses += rows * row_poses, count.pruned += rows * row_poses;
            ++count.unmade;
            return true;
        }
    }
    // The blocks' places from the spans, their sums when first read; the
    // turned footprint made only for an exact evaluation.
    made_ = nullptr;
    limits_valid_ = false;
    level_count_ = 0;
    if (bounded_ && !lay_blocks()) return false;
    const uint64_t walked_x = uint64_t((x1 - x0) / stride_) + 1;
    const uint64_t skipped = (rows - (uint64_t((y1 - y0) / stride_) + 1)) * row_poses;
    count.poses += skipped, count.pruned += skipped;
    for (int32_t y = y0; y <= y1; y += stride_) {
        count.poses += row_poses - walked_x, count.pruned += row_poses - walked_x;
        if (least_in > 0 && rows_in(y + box.oy) < least_in) {
            count.poses += walked_x, count.pruned += walked_x;
            continue;
        }
        // The row's poses wholly inside, [inside_x0, inside_x1], first
        // through the gates.
        const int32_t by = y + box.oy;
        int32_t inside_x0 = x1 + 1, inside_x1 = x1;
        bool gated = false;
        if (have_best_ && level_count_ > 0 && by >= 0 && by + box.h <= im_.scene.height &&
            !open_gates(&gated))
            return false;
        if (gated) inside_x0 = -box.ox, inside_x1 = min32(x1, im_.scene.width - box.w - box.ox);
        for (int32_t x = x0; x <= x1;) {
            if (x < inside_x0 || x > inside_x1) {
                if (!pose(x, y, least_in)) return false;
                x += stride_;
                continue;
            }
            // Up to kRun poses inside at once, within the group's map or
            // outside it; those the map and the gates leave go on to
            // pose().
            uint8_t keep[kRun];
            int32_t run = min32(kRun, (inside_x1 - x) / stride_ + 1);
            const uint8_t *map = nullptr;
            if (mapped_ && in_map_[angle_k_ - group_first_] && y >= map_y_ && y <= map_y1_) {
                if (x < map_x_) run = min32(run, (map_x_ - x + stride_ - 1) / stride_);
                else if (x <= map_x1_) {
                    run = min32(run, (map_x1_ - x) / stride_ + 1);
                    map = map_ + size_t((y - map_y_) / stride_) * size_t(map_w_) + size_t((x - map_x_) / stride_);
                }
            }
            if (map != nullptr) {
                // The few poses the map keeps (most words of it 0), each
                // through the gates alone.
                uint32_t kept = 0;
                for (int32_t k = 0; k < run;) {
                    if (k + 8 <= run && !any_byte(map + k, 8)) {
                        k += 8;
                        continue;
                    }
                    const int32_t px = x + k * stride_;
                    if (map[k] != 0 && gates_pass(px + box.ox, by)) {
                        ++kept;
                        if (!pose(px, y, least_in)) return false;
                    }
                    ++k;
                }
                count.poses += uint64_t(run) - kept, count.pruned += uint64_t(run) - kept;
                x += run * stride_;
                continue;
            }
            const uint32_t kept = gates_keep(x + box.ox, by, run, keep);
            count.poses += uint64_t(run) - kept, count.pruned += uint64_t(run) - kept;
            for (int32_t k = 0; kept > 0 && k < run; ++k)
                if (keep[k] != 0 && !pose(x + k * stride_, y, least_in)) return false;
            x += run * stride_;
        }
    }
    return true;
}

// A group of angles' map: the square Q about the footprint's centre
// (corner offset (fw - S) / 2, (fh - S) / 2 from the unturned corner,
// the same scene pixels at every angle) of the largest side S that every
// angle's spans hold, its template sum T(a) at each angle, and at each
// position whose box is wholly inside the scene at every angle of the group
// its scene sum A: (A - T(a))^2 / S^2 <= SSD at each angle (Cauchy-Schwarz,
// n_out 0), so with dist(A, [min T, max T]) at least the reach of the
// group's most pixels (the least pruned SSD only grows with n) the
// position is skipped at every angle of the group, whatever the walk
// order. Costs each angle's spans and Q's samples (charged), and the map's
// positions.
bool TurnedWalk::map_group(uint32_t first, uint32_t end) {
    mapped_ = false;
    if (!bounded_ || !have_best_ || map_ == nullptr) return true;
    const int32_t w = im_.scene.width, h = im_.scene.height;
    int32_t x_lo = x_min_, x_hi = x_max_, y_lo = y_min_, y_hi = y_max_;
    // The positions wholly inside at some angle of the group: their least
    // box.
    int32_t ux_lo = INT32_MAX, ux_hi = INT32_MIN, uy_lo = INT32_MAX, uy_hi = INT32_MIN;
    int32_t side = min32(min32(f_.w, f_.h), kMaxGateSide);
    uint64_t n_most = 0;
    TurnedBox boxes[kGroup];
    uint32_t members = 0;
    for (uint32_t k = first; k < end; ++k) {
        const TurnedBox box = turned_box(f_.w, f_.h, turn_of(grid_.at(k)));
        boxes[k - first] = box;
        // An angle whose box the scene cannot hold has no pose wholly
        // inside: the map need not hold for it.
        in_map_[k - first] = box.w <= w && box.h <= h;
        if (!in_map_[k - first]) continue;
        ++members;
        if (!spend(uint64_t(box.h))) return false;
        n_most = max64(n_most, turned_spans(f_.w, f_.h, turn_of(grid_.at(k)), box, spans_));
        x_lo = max32(x_lo, -box.ox), x_hi = min32(x_hi, w - box.ox - box.w);
        y_lo = max32(y_lo, -box.oy), y_hi = min32(y_hi, h - box.oy - box.h);
        ux_lo = min32(ux_lo, -box.ox), ux_hi = max32(ux_hi, w - box.ox - box.w);
        uy_lo = min32(uy_lo, -box.oy), uy_hi = max32(uy_hi, h - box.oy - box.h);
        // Q's side at this angle: shrunk while its rows' spans do not hold it.
        const auto fits = [&](int32_t s) {
            const int32_t i0 = (f_.w - s) / 2 - box.ox, j0 = (f_.h - s) / 2 - box.oy;
            if (i0 < 0 || j0 < 0 || i0 + s > box.w || j0 + s > box.h) return false;
            for (int32_t r = 0; r < s; ++r)
                if (spans_[j0 + r].i0 > i0 || spans_[j0 + r].i1 < i0 + s) return false;
            return true;
        };
        while (side >= 2 && !fits(side)) --side;
        if (side < 2) return true;
    }
    // Q no larger than the poses wholly inside at every angle pay for (its
    // samples at each angle against the gates they save, as
    // centre_square()).
    if (members == 0 || x_lo > x_hi || y_lo > y_hi) return true;
    const int64_t positions = int64_t((x_hi - x_lo) / stride_ + 1) * int64_t((y_hi - y_lo) / stride_ + 1);
    while (side > 2 && int64_t(side) * side > positions / kGatedPerSample) --side;
    // The map's positions: the grid's wholly inside at some angle of the
    // group (the walk reads the map only for those), their Q inside the
    // scene.
    const int32_t qx = (f_.w - side) / 2, qy = (f_.h - side) / 2;
    x_lo = x_min_ + ceil_steps(max32(ux_lo, -qx) - x_min_), x_hi = min32(min32(x_max_, ux_hi), w - qx - side);
    y_lo = y_min_ + ceil_steps(max32(uy_lo, -qy) - y_min_), y_hi = min32(min32(y_max_, uy_hi), h - qy - side);
    if (x_lo > x_hi || y_lo > y_hi) return true;
    uint64_t least;
    if (!least_for(n_most, false, &least)) return true;
    const uint64_t area = uint64_t(side) * uint64_t(side);
    uint64_t limit;
    if (__builtin_mul_overflow(least, area, &limit) || limit > (uint64_t(1) << 62)) return true;
    uint64_t reach = isqrt64(limit);
    if (reach * reach < limit) ++reach;
    uint64_t t_min = UINT64_MAX, t_max = 0;
    for (uint32_t k = first; k < end; ++k) {
        if (!in_map_[k - first]) continue;
        const TurnedBox &box = boxes[k - first];
        if (!spend(area)) return false;
        const uint64_t t = turned_block_sum(im_.tmpl, f_.w, f_.h, turn_of(grid_.at(k)), box,
                                            (f_.w - side) / 2 - box.ox, (f_.h - side) / 2 - box.oy, side);
        t_min = t < t_min ? t : t_min, t_max = t > t_max ? t : t_max;
        group_sums_[k - first] = uint32_t(t);
    }
    group_first_ = first, group_side_ = side;
    map_x_ = x_lo, map_y_ = y_lo, map_x1_ = x_hi, map_y1_ = y_hi;
    map_w_ = (x_hi - x_lo) / stride_ + 1;
    const int32_t map_h = (y_hi - y_lo) / stride_ + 1;
    if (!spend(uint64_t(map_w_) * uint64_t(map_h))) return false;
    const size_t b = size_t(side), down = b * istride_;
    const int64_t lo = int64_t(t_min) - int64_t(reach), hi = int64_t(t_max) + int64_t(reach);
    for (int32_t r = 0; r < map_h; ++r) {
        const int32_t y = y_lo + r * stride_;
        const uint32_t *q = integral_ + size_t(y + qy) * istride_ + size_t(x_lo + qx);
        uint8_t *row = map_ + size_t(r) * size_t(map_w_);
        for (int32_t c = 0; c < map_w_; ++c, q += stride_) {
            const int64_t a = int64_t(q[down + b] - q[b] - q[down] + q[0]);
            row[c] = uint8_t(a > lo && a < hi);
        }
    }
    mapped_ = true;
    return true;
}

// Before a pose wholly inside is bounded in full, two blocks, each alone:
// (A - T)^2 / b^2 <= SSD for a b x b block wholly in the footprint, so
// |A - T| >= reach, the least integer whose square reaches the least
// pruned SSD times b^2, prunes it whatever the walk order. The first level's
// first block (inside_verdict()'s first term, which alone prunes nearly
// every pose the full bound prunes) and the footprint's centred square
// (centre_square(): a larger block, which needs a smaller mean difference
// to prune). *gated false: no such test (no bound, or past 2^62).
bool TurnedWalk::open_gates(bool *gated) {
    *gated = false;
    uint64_t least;
    if (!least_pruned(false, &least)) return true;
    for (int g = 0; g < 2; ++g) {
        Gate &gate = gates_[g];
        const uint64_t b = uint64_t(gate.side);
        uint64_t limit;
        // Past 2^62 no block's square reaches it (|A - T| < 2^31).
        if (__builtin_mul_overflow(least, b * b, &limit) || limit > (uint64_t(1) << 62)) return true;
        uint64_t r = isqrt64(limit);
        if (r * r < limit) ++r;
        gate.reach = uint32_t(r);
        if (gate.tsum == kUnread) {
            if (!spend(b * b)) return false;
            gate.tsum = uint32_t(turned_block_sum(im_.tmpl, f_.w, f_.h, turn_of(angle_), box_, gate.dx, gate.dy,
                                                  gate.side));
        }
    }
    *gated = true;
    return true;
}

bool TurnedWalk::gates_pass(int32_t bx, int32_t by) const {
    const uint32_t *base = integral_ + size_t(by) * istride_ + size_t(bx);
    for (const Gate &g : gates_) {
        const size_t b = size_t(g.side), down = b * istride_;
        const uint32_t *p = base + g.offset;
        const int64_t e = int64_t(p[down + b] - p[b] - p[down] + p[0]) - int64_t(g.tsum);
        if (uint64_t(e < 0 ? -e : e) >= g.reach) return false;
    }
    return true;
}

uint32_t TurnedWalk::gates_keep(int32_t bx, int32_t by, int32_t run, uint8_t *__restrict keep) const {
    const uint32_t *base = integral_ + size_t(by) * istride_ + size_t(bx);
    const Gate &g0 = gates_[0], &g1 = gates_[1];
    const size_t b0 = size_t(g0.side), d0 = b0 * istride_, b1 = size_t(g1.side), d1 = b1 * istride_;
    const uint32_t *p = base + g0.offset, *q = base + g1.offset;
    uint32_t kept = 0;
#if defined(__SSE2__) || defined(__ARM_NEON)
    if (stride_ == 1 && b0 <= kNarrowSide && b1 <= kNarrowSide) {
        // Contiguous, every difference within 32 bits: a loop the compiler
        // vectorises (keep no alias of the integral image). A CPU without
        // vectors (a Cortex-M) runs the loop below alone, the same keeps.
        for (int32_t k = 0; k < run; ++k) {
            const int32_t e0 = int32_t(p[d0 + b0 + k] - p[b0 + k] - p[d0 + k] + p[k] - g0.tsum);
            const int32_t e1 = int32_t(q[d1 + b1 + k] - q[b1 + k] - q[d1 + k] + q[k] - g1.tsum);
            const uint32_t a0 = uint32_t(e0 < 0 ? -e0 : e0), a1 = uint32_t(e1 < 0 ? -e1 : e1);
            keep[k] = uint8_t((a0 < g0.reach) & (a1 < g1.reach));
            kept += keep[k];
        }
        return kept;
    }
#endif
    for (int32_t k = 0; k < run; ++k, p += stride_, q += stride_) {
        const int64_t e0 = int64_t(p[d0 + b0] - p[b0] - p[d0] + p[0]) - int64_t(g0.tsum);
        const int64_t e1 = int64_t(q[d1 + b1] - q[b1] - q[d1] + q[0]) - int64_t(g1.tsum);
        keep[k] = uint8_t(uint64_t(e0 < 0 ? -e0 : e0) < g0.reach && uint64_t(e1 < 0 ? -e1 : e1) < g1.reach);
        kept += keep[k];
    }
    return kept;
}

// The footprint's spans at the present size and angle, their pixels n_,
// and the prefix sums of its rows' and columns' pixels (the columns' from
// each span's ends).
bool TurnedWalk::lay_counts(const TurnedBox &box) {
    if (!spend(uint64_t(box.w) + uint64_t(box.h))) return false;
    EVOREG_ASSERT(size_t(box.w) < side_room_ && size_t(box.h) < side_room_);
    box_ = box;
    n_ = turned_spans(f_.w, f_.h, turn_of(angle_), box, spans_);
    for (int32_t i = 0; i <= box.w; ++i) column_prefix_[i] = 0;
    row_prefix_[0] = 0;
    for (int32_t j = 0; j < box.h; ++j) {
        const TurnedSpan &sp = spans_[j];
        row_prefix_[j + 1] = row_prefix_[j] + uint32_t(sp.i1 - sp.i0);
        if (sp.i1 > sp.i0) ++column_prefix_[sp.i0], --column_prefix_[sp.i1];
    }
    // From the spans' ends to each column's pixels, then to the prefix.
    uint32_t here = 0, before = 0;
    for (int32_t i = 0; i <= box.w; ++i) {
        here += column_prefix_[i];
        column_prefix_[i] = before;
        before += here;
    }
    return true;
}

// Whether the box, wider or taller than the scene, leaves out more
// pixels than the penalty allows at every pose: a pose cuts k columns on
// the left and k' on the right with k + k' at least the excess width; the
// columns the left side may lose within slack() are counted from its edge
// (one line's span each), then the right's, and if they do not reach the
// excess no pose does (likewise the rows; each end's lines within slack()
// alone, a little weaker than the two ends' together). Most angles of the
// sizes larger than the scene end here, before their spans.
bool TurnedWalk::past_the_scene(const TurnedBox &box, Turn t, uint32_t *lines) const {
    if (box.w <= im_.scene.width && box.h <= im_.scene.height) return false;
    const uint64_t s = slack(uint64_t(box.w) * uint64_t(box.h));
    for (int axis = 0; axis < 2; ++axis) {
        const bool column = axis == 0;
        const int32_t side = column ? box.w : box.h, excess = side - (column ? im_.scene.width : im_.scene.height);
        if (excess <= 0) continue;
        // The lines each end may lose, together up to the excess.
        int32_t lost = 0;
        for (int end = 0; end < 2 && lost < excess; ++end) {
            uint64_t out = 0;
            for (int32_t k = 0; lost < excess; ++k) {
                out += uint64_t(turned_line_pixels(f_.w, f_.h, t, box, column, end == 0 ? k : side - 1 - k));
                ++*lines;
                if (out > s) break;
                ++lost;
            }
        }
        if (lost < excess) return true;
    }
    return false;
}

// The most pixels outside a pose's penalty leaves within the best's
// (strictly: whatever the walk order): its error is at least the penalty
// of its pixels outside (error.h: SSD / n_in >= 0), non-decreasing in
// them.
uint64_t TurnedWalk::slack(uint64_t most) const {
    if (!prunes(error_of(0, 0, most), false)) return most;
    uint64_t lo = 1, hi = most;
    while (lo < hi) {
        const uint64_t mid = lo + (hi - lo) / 2;
        if (prunes(error_of(0, 0, mid), false)) hi = mid;
        else lo = mid + 1;
    }
    return lo - 1;
}

// The footprint's pixels in its box's rows inside the scene, the box's
// top row at by; in its columns inside, its left column at bx. A pose
// holds at most the least of the two inside.
uint64_t TurnedWalk::rows_in(int32_t by) const {
    const int32_t lo = max32(0, -by), hi = min32(box_.h, im_.scene.height - by);
    return hi > lo ? row_prefix_[hi] - row_prefix_[lo] : 0;
}
uint64_t TurnedWalk::columns_in(int32_t bx) const {
    const int32_t lo = max32(0, -bx), hi = min32(box_.w, im_.scene.width - bx);
    return hi > lo ? column_prefix_[hi] - column_prefix_[lo] : 0;
}

// The turned footprint at the present size and angle, for an exact
// evaluation (which finds it in the room).
bool TurnedWalk::make() {
    const TurnedBox box = turned_box(f_.w, f_.h, turn_of(angle_));
    if (!spend(uint64_t(box.w) * uint64_t(box.h))) return false;
    made_ = room_.get(im_.tmpl, im_.mask, f_.w, f_.h, angle_);
    EVOREG_ASSERT(made_ != nullptr);
    EVOREG_ASSERT(made_ == nullptr || !bounded_ || made_->totals.n == n_);
    return made_ != nullptr;
}

// The levels' blocks over the box: sides c, c/2, c/4 (at least 2), c the
// largest power of two up to a quarter of the footprint's short side
// (level_side()). In each band of b rows the blocks run from the band's
// greatest span start (band_span()), side by side, while they end within
// its least span end: every pixel in the footprint (no template mask: a
// span's pixels all count). Laid from the spans alone; a block's template
// sum is read from its own samples when a bound first needs it
// (block_sum()): most poses are skipped at the first block, and most
// footprints are never made.
int32_t TurnedWalk::level_side() const {
    int32_t c = 2;
    while (c * 2 <= min32(f_.w, f_.h) / 4) c *= 2;
    return c;
}
void TurnedWalk::band_span(int32_t j, int32_t c, int32_t *i0, int32_t *i1) const {
    *i0 = spans_[j].i0, *i1 = spans_[j].i1;
    for (int32_t r = 1; r < c; ++r) *i0 = max32(*i0, spans_[j + r].i0), *i1 = min32(*i1, spans_[j + r].i1);
}

// The first level, and the gates from it; the others when a bound first
// reaches them (next_level()): nearly every pose is skipped before.
bool TurnedWalk::lay_blocks() {
    level_count_ = 0;
    first_[0] = 0;
    last_level_ = false;
    if (next_level() < 0) return false;
    if (level_count_ > 0) {
        const Block &b = blocks_[0];
        gates_[1] = Gate{b.dx, b.dy, side_[0], b.offset, kUnread, 0};
        if (mapped_ && in_map_[angle_k_ - group_first_]) {
            const int32_t i0 = (f_.w - group_side_) / 2 - box_.ox, j0 = (f_.h - group_side_) / 2 - box_.oy;
            gates_[0] = Gate{i0, j0, group_side_, uint32_t(size_t(j0) * istride_ + size_t(i0)),
                             group_sums_[angle_k_ - group_first_], 0};
        } else {
            centre_square();
        }
    }
    return true;
}

// Lays the next level's blocks: 1 if it has any, 0 if there is none
// (kLevels laid, sides below 2, or no block fits), -1 if the run stopped.
int TurnedWalk::next_level() {
    if (last_level_ || level_count_ == kLevels) return 0;
    const int level = level_count_;
    const int32_t c = level == 0 ? level_side() : side_[level - 1] / 2;
    if (c < 2) {
        last_level_ = true;
        return 0;
    }
    if (!spend(uint64_t(box_.h))) return -1;
    uint32_t used = first_[level];
    for (int32_t j = 0; j + c <= box_.h; j += c) {
        int32_t i0, i1;
        band_span(j, c, &i0, &i1);
        for (int32_t i = i0; i + c <= i1 && used < block_room_; i += c)
            blocks_[used++] = Block{i, j, uint32_t(size_t(j) * istride_ + size_t(i)), kUnread};
    }
    if (!spend(used - first_[level])) return -1;
    if (used == first_[level]) {
        last_level_ = true;
        return 0;
    }
    side_[level] = c;
    first_[level + 1] = used;
    ++level_count_;
    return 1;
}

// The largest square about the box's centre whose rows' spans hold it (a
// search over its side, each side's rows checked; the first block's if
// none is larger), of no more pixels than the poses wholly inside the
// scene at this angle over kGatedPerSample: its samples are read once an
// angle (each a bilinear sample, the time of about that many gated poses:
// turned_block_sum() against gates_keep(), perf), and pay only where they
// gate as many poses.
void TurnedWalk::centre_square() {
    const auto fits = [&](int32_t side, int32_t *i0, int32_t *j0) {
        *i0 = (box_.w - side) / 2, *j0 = (box_.h - side) / 2;
        for (int32_t r = 0; r < side; ++r)
            if (spans_[*j0 + r].i0 > *i0 || spans_[*j0 + r].i1 < *i0 + side) return false;
        return true;
    };
    int32_t lo = side_[0], hi = min32(min32(box_.w, box_.h), kMaxGateSide);
    const int64_t inside = int64_t(max32(0, im_.scene.width - box_.w + 1)) *
                           int64_t(max32(0, im_.scene.height - box_.h + 1)) / kGatedPerSample;
    while (hi > lo && int64_t(hi) * hi > inside) hi = max32(lo, int32_t(isqrt64(uint64_t(inside))));
    int32_t i0 = 0, j0 = 0;
    while (lo < hi) {
        const int32_t mid = lo + (hi - lo + 1) / 2;
        if (fits(mid, &i0, &j0)) lo = mid;
        else hi = mid - 1;
    }
    gates_[0] = gates_[1];
    if (lo > side_[0] && fits(lo, &i0, &j0))
        gates_[0] = Gate{i0, j0, lo, uint32_t(size_t(j0) * istride_ + size_t(i0)), kUnread, 0};
}

// Block k's template sum (its level's side from its place in the list),
// read once an angle: turned_block_sum() of its pixels, each charged.
bool TurnedWalk::block_sum(uint32_t k, uint32_t *sum) {
    Block &b = blocks_[k];
    if (b.tsum == kUnread) {
        int level = 0;
        while (k >= first_[level + 1]) ++level;
        const int32_t c = side_[level];
        if (!spend(uint64_t(c) * uint64_t(c))) return false;
        b.tsum = uint32_t(turned_block_sum(im_.tmpl, f_.w, f_.h, turn_of(angle_), box_, b.dx, b.dy, c));
    }
    *sum = b.tsum;
    return true;
}

bool TurnedWalk::least_pruned(bool after, uint64_t *least) {
    if (!limits_valid_) {
        for (int k = 0; k < 2; ++k) limit_ok_[k] = least_for(n_, k == 1, &limit_[k]);
        limits_valid_ = true;
    }
    *least = limit_[after ? 1 : 0];
    return limit_ok_[after ? 1 : 0];
}

// The least SSD whose error over n pixels wholly inside prunes (after: a
// tie prunes too); false if none does.
bool TurnedWalk::least_for(uint64_t n, bool after, uint64_t *least) const {
    uint64_t lo = 0, hi = 65025 * n;
    if (!have_best_ || n == 0 || !prunes(error_of(hi, n, 0), after)) return false;
    while (lo < hi) {
        const uint64_t mid = lo + (hi - lo) / 2;
        if (prunes(error_of(mid, n, 0), after)) hi = mid;
        else lo = mid + 1;
    }
    *least = lo;
    return true;
}

// A box wholly inside at corner (bx, by): a level prunes once its partial
// sum reaches the least pruned SSD times the blocks' area.
TurnedWalk::Verdict TurnedWalk::inside_verdict(int32_t bx, int32_t by, bool after) {
    uint64_t least;
    if (!least_pruned(after, &least)) return Verdict::kKeep;
    if (least == 0) return Verdict::kSkip;
    const uint32_t *base = integral_ + size_t(by) * istride_ + size_t(bx);
    for (int level = 0;; ++level) {
        if (level == level_count_) {
            const int laid = next_level();
            if (laid < 0) return Verdict::kStop;
            if (laid == 0) break;
        }
        const size_t b = size_t(side_[level]), down = b * istride_;
        uint64_t limit;
        if (__builtin_mul_overflow(least, uint64_t(b * b), &limit)) continue;
        const uint32_t first = first_[level], last = first_[level + 1];
        if (!spend(last - first)) return Verdict::kStop;
        uint64_t acc = 0;
        for (uint32_t k = first; k < last; ++k) {
            uint32_t tsum;
            if (!block_sum(k, &tsum)) return Verdict::kStop;
            const uint32_t *q = base + blocks_[k].offset;
            const int64_t d = int64_t(q[down + b] - q[b] - q[down] + q[0]) - int64_t(tsum);
            acc += uint64_t(d < 0 ? -d : d) * uint64_t(d < 0 ? -d : d);
            if (acc >= limit) return Verdict::kSkip;
        }
    }
    return Verdict::kKeep;
}

// A box partly outside: at most the least of its rows' and its columns'
// pixels inside (exact when one side alone is cut), the rest outside; the
// bound's error with those counts and the blocks wholly inside the scene
// is no more than the pose's own (error.h: the SSD's ratio non-increasing
// in n_in, the penalty non-decreasing in n_out).
TurnedWalk::Verdict TurnedWalk::clipped_verdict(int32_t bx, int32_t by, bool after) {
    const int32_t w = im_.scene.width, h = im_.scene.height;
    const uint64_t rows = rows_in(by), columns = columns_in(bx);
    const uint64_t n_in = rows < columns ? rows : columns, n_out = n_ - n_in;
    if (prunes(error_of(0, n_in, n_out), after)) return Verdict::kSkip;
    if (n_in == 0) return Verdict::kKeep;
    for (int level = 0;; ++level) {
        if (level == level_count_) {
            const int laid = next_level();
            if (laid < 0) return Verdict::kStop;
            if (laid == 0) break;
        }
        const int32_t b = side_[level];
        const uint32_t first = first_[level], last = first_[level + 1];
        if (!spend(last - first)) return Verdict::kStop;
        uint64_t acc = 0;
        for (uint32_t k = first; k < last; ++k) {
            const int32_t x0 = bx + blocks_[k].dx, y0 = by + blocks_[k].dy;
            if (x0 < 0 || y0 < 0 || x0 + b > w || y0 + b > h) continue;
            uint32_t tsum;
            if (!block_sum(k, &tsum)) return Verdict::kStop;
            const uint32_t *q = integral_ + size_t(y0) * istride_ + size_t(x0);
            const size_t down = size_t(b) * istride_;
            const int64_t d = int64_t(q[down + b] - q[b] - q[down] + q[0]) - int64_t(tsum);
            acc += uint64_t(d < 0 ? -d : d) * uint64_t(d < 0 ? -d : d);
        }
        if (prunes(error_of(acc / (uint64_t(b) * uint64_t(b)), n_in, n_out), after))
            return Verdict::kSkip;
    }
    return Verdict::kKeep;
}

// Pose (x, y) at the present size and angle: skipped if a bound shows it,
// else evaluated; false if the run stopped. least_in: the fewest pixels
// inside a pose's columns may hold (fewer: its penalty alone prunes it).
bool TurnedWalk::pose(int32_t x, int32_t y, uint64_t least_in) {
    ++count.poses;
    const TurnedIndex idx{size_k_, angle_k_, y, x};
    const bool after = after_best(idx);
    if (bounded_ && have_best_) {
        const int32_t bx = x + box_.ox, by = y + box_.oy;
        const bool inside = bx >= 0 && by >= 0 && bx + box_.w <= im_.scene.width &&
                            by + box_.h <= im_.scene.height;
        Verdict v;
        if (inside) v = inside_verdict(bx, by, after);
        else if (columns_in(bx) < least_in) v = Verdict::kSkip;
        else v = clipped_verdict(bx, by, after);
        if (v == Verdict::kStop) return false;
        if (v == Verdict::kSkip) {
            ++count.pruned;
            return true;
        }
    }
    if (made_ == nullptr && !make()) return false;
    if (!spend(made_->totals.n)) return false;
    ++count.evaluated;
    run_.count_coarse(1);
    const Evaluation e = turned_error(im_.scene, im_.tmpl, im_.mask, f_.w, f_.h, x, y, angle_,
                                      *im_.terms, room_);
    return offer(x, y, e.error);
}

// A new best (least error, then walk order) kept and evaluated through the
// run, which takes it on a tie; false if the run refused (it stopped).
bool TurnedWalk::offer(int32_t x, int32_t y, value e) {
    const TurnedIndex idx{size_k_, angle_k_, y, x};
    if (have_best_ && !(e < best_e_ || (e == best_e_ && (!best_indexed_ || walk_before(idx, best_idx_)))))
        return true;
    have_best_ = best_indexed_ = true;
    best_e_ = e;
    best_idx_ = idx;
    limits_valid_ = false;
    const real pose[kAngle + 1] = {real_from_int(x), real_from_int(y), s_, angle_to_real(angle_)};
    value fx;
    if (!run_.evaluate_preferred(pose, &fx)) return false;
    EVOREG_ASSERT(fx == e);
    return true;
}

}  // namespace

AngleGrid angle_grid(int32_t lo, int32_t hi, Footprint f) {
    const int64_t step = kRadianQ16 / diagonal_of(f);
    AngleGrid g{lo, hi, int32_t(step < 1 ? 1 : step), 0};
    const int64_t span = int64_t(hi) - lo;
    if (span == kFullTurnQ16) {
        // hi is lo's turn: lo + k step < hi.
        g.count = uint32_t((span + g.step - 1) / g.step);
        return g;
    }
    g.count = uint32_t(span / g.step + 1 + (span % g.step != 0));
    return g;
}

void angle_range_q16(real lower, real upper, int32_t *lo, int32_t *hi) {
    int32_t a = angle_q16(lower), b = angle_q16(upper);
    if (angle_to_real(a) < lower) ++a;
    if (angle_to_real(b) > upper) --b;
    if (a > b) a = b = angle_q16(lower);
    *lo = a, *hi = b;
}

size_t turned_proof_bytes(int32_t scene_w, int32_t scene_h, int32_t fw_max, int32_t fh_max) {
    return EVOREG_EXHAUSTIVE_TURNED_BYTES(scene_w, scene_h, fw_max, fh_max);
}

// What carve() takes, as the header's macro counts it.
static_assert(sizeof(Block) == 16 && kLevels == 3,
              "EVOREG_EXHAUSTIVE_TURNED_BYTES (evoreg.h) counts 16 bytes a block, 3 levels");
static_assert(sizeof(TurnedSpan) == 8 &&
                  EVOREG_EXHAUSTIVE_TURNED_BYTES(9, 7, 5, 4) ==
                      round_up(4 * 10 * 8) + EVOREG_TURNED_BYTES(5, 4) + round_up(16 * block_capacity(5, 4)) +
                          round_up(8 * (5 + 4 + 5)) + 2 * round_up(4 * (5 + 4 + 5)) + round_up(9 * 7),
              "EVOREG_EXHAUSTIVE_TURNED_BYTES (evoreg.h) is carve()'s sum");

bool prove_turned(Run &run, const ImageProblem &images, Arena &scratch, int32_t stride,
                  TurnedProofCount *count) {
    TurnedWalk w(run, images, stride);
    if (!w.carve(scratch)) return false;
    w.offer_incumbent();
    const bool done = w.walk();
    if (count != nullptr) *count = w.count;
    return done;
}

}  // namespace evoreg
